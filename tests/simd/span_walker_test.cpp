// SPDX-License-Identifier: MIT
// The SIMD renderer's incremental edge stepping reproduces the reference's exact coverage.
#include "simd/span_walker.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "reference/raster.h"

namespace slr::test {
namespace {

ScreenTriangle Oriented(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by, std::int64_t cx,
                        std::int64_t cy) {
    ScreenTriangle t;
    t.v[0].x = ax, t.v[0].y = ay, t.v[1].x = bx, t.v[1].y = by, t.v[2].x = cx, t.v[2].y = cy;
    if ((bx - ax) * (cy - ay) - (cx - ax) * (by - ay) < 0) std::swap(t.v[1], t.v[2]);
    return t;
}

// The frame's edge set-up takes its row bounds by shifts; they must be the int64 divisions',
// on triangles of every size (to 2^28 subpixels, the guard band's reach).
TEST(SpanWalker, FastSetUpIsTheIntegerDivisions) {
    std::mt19937_64 rng(5);
    std::uniform_int_distribution<int> bits(1, 28);
    std::size_t compared = 0, exactInDouble = 0;
    for (int n = 0; n < 50000; ++n) {
        const std::int64_t range = std::int64_t(1) << bits(rng);
        std::uniform_int_distribution<std::int64_t> coord(-range, range);
        const ScreenTriangle t = Oriented(coord(rng), coord(rng), coord(rng), coord(rng), coord(rng), coord(rng));
        const std::array<const ScreenVertex*, 3> v = {&t.v[0], &t.v[1], &t.v[2]};
        simd::EdgeSetup fast, exact;
        simd::SpanWalker::Prepare(v, fast, simd::SpanWalker::Division::kShifts);
        simd::SpanWalker::Prepare(v, exact, simd::SpanWalker::Division::kInteger);
        ASSERT_EQ(std::memcmp(&fast, &exact, sizeof fast), 0) << "triangle " << n;
        // Below 2^24 subpixels exactly: the kernel's range (simd/span_kernel.h).
        bool below = true;
        for (const ScreenVertex& c : t.v) below &= std::abs(c.x) < (1 << 24) && std::abs(c.y) < (1 << 24);
        ASSERT_EQ(fast.exactInDouble, below) << "triangle " << n;
        exactInDouble += below;
        ++compared;
    }
    EXPECT_EQ(compared, 50000u);
    EXPECT_GT(exactInDouble, 10000u);
    EXPECT_LT(exactInDouble, 45000u);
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
        const simd::EdgeSetup setup = simd::SpanWalker::Prepare({&t.v[0], &t.v[1], &t.v[2]});
        simd::SpanWalker walker(setup, 0, w, 0, h);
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
            for (int k = 0; k < 3; ++k) {  // the same edges, from the same vertices
                const auto& e = cov.edges[k];
                ASSERT_EQ(simd::SpanWalker::EdgeAt(setup, k, s.x0, s.y),
                          e.Evaluate(ref::SampleCoordinate(s.x0), ref::SampleCoordinate(s.y)));
            }
        }
        // The same triangle walked in tiles (one EdgeSetup, several windows, as the renderer walks
        // it): each window's spans are the full ones clipped to it.
        for (int tile = 0; tile < 3; ++tile) {
            std::uniform_int_distribution<int> xs(0, w), ys(0, h);
            int tx0 = xs(rng), tx1 = xs(rng), ty0 = ys(rng), ty1 = ys(rng);
            if (tx0 > tx1) std::swap(tx0, tx1);
            if (ty0 > ty1) std::swap(ty0, ty1);
            std::vector<ref::Span> clipped(h);
            simd::SpanWalker tiled(setup, tx0, tx1, ty0, ty1);
            while (tiled.Next(s)) {
                ASSERT_TRUE(s.y >= ty0 && s.y < ty1 && s.x0 >= tx0 && s.x1 <= tx1 && s.x0 < s.x1);
                clipped[s.y] = {s.x0, s.x1};
            }
            for (int j = 0; j < h; ++j) {
                const int begin = std::max(expected[j].begin, tx0), end = std::min(expected[j].end, tx1);
                const bool e = !expected[j].Empty() && j >= ty0 && j < ty1 && begin < end;
                ASSERT_EQ(e, !clipped[j].Empty()) << "triangle " << n << " tile " << tile << " row " << j;
                if (e) {
                    ASSERT_EQ(begin, clipped[j].begin) << "triangle " << n << " row " << j;
                    ASSERT_EQ(end, clipped[j].end) << "triangle " << n << " row " << j;
                }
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
