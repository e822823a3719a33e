// SPDX-License-Identifier: MIT
// TileBoundsOf: the tiles of a triangle's covered-sample bounding box, whose divisions by the
// tile size are multiplications by a reciprocal (simd/binning.h: exact below 2^14 pixels).
#include "simd/binning.h"

#include <array>
#include <cstdint>

#include <gtest/gtest.h>

#include "simd/renderer.h"

namespace slr::test {
namespace {

struct Corner {
    std::int64_t x, y;
};

// A corner at the centre of pixel (i, j): its covered-sample box is that pixel alone.
Corner AtCentre(int i, int j) {
    return {std::int64_t(i) * kSubpixelScale + kSubpixelScale / 2,
            std::int64_t(j) * kSubpixelScale + kSubpixelScale / 2};
}

// Every pixel column of the largest image, for every tile size the renderer takes: the tile
// is the column's integer quotient.
TEST(TileBounds, AreTheIntegerQuotientsForEveryTileSizeAndPixel) {
    std::size_t checked = 0;
    for (int d = simd::kMinTileSize; d <= simd::kMaxTileSize; ++d)
        for (int v = 0; v < kMaxImageSide; ++v) {
            const Corner c = AtCentre(v, kMaxImageSide - 1 - v);
            const std::array<int, 4> got = simd::TileBoundsOf(c, c, c, kMaxImageSide, kMaxImageSide, d);
            const int column = v / d, row = (kMaxImageSide - 1 - v) / d;
            ASSERT_EQ(got, (std::array<int, 4>{column, column + 1, row, row + 1})) << "pixel " << v << ", tile " << d;
            ++checked;
        }
    EXPECT_EQ(checked, std::size_t(simd::kMaxTileSize - simd::kMinTileSize + 1) * kMaxImageSide);
}

// Beyond 2^14 pixels (a scene not from a file) the bounds are divided as such.
TEST(TileBounds, BeyondTheLoadersSidesAreDivided) {
    const int side = 3 << 20, d = 1000;
    for (int v : {0, 999, 1000, (1 << 14) + 7, (3 << 20) - 1}) {
        const Corner c = AtCentre(v, v);
        EXPECT_EQ(simd::TileBoundsOf(c, c, c, side, side, d), (std::array<int, 4>{v / d, v / d + 1, v / d, v / d + 1}))
            << "pixel " << v;
    }
}

// A triangle's box: from the first sample at or right of its leftmost corner to the last at or
// left of its rightmost, clamped to the image; none inside gives no tiles.
TEST(TileBounds, SpanTheCoveredSampleBox) {
    const Corner a{3 * 256 + 129, 10 * 256}, b{300 * 256 + 127, 20 * 256 + 128}, c{40 * 256, 200 * 256 + 200};
    // Columns 4 .. 299, rows 10 .. 200 (the sample line of row 10 is at 10 * 256 + 128).
    EXPECT_EQ(simd::TileBoundsOf(a, b, c, 1024, 768, 64), (std::array<int, 4>{0, 5, 0, 4}));
    EXPECT_EQ(simd::TileBoundsOf(a, b, c, 250, 768, 64), (std::array<int, 4>{0, 4, 0, 4}));  // clamped
    const Corner p{5 * 256 + 129, 5 * 256 + 129}, q{5 * 256 + 200, 5 * 256 + 140}, r{5 * 256 + 150, 5 * 256 + 250};
    EXPECT_EQ(simd::TileBoundsOf(p, q, r, 1024, 768, 64), (std::array<int, 4>{0, 0, 0, 0}));  // no sample inside
}

}  // namespace
}  // namespace slr::test
