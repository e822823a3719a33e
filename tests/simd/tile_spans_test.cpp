// SPDX-License-Identifier: MIT
// TileSpansKernel on every target: a triangle's spans in a tile, bit for bit the span walker's
// (the int64 stepping of simd/span_walker.cpp) with TileSpans' barycentrics.
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "simd/dispatch.h"
#include "simd/span_walker.h"
#include "tests/simd/target_param.h"

namespace slr::test {
namespace {

class TileSpans : public TargetTest {};

// The walker's spans with the barycentrics as TileSpans computes them beside it.
std::vector<simd::SpanInput> WalkerSpans(const simd::TileSpansInput& in, int x1, int y1) {
    const simd::TriangleWalk& w = *in.walk;
    std::vector<simd::SpanInput> out;
    simd::SpanWalker walker(w.edges, in.tileX0, x1, in.tileY0, y1);
    simd::SpanWalker::Span span;
    while (walker.Next(span)) {
        const double dx = span.x0 + 0.5 - w.p0x, dy = span.y + 0.5 - w.p0y;
        out.push_back({span.y - in.tileY0, span.x0 - in.tileX0, span.x1 - in.tileX0,
                       float((dx * w.ey2 - dy * w.ex2) * w.invArea), float((w.ex1 * dy - w.ey1 * dx) * w.invArea),
                       w.db1, w.db2});
    }
    return out;
}

// Triangles of every size the kernel takes (to 2^24 subpixels), slivers and edges whose dx is a
// multiple of dy or one off (quotients exact or nearly), in tiles that cut them anywhere.
TEST_P(TileSpans, AreTheSpanWalkersBitForBit) {
    const simd::TileSpansFunction kernel = simd::GetTileSpansFunction(GetParam());
    std::mt19937_64 rng(11);
    std::uniform_int_distribution<int> bits(2, 23), tileOrigin(0, 150), tileSize(1, 140);
    std::size_t spans = 0, triangles = 0;
    for (int n = 0; n < 20000; ++n) {
        const std::int64_t range = std::int64_t(1) << bits(rng);
        std::uniform_int_distribution<std::int64_t> coord(-range, range), near(0, 160 * 256);
        ScreenTriangle t;
        for (ScreenVertex& v : t.v) v.x = near(rng) + coord(rng), v.y = near(rng) + coord(rng);
        if (n % 3 == 1) {  // edge 0 -> 1 with dx = m dy + {-1, 0, 1}
            std::uniform_int_distribution<std::int64_t> dy(1, 3000), m(-40, 40);
            std::uniform_int_distribution<int> off(-1, 1);
            const std::int64_t d = dy(rng);
            t.v[1].x = t.v[0].x + m(rng) * d + off(rng), t.v[1].y = t.v[0].y + d;
        }
        const std::int64_t area2 =
            (t.v[1].x - t.v[0].x) * (t.v[2].y - t.v[0].y) - (t.v[2].x - t.v[0].x) * (t.v[1].y - t.v[0].y);
        if (area2 < 0) std::swap(t.v[1], t.v[2]);
        simd::TriangleWalk w;
        const simd::EdgeSetup& setup = w.edges = simd::SpanWalker::Prepare({&t.v[0], &t.v[1], &t.v[2]});
        ASSERT_TRUE(setup.exactInDouble);
        simd::TileSpansInput in;
        in.walk = &w;
        in.tileX0 = tileOrigin(rng), in.tileY0 = tileOrigin(rng);
        const int x1 = in.tileX0 + tileSize(rng), y1 = in.tileY0 + tileSize(rng);
        in.xMin = in.tileX0, in.xMax = x1 - 1;
        in.rowBegin = int(std::clamp<std::int64_t>(setup.firstRow, in.tileY0, y1));
        in.rowEnd = int(std::clamp<std::int64_t>(setup.endRow, in.tileY0, y1));
        w.p0x = t.v[0].x / 256.0, w.p0y = t.v[0].y / 256.0;
        w.ex1 = (t.v[1].x - t.v[0].x) / 256.0, w.ey1 = (t.v[1].y - t.v[0].y) / 256.0;
        w.ex2 = (t.v[2].x - t.v[0].x) / 256.0, w.ey2 = (t.v[2].y - t.v[0].y) / 256.0;
        w.invArea = 1.0 / (w.ex1 * w.ey2 - w.ex2 * w.ey1);
        w.db1 = 0.25f, w.db2 = -0.5f;
        std::vector<simd::SpanInput> out(std::size_t(in.rowEnd - in.rowBegin) + 1);
        in.out = out.data();
        const std::vector<simd::SpanInput> expected = WalkerSpans(in, x1, y1);
        const int got = kernel(in);
        ASSERT_EQ(got, int(expected.size())) << "triangle " << n;
        for (std::size_t k = 0; k < expected.size(); ++k) {
            const simd::SpanInput &a = out[k], &e = expected[k];
            ASSERT_TRUE(a.y == e.y && a.x0 == e.x0 && a.x1 == e.x1)
                << "triangle " << n << " span " << k << ": row " << a.y << " [" << a.x0 << ", " << a.x1
                << ") against row " << e.y << " [" << e.x0 << ", " << e.x1 << ")";
            ASSERT_EQ(std::memcmp(&a, &e, sizeof a), 0) << "triangle " << n << " span " << k << ": barycentrics";
        }
        spans += expected.size();
        triangles += !expected.empty();
    }
    EXPECT_GT(triangles, 3000u);  // (the rest miss their tile)
    EXPECT_GT(spans, 100000u);
}

SLR_INSTANTIATE_FOR_ALL_TARGETS(TileSpans);

}  // namespace
}  // namespace slr::test
