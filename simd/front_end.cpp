// SPDX-License-Identifier: MIT
// The front end: the vertex stage, triangle set-up and each tile's triangle count, by chunks.
#include <chrono>

#include "simd/renderer_state.h"

namespace slr::simd {

// The vertex stage, triangle set-up and binning on every worker, by chunks of the world's
// triangles, one per thread, in order: a chunk's screen triangles are the one-thread stage's,
// in order, and the frame numbers them chunk after chunk, so that any split gives the same
// frame. Each thread runs its own chunk into its own screen geometry (WorkerPool::RunOwned: or
// another's, not yet started when it is done), sets up the chunk it made (its vertices still
// in its cache) and counts its triangles per tile; the counts give every chunk its places in
// the bins, and the thread that set a chunk up writes them. The screen geometry never leaves
// its thread.
void RunFrontEnd(RendererState& state, const VertexColours& colours) {
    const std::size_t workers = std::size_t(state.threads), chunks = state.frontEnd.chunks.size();
    const std::size_t tiles = std::size_t(state.tilesX) * std::size_t(state.tilesY);
    const bool perspective = state.params.perspectiveInterpolation && state.camera.perspective;
    state.frontEnd.partialGeometry.resize(workers);
    std::vector<VertexStageStats> partialStats(workers);
    for (auto& list : state.frontEnd.madeChunks) list.clear();
    state.pool->RunOwned(state.frontEnd.ownChunks, [&](int w, const WorkerPool::NextItem& next) {
        const std::size_t i = std::size_t(w);
        VertexStageStats counts;  // on this thread's stack: adjacent counters would share a cache line
        ScreenGeometry& part = state.frontEnd.partialGeometry[i].geometry;
        std::vector<std::uint32_t>& made = state.frontEnd.madeChunks[i];
        VertexStageRunner& stage = state.frontEnd.vertexStages[i];
        const VertexStageRunner::Job job{state.camera, state.world, state.scene.render.cull, colours};
        if (workers == 1) {  // the whole mesh: its vertices transformed up front, in order
            stage.Run(job, part, &counts);
            state.frontEnd.chunks[0].localBegin = 0, state.frontEnd.chunks[0].localEnd = part.size();
            made.push_back(0);
        } else {
            // Chunks one after another into this thread's geometry, each timed (BalanceChunks).
            stage.Start(job, part, &counts);
            for (std::uint32_t c; next(c);) {
                const Clock::time_point start = Clock::now();
                FrontEndChunk& chunk = state.frontEnd.chunks[c];
                chunk.localBegin = part.size();
                chunk.madeBy = i;
                made.push_back(c);
                stage.Append(chunk.worldBegin, chunk.worldEnd);
                chunk.localEnd = part.size();
                chunk.milliseconds = Milliseconds(Clock::now() - start);
            }
        }
        partialStats[i] = counts;
    });
    std::size_t total = 0;
    for (FrontEndChunk& chunk : state.frontEnd.chunks) chunk.first = total, total += chunk.localEnd - chunk.localBegin;
    for (const VertexStageStats& p : partialStats) {
        VertexStageStats& v = state.stats.vertex;
        v.culledBack += p.culledBack, v.clippedNear += p.clippedNear, v.clippedGuard += p.clippedGuard;
        v.degenerate += p.degenerate, v.outside += p.outside;
    }
    state.setUp.constants.resize(total);
    state.setUp.walks.resize(total);
    state.setUp.sources.resize(total);
    state.setUp.pieces.resize(state.anyScanned ? total : 0);
    state.bins.bounds.resize(total);
    state.frontEnd.tileCounts.resize(chunks * state.frontEnd.tileStride);
    for (auto& list : state.frontEnd.setUpChunks) list.clear();
    state.pool->RunOwned(state.frontEnd.madeChunks, [&](int w, const WorkerPool::NextItem& next) {
        for (std::uint32_t c; next(c);) {
            const Clock::time_point start = Clock::now();
            FrontEndChunk& chunk = state.frontEnd.chunks[c];
            chunk.setUpBy = std::size_t(w);
            state.frontEnd.setUpChunks[std::size_t(w)].push_back(c);
            const ScreenGeometry& part = state.frontEnd.partialGeometry[chunk.madeBy].geometry;
            std::uint32_t* count = &state.frontEnd.tileCounts[c * state.frontEnd.tileStride];
            std::fill(count, count + tiles, 0u);
            for (std::size_t k = chunk.localBegin, t = chunk.first; k < chunk.localEnd; ++k, ++t) {
                SetUpTriangle(state, part, k, t, perspective);
                state.bins.bounds[t] = TileBounds(part, k, state.scene.width, state.scene.height, state.tileSize);
            }
            // (A loop of its own: inside the one above it slowed the set-up by more than it took.)
            const std::size_t end = chunk.first + (chunk.localEnd - chunk.localBegin);
            for (std::size_t t = chunk.first; t < end; ++t) {
                const auto& b = state.bins.bounds[t];
                for (int ty = b[2]; ty < b[3]; ++ty)
                    for (int tx = b[0]; tx < b[1]; ++tx)
                        ++count[std::size_t(ty) * std::size_t(state.tilesX) + std::size_t(tx)];
            }
            chunk.milliseconds += Milliseconds(Clock::now() - start);
        }
    });
    if (workers > 1) BalanceChunks(state);
    state.stats.screenTriangles = total;
    LayOutBins(state);
    // Each chunk's triangles into their places, by the thread that set it up (its bounds are in
    // that thread's cache).
    state.pool->RunOwned(state.frontEnd.setUpChunks, [&](int, const WorkerPool::NextItem& next) {
        for (std::uint32_t c; next(c);) {
            const FrontEndChunk& chunk = state.frontEnd.chunks[c];
            std::uint32_t* place = &state.frontEnd.tileCounts[c * state.frontEnd.tileStride];
            const std::size_t end = chunk.first + (chunk.localEnd - chunk.localBegin);
            for (std::size_t t = chunk.first; t < end; ++t) {
                const auto& b = state.bins.bounds[t];
                for (int ty = b[2]; ty < b[3]; ++ty)
                    for (int tx = b[0]; tx < b[1]; ++tx)
                        state.bins.tris[place[std::size_t(ty) * std::size_t(state.tilesX) + std::size_t(tx)]++] =
                            std::uint32_t(t);
            }
        }
    });
    state.stats.tileTriangles = state.bins.tris.size();
}

}  // namespace slr::simd
