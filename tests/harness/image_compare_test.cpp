// SPDX-License-Identifier: MIT
// The four comparison metrics on small images whose differences are known, and the 16-bit
// quantisation that POV-Ray's output is compared with.
#include "harness/io/image_compare.h"

#include <gtest/gtest.h>

namespace slr {
namespace {

constexpr float kLsb = 1.0f / 65535.0f;

RgbImage Flat(int w, int h, float v) {
    RgbImage img;
    img.width = w, img.height = h;
    img.rgb.assign(std::size_t(w) * std::size_t(h) * 3, v);
    return img;
}
float& At(RgbImage& img, int i, int j, int c) {
    return img.rgb[(std::size_t(j) * std::size_t(img.width) + std::size_t(i)) * 3 + std::size_t(c)];
}

CompareSpec Spec(Metric m, double threshold, double percent = 0, int radius = 1) {
    CompareSpec s;
    s.metric = m, s.threshold = threshold, s.percent = percent, s.radius = radius;
    return s;
}

TEST(ImageCompare, ExactFindsOneLsbInOneChannel) {
    const RgbImage a = Flat(5, 4, 0.5f);
    RgbImage b = a;
    EXPECT_TRUE(CompareImages(a, b, Spec(Metric::kExact, 0)).passed);
    At(b, 3, 2, 1) += kLsb;
    const CompareResult r = CompareImages(a, b, Spec(Metric::kExact, 0));
    EXPECT_FALSE(r.passed);
    EXPECT_EQ(r.failing, 1u);
    ASSERT_EQ(r.firstFailing.size(), 1u);
    EXPECT_EQ(r.firstFailing[0][0], 3);
    EXPECT_EQ(r.firstFailing[0][1], 2);
    EXPECT_EQ(r.maxX, 3);
    EXPECT_EQ(r.maxY, 2);
    EXPECT_EQ(r.maxChannel, 1);
    EXPECT_NEAR(r.maxError, kLsb, 1e-9);
}

TEST(ImageCompare, MaxAbsPassesAtItsThresholdAndFailsAbove) {
    const RgbImage a = Flat(4, 4, 0.25f);
    RgbImage b = a;
    At(b, 0, 0, 0) += 2 * kLsb;
    EXPECT_TRUE(CompareImages(a, b, Spec(Metric::kMaxAbs, 2.5 * kLsb)).passed);
    At(b, 1, 0, 2) += 3 * kLsb;
    const CompareResult r = CompareImages(a, b, Spec(Metric::kMaxAbs, 2.5 * kLsb));
    EXPECT_FALSE(r.passed);
    EXPECT_EQ(r.over, 1u);
    EXPECT_EQ(r.failing, 1u);
}

TEST(ImageCompare, PercentCountsPixelsOverTheThreshold) {
    const RgbImage a = Flat(4, 4, 0.0f);  // 16 pixels: one over is 6.25 %
    RgbImage b = a;
    At(b, 2, 3, 0) = 0.5f;
    EXPECT_TRUE(CompareImages(a, b, Spec(Metric::kPercentOver, 0.1, 10)).passed);
    const CompareResult r = CompareImages(a, b, Spec(Metric::kPercentOver, 0.1, 5));
    EXPECT_FALSE(r.passed);
    EXPECT_EQ(r.over, 1u);
    At(b, 0, 0, 0) = 0.05f;  // under the threshold: not counted
    EXPECT_EQ(CompareImages(a, b, Spec(Metric::kPercentOver, 0.1, 5)).over, 1u);
}

// A step from 0 to 1 between columns 2 and 3, moved one column in b: every pixel of the moved
// column lies within its neighbourhood's range in a, so the edge rule passes it; a value that
// no neighbour has fails.
TEST(ImageCompare, EdgeWithoutRangesAcceptsAMovedEdgeOnly) {
    RgbImage a = Flat(6, 3, 0.0f), b = a;
    for (int j = 0; j < 3; ++j)
        for (int c = 0; c < 3; ++c) {
            for (int i = 3; i < 6; ++i) At(a, i, j, c) = 1.0f;
            for (int i = 2; i < 6; ++i) At(b, i, j, c) = 1.0f;
        }
    EXPECT_FALSE(CompareImages(a, b, Spec(Metric::kMaxAbs, 0)).passed);
    const CompareResult moved = CompareImages(a, b, Spec(Metric::kEdge, 0));
    EXPECT_TRUE(moved.passed) << moved.Summary();
    EXPECT_EQ(moved.edgeMatched, 3u);
    At(b, 0, 1, 0) = 0.5f;  // its neighbours are all 0
    const CompareResult wrong = CompareImages(a, b, Spec(Metric::kEdge, 0));
    EXPECT_FALSE(wrong.passed);
    EXPECT_EQ(wrong.failing, 1u);
    // Two columns away from the edge is beyond a radius of 1.
    RgbImage far = a;
    for (int j = 0; j < 3; ++j) At(far, 1, j, 0) = 1.0f;
    EXPECT_FALSE(CompareImages(a, far, Spec(Metric::kEdge, 0, 0, 1)).passed);
    EXPECT_TRUE(CompareImages(a, far, Spec(Metric::kEdge, 0, 0, 2)).passed);
}

// With ranges, only interior pixels decide; edge pixels are counted as matched or unmatched.
TEST(ImageCompare, EdgeWithRangesLetsOnlyInteriorPixelsDecide) {
    const RgbImage a = Flat(3, 1, 0.2f);
    EdgeRanges edges;
    edges.width = 3, edges.height = 1;
    edges.range.assign(3 * 6, 0.0f);
    for (int i = 0; i < 3; ++i) {  // pixels 1 and 2 are edge pixels that may be in [0.2, 0.6]
        for (int c = 0; c < 3; ++c) {
            edges.range[edges.Index(i, 0) + std::size_t(c)] = i == 0 ? 1.0f : 0.2f;  // pixel 0: lo > hi, interior
            edges.range[edges.Index(i, 0) + 3 + std::size_t(c)] = i == 0 ? 0.0f : 0.6f;
        }
    }
    RgbImage b = a;
    for (int c = 0; c < 3; ++c) At(b, 1, 0, c) = 0.5f, At(b, 2, 0, c) = 0.9f;
    const CompareResult r = CompareImages(a, b, Spec(Metric::kEdge, 0), &edges);
    EXPECT_TRUE(r.passed) << r.Summary();
    EXPECT_EQ(r.edgePixels, 2u);
    EXPECT_EQ(r.edgeMatched, 1u);
    EXPECT_EQ(r.edgeUnmatched, 1u);
    At(b, 0, 0, 2) = 0.3f;  // the interior pixel
    EXPECT_FALSE(CompareImages(a, b, Spec(Metric::kEdge, 0), &edges).passed);
}

TEST(ImageCompare, ImagesOfDifferentSizesFailEveryPixel) {
    const CompareResult r = CompareImages(Flat(4, 4, 0), Flat(4, 3, 0), Spec(Metric::kMaxAbs, 1));
    EXPECT_FALSE(r.passed);
    EXPECT_EQ(r.failing, 16u);
}

TEST(ImageCompare, Quantize16ClipsAndRoundsAsPovRayWrites) {
    Image img(4, 1, Vec3(0));
    const double values[4] = {-0.25, 0.5, 1.0 / 65535 * 2.5, 1.5};
    for (int i = 0; i < 4; ++i)
        for (int c = 0; c < 3; ++c) img.rgb[std::size_t(3 * i + c)] = values[i];
    const RgbImage q = Quantize16(img);
    EXPECT_EQ(q.At(0, 0, 0), 0.0f);
    EXPECT_EQ(q.At(1, 0, 0), float(32768.0 / 65535));  // floor(32767.5 + 0.5)
    EXPECT_EQ(q.At(2, 0, 0), float(3.0 / 65535));      // floor(2.5 + 0.5)
    EXPECT_EQ(q.At(3, 0, 0), 1.0f);
}

TEST(ImageCompare, MetricNamesRoundTrip) {
    for (Metric m : {Metric::kExact, Metric::kMaxAbs, Metric::kPercentOver, Metric::kEdge}) {
        Metric parsed;
        ASSERT_TRUE(ParseMetric(Name(m), &parsed));
        EXPECT_EQ(parsed, m);
    }
    Metric unused;
    EXPECT_FALSE(ParseMetric("psnr", &unused));
}

}  // namespace
}  // namespace slr
