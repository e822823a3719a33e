// SPDX-License-Identifier: MIT
// Binning: which screen triangles touch which tile, in submission order.
#pragma once

#include <array>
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
void SortIntoBins(int tilesX, int tilesY, Bins& bins);

}  // namespace slr::simd
