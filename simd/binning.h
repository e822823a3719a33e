// SPDX-License-Identifier: MIT
// Binning: which screen triangles touch which tile, in submission order.
#pragma once

#include <algorithm>
#include <array>
#include <climits>
#include <cstdint>
#include <vector>

#include "core/vertex_stage.h"

namespace slr::simd {

// Triangles per tile, in submission order: tile t holds tris[start[t] .. start[t + 1]).
struct Bins {
    std::vector<std::uint32_t> start, tris;
    // Working memory of BinTriangles, kept so that binning every frame does not allocate.
    std::vector<std::array<int, 4>> bounds;  // per triangle: tile columns [0, 1), rows [2, 3)
    std::vector<std::uint32_t> fill;
};

// Bins of tiles tileSize pixels a side.
Bins BinTriangles(const ScreenGeometry& geometry, int width, int height, int tileSize, int tilesX, int tilesY);
// The same into bins, reusing its memory.
void BinTriangles(const ScreenGeometry& geometry, int width, int height, int tileSize, int tilesX, int tilesY,
                  Bins& bins);
// Its two parts: the tile columns [0, 1) and rows [2, 3) that triangle t's covered-sample
// bounding box touches (per triangle, so in parallel), and the counting sort of bins.bounds.
std::array<int, 4> TileBounds(const ScreenGeometry& geometry, std::size_t t, int width, int height, int tileSize);
std::array<int, 4> TileBounds(const std::array<const ScreenVertex*, 3>& v, int width, int height, int tileSize);
// The same from the snapped x, y (Fixed.8) of any kind of corner.
template <class Corner>
std::array<int, 4> TileBoundsOf(const Corner& a, const Corner& b, const Corner& c, int width, int height,
                                int tileSize) {
    const std::int64_t half = kSubpixelScale / 2;
    auto first = [&](std::int64_t v) {
        return std::clamp<std::int64_t>((v - half + kSubpixelScale - 1) >> 8, 0, INT32_MAX);
    };
    auto last = [&](std::int64_t v) { return std::clamp<std::int64_t>((v - half) >> 8, -1, INT32_MAX); };
    const std::int64_t minX = std::min({a.x, b.x, c.x}), maxX = std::max({a.x, b.x, c.x});
    const std::int64_t minY = std::min({a.y, b.y, c.y}), maxY = std::max({a.y, b.y, c.y});
    const std::int64_t px0 = first(minX), px1 = std::min<std::int64_t>(last(maxX), width - 1);
    const std::int64_t py0 = first(minY), py1 = std::min<std::int64_t>(last(maxY), height - 1);
    if (px0 > px1 || py0 > py1) return {0, 0, 0, 0};
    // All four lie in [0, width or height) here. v / d for the tile size d as a multiplication
    // by m = ceil(2^32 / d) = (2^32 + r) / d, 0 <= r < d: v m / 2^32 = v / d + v r / (d 2^32),
    // and the floor is v / d's as long as v r / (d 2^32) < 1 / d (the fraction of v / d is at
    // most 1 - 1 / d), that is v r < 2^32: so for v < 2^14 (a loaded scene's sides are at most
    // kMaxImageSide) and d < 2^18. (The compiler hoists m out of a loop of calls: a division per
    // triangle instead of four.)
    static_assert(kMaxImageSide <= (1 << 14));
    if (width > (1 << 14) || height > (1 << 14) || tileSize >= (1 << 18))
        return {int(px0) / tileSize, int(px1) / tileSize + 1, int(py0) / tileSize, int(py1) / tileSize + 1};
    const std::uint64_t m = ((std::uint64_t(1) << 32) + std::uint64_t(tileSize) - 1) / std::uint64_t(tileSize);
    auto tile = [m](std::int64_t v) { return int((std::uint64_t(v) * m) >> 32); };
    return {tile(px0), tile(px1) + 1, tile(py0), tile(py1) + 1};
}
void SortIntoBins(int tilesX, int tilesY, Bins& bins);

}  // namespace slr::simd
