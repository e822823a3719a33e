// SPDX-License-Identifier: MIT
// The GL leg against hand-made screen triangles whose coverage is slr's by construction (the
// reference's exact edge functions and a z-buffer written here): edges through sample rows and
// columns, vertices on samples, shared edges, both windings, identical to llvmpipe's; a frame
// made with the other rule for horizontal edges differs at exactly their samples; a triangle
// beyond GL's unclipped range is counted, not compared; a depth order within float reach is a
// counted tie. llvmpipe must be there (the test command installs it): a missing driver fails.
#include "harness/gl/gl_raster.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

#include "core/fill_rule.h"
#include "reference/raster.h"

namespace slr::test {
namespace {

GlRasterizer* Gl() {
    std::string why;
    GlRasterizer* gl = GlRasterizer::Get(&why);
    if (!gl) ADD_FAILURE() << "llvmpipe: " << why;
    return gl;
}

// A triangle at depth z over Fixed.8 corners, ordered so that its edge functions are positive
// inside (ScreenTriangle's contract); the exact projection is the snapped one.
ScreenTriangle Tri(std::array<std::array<std::int64_t, 2>, 3> c, double z, bool backFacing = false) {
    const std::int64_t area = (c[1][0] - c[0][0]) * (c[2][1] - c[0][1]) - (c[2][0] - c[0][0]) * (c[1][1] - c[0][1]);
    if (area < 0) std::swap(c[1], c[2]);
    ScreenTriangle t;
    for (int k = 0; k < 3; ++k) {
        ScreenVertex& v = t.v[std::size_t(k)];
        v.x = c[std::size_t(k)][0], v.y = c[std::size_t(k)][1];
        v.sx = double(v.x) / 256, v.sy = double(v.y) / 256;
        v.zWin = z;
    }
    t.backFacing = backFacing;
    return t;
}

// slr's frame of these triangles: the reference's coverage (raster.h) and a z-buffer (the earlier
// triangle keeps a tie), written here for the test. bottomLeft: horizontal edges owned the other
// way round (a fill-rule fault).
Image Frame(const std::vector<ScreenTriangle>& tris, int w, int h, bool bottomLeft = false) {
    Image img(w, h, Vec3(0));
    std::vector<double> z(std::size_t(w) * std::size_t(h), std::numeric_limits<double>::infinity());
    for (std::uint32_t t = 0; t < tris.size(); ++t) {
        ref::TriangleCoverage cov = ref::SetupCoverage(tris[t], h);
        if (bottomLeft)
            for (auto& e : cov.edges)
                if (e.dy == 0) e.topLeft = !e.topLeft;
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                if (!ref::SampleCovered(cov, i, j)) continue;
                const double d = SnappedDepthAt(tris[t], i, j);
                if (d < z[img.Index(i, j)]) z[img.Index(i, j)] = d, img.triangle[img.Index(i, j)] = t;
            }
    }
    return img;
}

constexpr std::int64_t S(int pixel) { return 256 * std::int64_t(pixel) + 128; }  // a sample's coordinate

std::vector<ScreenTriangle> EdgesThroughSamples() {
    return {
        // Two triangles sharing a horizontal edge along sample row 10 (x 4..28), one above, one below.
        Tri({{{S(4), S(10)}, {S(28), S(10)}, {S(16), S(2)}}}, 0.5),
        Tri({{{S(4), S(10)}, {S(28), S(10)}, {S(16), S(20)}}}, 0.5, true),
        // Two sharing a vertical edge along sample column 40 (y 2..30).
        Tri({{{S(40), S(2)}, {S(40), S(30)}, {S(33), S(16)}}}, 0.4),
        Tri({{{S(40), S(2)}, {S(40), S(30)}, {S(50), S(16)}}}, 0.4, true),
        // Vertices on samples, off the grid of whole pixels, and a sliver.
        Tri({{{S(2) + 77, S(40) - 3}, {S(60), S(44)}, {S(30), S(60) + 100}}}, 0.6),
        Tri({{{S(5), S(50)}, {S(61), S(52)}, {S(5), S(51)}}}, 0.3),
        // A right triangle with horizontal top and bottom edges through sample rows, nearer.
        Tri({{{S(44), S(34)}, {S(62), S(34)}, {S(44), S(46)}}}, 0.2),
    };
}

TEST(GlRaster, EdgesThroughSamplesAreCoveredAsByTheReference) {
    GlRasterizer* gl = Gl();
    if (!gl) return;
    const auto tris = EdgesThroughSamples();
    const GlComparison c = gl->Compare(tris, Frame(tris, 64, 64));
    ASSERT_TRUE(c.ran) << c.skipped;
    EXPECT_EQ(c.Differing(), 0u) << c.Summary();
    EXPECT_EQ(c.samplesCompared, 64u * 64u);
    EXPECT_EQ(c.excludedTriangles, 0u);
    EXPECT_LE(c.maxDepthErrorOverTolerance, 1.0);
    EXPECT_NE(c.renderer.find("llvmpipe"), std::string::npos) << c.renderer;
}

TEST(GlRaster, TheOtherRuleForHorizontalEdgesDiffersAtTheirSamples) {
    GlRasterizer* gl = Gl();
    if (!gl) return;
    const auto tris = EdgesThroughSamples();
    const Image right = Frame(tris, 64, 64), wrong = Frame(tris, 64, 64, true);
    std::size_t changed = 0;
    for (std::size_t k = 0; k < right.triangle.size(); ++k) changed += right.triangle[k] != wrong.triangle[k];
    ASSERT_GT(changed, 10u);  // the shared row 10 and the right triangle's rows 34 and 46
    const GlComparison c = gl->Compare(tris, wrong);
    ASSERT_TRUE(c.ran) << c.skipped;
    EXPECT_EQ(c.Differing(), changed) << c.Summary();
    EXPECT_EQ(c.differingPixels.size(), changed);
}

TEST(GlRaster, ATriangleBeyondGlsRangeIsCountedNotCompared) {
    GlRasterizer* gl = Gl();
    if (!gl) return;
    std::vector<ScreenTriangle> tris = EdgesThroughSamples();
    tris.push_back(Tri({{{S(0) - 128, S(56)}, {S(40000), S(58)}, {S(0) - 128, S(63) + 100}}}, 0.1));
    const Image frame = Frame(tris, 64, 64);
    std::size_t itsSamples = 0;
    for (std::uint32_t id : frame.triangle) itsSamples += id == tris.size() - 1;
    ASSERT_GT(itsSamples, 0u);
    const GlComparison c = gl->Compare(tris, frame);
    ASSERT_TRUE(c.ran) << c.skipped;
    EXPECT_EQ(c.excludedTriangles, 1u);
    EXPECT_EQ(c.excludedSamples, itsSamples);
    EXPECT_EQ(c.samplesCompared, 64u * 64u - itsSamples);
    EXPECT_EQ(c.Differing(), 0u) << c.Summary();
}

TEST(GlRaster, ADepthOrderWithinFloatReachIsACountedTie) {
    GlRasterizer* gl = Gl();
    if (!gl) return;
    // The second triangle 1e-12 nearer: the reference's double depths take it, llvmpipe's float
    // depths cannot tell them apart and keep the first.
    const std::vector<ScreenTriangle> tris = {Tri({{{S(2), S(2)}, {S(30), S(3)}, {S(4), S(30)}}}, 0.7),
                                              Tri({{{S(2), S(2)}, {S(30), S(3)}, {S(4), S(30)}}}, 0.7 - 1e-12)};
    const Image frame = Frame(tris, 32, 32);
    std::size_t second = 0;
    for (std::uint32_t id : frame.triangle) second += id == 1;
    ASSERT_GT(second, 100u);
    const GlComparison c = gl->Compare(tris, frame);
    ASSERT_TRUE(c.ran) << c.skipped;
    EXPECT_EQ(c.ties, second) << c.Summary();
    EXPECT_EQ(c.Differing(), 0u) << c.Summary();
    // 1e-3 nearer is beyond any tie: then it is a difference.
    const std::vector<ScreenTriangle> apart = {tris[0], Tri({{{S(2), S(2)}, {S(30), S(3)}, {S(4), S(30)}}}, 0.699)};
    const Image wrong = Frame({apart[1], apart[0]}, 32, 32);  // ids swapped: the far one "wins"
    const GlComparison d = gl->Compare(apart, wrong);
    EXPECT_GT(d.Differing(), 100u) << d.Summary();
}

}  // namespace
}  // namespace slr::test
