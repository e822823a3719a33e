// SPDX-License-Identifier: MIT
// The SIMD renderer's incremental edge stepping reproduces the reference's exact coverage.
#include <gtest/gtest.h>

#include <random>

#include "reference/raster.h"
#include "simd/span_walker.h"

namespace slr::test {
namespace {

ScreenTriangle Oriented(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by, std::int64_t cx,
                        std::int64_t cy) {
    ScreenTriangle t;
    t.v[0].x = ax, t.v[0].y = ay, t.v[1].x = bx, t.v[1].y = by, t.v[2].x = cx, t.v[2].y = cy;
    if ((bx - ax) * (cy - ay) - (cx - ax) * (by - ay) < 0) std::swap(t.v[1], t.v[2]);
    return t;
}

TEST(SpanWalker, MatchesTheReferenceCoverageExactly) {
    std::mt19937_64 rng(3);
    const int w = 61, h = 47;
    std::size_t samples = 0, triangles = 0;
    for (int n = 0; n < 20000; ++n) {
        // Mostly small and on-screen, with sample-point and corner coordinates, sometimes huge.
        const bool huge = n % 50 == 0;
        std::uniform_int_distribution<std::int64_t> coord(huge ? -(std::int64_t(1) << 28) : -4 * 256,
                                                          huge ? (std::int64_t(1) << 28) : 66 * 256);
        std::uniform_int_distribution<int> snap(0, 2);
        auto c = [&] {
            std::int64_t v = coord(rng);
            const int s = snap(rng);
            if (s == 0) v = v / 256 * 256 + 128;
            if (s == 1) v = v / 256 * 256;
            return v;
        };
        const ScreenTriangle t = Oriented(c(), c(), c(), c(), c(), c());
        simd::SpanWalker walker(t, w, h);
        if (walker.Area2() == 0) continue;
        ++triangles;
        const auto cov = ref::SetupCoverage(t, h);
        std::vector<ref::Span> expected(h);
        for (int j = cov.rowBegin; j < cov.rowEnd; ++j) expected[j] = ref::CoveredSpan(cov, j, w);
        std::vector<ref::Span> got(h);
        simd::SpanWalker::Span s;
        while (walker.Next(s)) {
            ASSERT_FALSE(got[s.y].end > 0) << "row visited twice";
            got[s.y] = {s.x0, s.x1};
            for (int k = 0; k < 3; ++k) {
                const auto& e = cov.edges[k];
                ASSERT_EQ(s.edgeAtX0[k], e.Evaluate(ref::SampleCoordinate(s.x0), ref::SampleCoordinate(s.y)));
            }
        }
        for (int j = 0; j < h; ++j) {
            const bool e = !expected[j].Empty(), g = !got[j].Empty();
            ASSERT_EQ(e, g) << "triangle " << n << " row " << j;
            if (e) {
                ASSERT_EQ(expected[j].begin, got[j].begin) << "triangle " << n << " row " << j;
                ASSERT_EQ(expected[j].end, got[j].end) << "triangle " << n << " row " << j;
                samples += std::size_t(got[j].end - got[j].begin);
            }
        }
    }
    EXPECT_GT(triangles, 19000u);
    EXPECT_GT(samples, 1000000u);
}

}  // namespace
}  // namespace slr::test
