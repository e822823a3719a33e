// SPDX-License-Identifier: MIT
// The report's data: half floats and base64 against hand-encoded values, the histogram's bins
// at their edges, the log heat map's stops, the readout's pixel classes on a hand-made frame.
#include "harness/report_data.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

namespace slr::test {
namespace {

TEST(ReportData, HalfFloatsAsIeeeBinary16) {
    EXPECT_EQ(HalfFloat(0.0f), 0x0000);
    EXPECT_EQ(HalfFloat(-0.0f), 0x8000);
    EXPECT_EQ(HalfFloat(1.0f), 0x3C00);
    EXPECT_EQ(HalfFloat(0.5f), 0x3800);
    EXPECT_EQ(HalfFloat(-2.0f), 0xC000);
    EXPECT_EQ(HalfFloat(65504.0f), 0x7BFF);  // the largest half
    EXPECT_EQ(HalfFloat(65519.0f), 0x7BFF);  // rounds down to it
    EXPECT_EQ(HalfFloat(65520.0f), 0x7C00);  // ties to even: infinity
    EXPECT_EQ(HalfFloat(std::numeric_limits<float>::infinity()), 0x7C00);
    EXPECT_EQ(HalfFloat(std::nanf("")) & 0x7C00, 0x7C00);
    EXPECT_NE(HalfFloat(std::nanf("")) & 0x03FF, 0);
    EXPECT_EQ(HalfFloat(0.1f), 0x2E66);                   // 0.0999755859375
    EXPECT_EQ(HalfFloat(1.0f + 1.0f / 2048), 0x3C00);     // a tie: to even
    EXPECT_EQ(HalfFloat(1.0f + 3.0f / 2048), 0x3C02);     // a tie: to even (up)
    EXPECT_EQ(HalfFloat(std::ldexp(1.0f, -14)), 0x0400);  // the least normal
    EXPECT_EQ(HalfFloat(std::ldexp(1.0f, -24)), 0x0001);  // the least subnormal
    EXPECT_EQ(HalfFloat(std::ldexp(3.0f, -25)), 0x0002);  // 1.5 subnormal steps: to even
    EXPECT_EQ(HalfFloat(std::ldexp(1.0f, -25)), 0x0000);  // half a step: to even (0)
    EXPECT_EQ(HalfFloat(1e-7f), 0x0002);                  // 1.68 steps of 2^-24
}

TEST(ReportData, Base64AsRfc4648) {
    auto b64 = [](const char* s) { return Base64(reinterpret_cast<const std::uint8_t*>(s), std::strlen(s)); };
    EXPECT_EQ(b64(""), "");
    EXPECT_EQ(b64("M"), "TQ==");
    EXPECT_EQ(b64("Ma"), "TWE=");
    EXPECT_EQ(b64("Man"), "TWFu");
    EXPECT_EQ(b64("any carnal pleas"), "YW55IGNhcm5hbCBwbGVhcw==");
    const std::uint8_t high[] = {0xFF, 0xFE, 0xFD};
    EXPECT_EQ(Base64(high, 3), "//79");
}

Image Frame(int w, int h) {
    Image img;
    img.width = w;
    img.height = h;
    img.rgb.assign(std::size_t(w) * h * 3, 0.0f);
    img.depth.assign(std::size_t(w) * h, 0.0f);
    img.triangle.assign(std::size_t(w) * h, kNoTriangle);
    return img;
}

TEST(ReportData, HistogramBinsByHalfDecades) {
    Image img = Frame(8, 1);
    for (auto& t : img.triangle) t = 0;
    img.triangle[7] = kNoTriangle;  // not counted
    const std::vector<double> ratio = {0, 1e-5, std::pow(10.0, -3.5), 0.5, 1.0, 1.0000001, 11, 3};
    const auto bins = RatioHistogram(ratio, img);
    ASSERT_EQ(bins.size(), std::size_t(kHistogramBins));
    const std::vector<std::uint64_t> expected = {1, 2, 0, 0, 0, 0, 0, 0, 2, 1, 0, 1};
    EXPECT_EQ(bins, expected);
    EXPECT_DOUBLE_EQ(HistogramUpperEdge(8), 1.0);  // the budget closes bin 8
    EXPECT_EQ(HistogramUpperEdge(kHistogramBins - 1), std::numeric_limits<double>::infinity());
}

TEST(ReportData, LogMapStops) {
    const RgbImage map = LogRatioMap(5, 1, {0, 1e-4, 1, 10, 1e6});
    auto at = [&](int i, int c) { return map.rgb[std::size_t(3 * i + c)]; };
    EXPECT_EQ(at(0, 0) + at(0, 1) + at(0, 2), 0.0f);  // 0: black
    EXPECT_NEAR(at(1, 2), 0.30, 1e-6);                // 1e-4: dark blue
    EXPECT_NEAR(at(2, 0), 1.0, 1e-6);                 // the budget: yellow
    EXPECT_NEAR(at(2, 1), 0.9, 1e-6);
    EXPECT_NEAR(at(2, 2), 0.0, 1e-6);
    for (int c = 0; c < 3; ++c) {  // >= 10: white
        EXPECT_NEAR(at(3, c), 1.0, 1e-6);
        EXPECT_NEAR(at(4, c), 1.0, 1e-6);
    }
}

TEST(ReportData, PixelClasses) {
    Image img = Frame(5, 4);
    // Triangle 0 on columns 0..2, triangle 1 on columns 3..4 of rows 0..2; row 3 background.
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 5; ++i) img.triangle[img.Index(i, j)] = i < 3 ? 0 : 1;
    const auto cls = ClassifyPixels(img, {std::size_t(img.Index(0, 0))});
    auto at = [&](int i, int j) { return cls[img.Index(i, j)]; };
    EXPECT_EQ(at(0, 0), PixelClass::kAmbiguous);
    EXPECT_EQ(at(1, 1), PixelClass::kInterior);  // its 3x3 is all triangle 0
    EXPECT_EQ(at(2, 1), PixelClass::kEdge);      // next to triangle 1
    EXPECT_EQ(at(1, 2), PixelClass::kEdge);      // next to the background
    EXPECT_EQ(at(4, 0), PixelClass::kInterior);
    EXPECT_EQ(at(2, 3), PixelClass::kBackground);
}

}  // namespace
}  // namespace slr::test
