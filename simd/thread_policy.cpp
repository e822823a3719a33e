// SPDX-License-Identifier: MIT
// How a frame's work is shared between threads: front-end chunks balanced to each
// thread's pace, set-ups alternated between frames, per-thread scratch.
#include <algorithm>

#include "simd/renderer_state.h"

namespace slr::simd {

// The cores of this machine are not equally fast, and which is the slower changes from one
// minute to the next (docs/performance.md). The chunks are
// resized to what each thread managed this frame: a chunk's share of the mesh moves a quarter
// of the way towards share / time, normalised (a quarter: one frame's times are noisy), within
// half to one and a half of an equal share. The triangles' shares follow the vertex stage and
// set-up; the vertices', lighting (Gouraud).
void BalanceChunks(RendererState& state) {
    std::vector<FrontEndChunk>& chunks = state.frontEnd.chunks;
    auto balance = [&](double FrontEndChunk::*share, double FrontEndChunk::*milliseconds) {
        const double equal = 1.0 / double(chunks.size());
        double rates = 0;
        for (const FrontEndChunk& c : chunks) {
            if (!(c.*milliseconds > 0)) return;  // (a chunk without a timing: keep the split)
            rates += c.*share / c.*milliseconds;
        }
        double total = 0;
        for (FrontEndChunk& c : chunks) {
            const double target = c.*share / c.*milliseconds / rates;
            c.*share = std::clamp(0.75 * c.*share + 0.25 * target, 0.5 * equal, 1.5 * equal);
            total += c.*share;
        }
        for (FrontEndChunk& c : chunks) c.*share /= total;
    };
    balance(&FrontEndChunk::share, &FrontEndChunk::milliseconds);
    balance(&FrontEndChunk::vertexShare, &FrontEndChunk::lightMilliseconds);
    SplitChunks(state);
}

// Each chunk's world triangles and vertices from the shares.
void SplitChunks(RendererState& state) {
    double triangles = 0, vertices = 0;
    for (FrontEndChunk& c : state.frontEnd.chunks) {
        c.worldBegin = std::size_t(triangles * double(state.world.triangles.size()));
        c.vertexBegin = std::size_t(vertices * double(state.world.positions.size()));
        triangles += c.share, vertices += c.vertexShare;
        const bool last = &c == &state.frontEnd.chunks.back();
        c.worldEnd = last ? state.world.triangles.size()
                          : std::min(state.world.triangles.size(),
                                     std::size_t(triangles * double(state.world.triangles.size())));
        c.vertexEnd =
            last ? state.world.positions.size()
                 : std::min(state.world.positions.size(), std::size_t(vertices * double(state.world.positions.size())));
        c.milliseconds = c.lightMilliseconds = 0;
    }
}

// With several threads, the set-up of the frame before last: the other core read part of last
// frame's (the tiles it drew or helped with), and rewriting those lines would first take them
// back; by now they have mostly left its cache (docs/performance-log.md, "alternating set-ups").
void AlternateSetUps(RendererState& state) {
    std::swap(state.setUp, state.spareSetUp);
    std::swap(state.bins.bounds, state.spareBounds);
}

// Per-thread state for the pool's size: front-end chunks of equal shares, tile scratch.
void ConfigureThreads(RendererState& state) {
    state.helperRunsBefore = state.pool->participation().helperRuns;
    state.frontEnd.vertexStages.resize(std::size_t(state.threads));
    state.schedule.next = std::make_unique<TileSchedule::Counter[]>(std::size_t(state.threads) + 1);
    const std::size_t workers = std::size_t(state.threads);
    state.frontEnd.chunks.assign(workers, FrontEndChunk{});
    state.frontEnd.ownChunks.assign(workers, {});
    for (std::size_t c = 0; c < workers; ++c) {
        state.frontEnd.chunks[c].share = state.frontEnd.chunks[c].vertexShare = 1.0 / double(workers);
        state.frontEnd.ownChunks[c].push_back(std::uint32_t(c));
    }
    SplitChunks(state);
    state.frontEnd.madeChunks.assign(workers, {});
    state.frontEnd.setUpChunks.assign(workers, {});
    state.scratch.resize(std::size_t(state.threads));
    const std::size_t tile = std::size_t(state.tileStride) * std::size_t(state.tileSize) + kRowPadding;
    for (TileScratch& s : state.scratch) {
        s.r.resize(tile);
        s.g.resize(tile);
        s.b.resize(tile);
        s.z.resize(tile);
        s.id.resize(tile);
        s.spans.resize(std::size_t(state.tileSize));
        std::size_t planes = 0;
        if (state.shadows && state.shadows->method == ShadowMethod::kVolume) planes = state.shadows->volumes.size();
        if (state.shadows && state.shadows->method == ShadowMethod::kProjected)
            planes = state.shadows->projected.size() * std::size_t(state.shadows->numPlanes);
        s.vis.assign(planes, TilePlane<float>(tile, 1.0f));
        s.visPtr.clear();
        for (const auto& v : s.vis) s.visPtr.push_back(v.data());
        s.stencil.assign(state.shadows && state.shadows->method == ShadowMethod::kVolume ? tile : 0, 0);
        const std::size_t lights = std::size_t(state.params.lights.numDirectional + state.params.lights.numPoint);
        s.polygonLightColours.assign(GouraudLightTerms(state.params) ? lights * kLightColourFloats : 0, 0.0f);
    }
}

}  // namespace slr::simd
