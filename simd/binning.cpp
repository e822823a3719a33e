// SPDX-License-Identifier: MIT
// Binning: screen triangles into tiles by a counting sort, submission order kept in every tile.
#include "simd/binning.h"

#include <algorithm>
#include <climits>

#include "simd/renderer_state.h"

namespace slr::simd {

Bins BinTriangles(const ScreenGeometry& g, int width, int height, int tileSize, int tilesX, int tilesY) {
    Bins bins;
    BinTriangles(g, width, height, tileSize, tilesX, tilesY, bins);
    return bins;
}

std::array<int, 4> TileBounds(const ScreenGeometry& g, std::size_t t, int width, int height, int tileSize) {
    const auto& v = g.triangles[t].v;
    return TileBounds({&g.vertices[v[0]], &g.vertices[v[1]], &g.vertices[v[2]]}, width, height, tileSize);
}

std::array<int, 4> TileBounds(const std::array<const ScreenVertex*, 3>& corners, int width, int height, int tileSize) {
    // The tiles the triangle's covered-sample bounding box touches.
    return TileBoundsOf(*corners[0], *corners[1], *corners[2], width, height, tileSize);
}

void BinTriangles(const ScreenGeometry& g, int width, int height, int tileSize, int tilesX, int tilesY, Bins& bins) {
    bins.bounds.resize(g.size());
    for (std::size_t t = 0; t < g.size(); ++t) bins.bounds[t] = TileBounds(g, t, width, height, tileSize);
    SortIntoBins(tilesX, tilesY, bins);
}

void SortIntoBins(int tilesX, int tilesY, Bins& bins) {
    // Counting sort of (tile, triangle) pairs, keeping submission order within each tile.
    const std::vector<std::array<int, 4>>& bounds = bins.bounds;
    bins.start.assign(std::size_t(tilesX) * std::size_t(tilesY) + 1, 0);
    for (const auto& b : bounds)
        for (int ty = b[2]; ty < b[3]; ++ty)
            for (int tx = b[0]; tx < b[1]; ++tx)
                ++bins.start[std::size_t(ty) * std::size_t(tilesX) + std::size_t(tx) + 1];
    for (std::size_t i = 1; i < bins.start.size(); ++i) bins.start[i] += bins.start[i - 1];
    bins.tris.resize(bins.start.back());
    std::vector<std::uint32_t>& fill = bins.fill;
    fill.assign(bins.start.begin(), bins.start.end() - 1);
    for (std::size_t t = 0; t < bounds.size(); ++t) {
        const auto& b = bounds[t];
        for (int ty = b[2]; ty < b[3]; ++ty)
            for (int tx = b[0]; tx < b[1]; ++tx)
                bins.tris[fill[std::size_t(ty) * std::size_t(tilesX) + std::size_t(tx)]++] = std::uint32_t(t);
    }
}

// The counting sort's middle, tile by tile: the chunks' triangle counts become the places
// where each chunk's triangles go in the bins (chunk after chunk: submission order), and the
// tile goes to the tile phase's list of the thread that set up most of its triangles (their
// constants and walks are in its cache, and it rewrites them next frame without taking them
// from another core's).
void LayOutBins(RendererState& state) {
    const std::size_t workers = std::size_t(state.threads),
                      tiles = std::size_t(state.tilesX) * std::size_t(state.tilesY);
    const std::size_t chunks = state.frontEnd.chunks.size(), stride = state.frontEnd.tileStride;
    state.schedule.covered.resize(workers);
    for (auto& list : state.schedule.covered) list.clear();
    state.schedule.empty.clear();
    state.bins.start.resize(tiles + 1);
    std::vector<std::uint32_t>& mine = state.frontEnd.perWorker;
    mine.resize(workers);
    std::uint32_t place = 0;
    for (std::size_t tile = 0; tile < tiles; ++tile) {
        state.bins.start[tile] = place;
        std::fill(mine.begin(), mine.end(), 0u);
        for (std::size_t c = 0; c < chunks; ++c) {
            std::uint32_t& count = state.frontEnd.tileCounts[c * stride + tile];  // -> the chunk's first place
            const std::uint32_t n = count;
            mine[state.frontEnd.chunks[c].setUpBy] += n;
            count = place;
            place += n;
        }
        if (place == state.bins.start[tile])
            state.schedule.empty.push_back(std::uint32_t(tile));
        else
            state.schedule.covered[std::size_t(std::max_element(mine.begin(), mine.end()) - mine.begin())].push_back(
                std::uint32_t(tile));
    }
    state.bins.start[tiles] = place;
    state.bins.tris.resize(place);
    for (std::size_t i = 0; i <= workers; ++i) state.schedule.next[i].next.store(0, std::memory_order_relaxed);
}

}  // namespace slr::simd
