// SPDX-License-Identifier: MIT
// The front end: the vectorised vertex stage, triangle set-up and each tile's triangle count,
// by chunks.
#include <array>
#include <chrono>
#include <cstddef>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "simd/renderer_state.h"

namespace slr::simd {

static_assert(kVertexProjectionSubpixels == kSubpixelScale);

namespace {

// Every world vertex of the chunk's range projected by the target's VertexProjectionKernel.
void ProjectVertices(RendererState& state, std::size_t begin, std::size_t end) {
    ProjectedVertices& p = state.projected;
    VertexProjectionInput in = VertexProjectionFor(state.camera);
    in.x = p.px.data() + begin, in.y = p.py.data() + begin, in.z = p.pz.data() + begin;
    in.count = int(end - begin);
    in.out = p.vertices.data() + begin;
    state.projectVertices(in);
}

// World triangle t's screen triangles appended to part.kept: one from the projected vertices,
// or, where a corner needs clipping, whatever the shared stage makes of it.
void AssembleTriangle(RendererState& state, const VertexStageRunner::Job& job, VertexStageRunner& stage,
                      FrontEnd::PartialGeometry& part, VertexStageStats& counts, std::size_t t) {
    const ProjectedVertex* p = state.projected.vertices.data();
    const auto& v = state.world.triangles[t].v;
    const ProjectedVertex &a = p[v[0]], &b = p[v[1]], &c = p[v[2]];
    if ((a.needsClipping | b.needsClipping | c.needsClipping) != 0) {
        const bool lightTerms = GouraudLightTerms(state.params);
        if (!part.clipping) {
            stage.Start(job, part.clipped, &counts), part.clipping = true;
            // Gouraud with shadows: the same triangles clipped with each light's term as the
            // colours, for their clipped corners' terms (counted once, by the stage above).
            const std::size_t lights = lightTerms ? state.lightFront.size() : 0;
            part.lightClipped.resize(lights);
            part.lightStages.resize(lights);
            part.lightCounts.resize(lights);
            for (std::size_t l = 0; l < lights; ++l)
                part.lightStages[l].Start(
                    {job.camera, job.world, job.cull, LightColours(state, l), job.rejectBeyondFar},
                    part.lightClipped[l], &part.lightCounts[l]);
        }
        const std::size_t before = part.clipped.size();
        stage.Append(t, t + 1);
        for (std::size_t l = 0; l < part.lightStages.size(); ++l) {
            part.lightStages[l].Append(t, t + 1);
            if (part.lightClipped[l].size() != part.clipped.size())
                throw std::logic_error("front end: a light term's clipping made other triangles");
        }
        for (std::size_t k = before; k < part.clipped.size(); ++k) {
            const ScreenGeometry::Triangle& clipped = part.clipped.triangles[k];
            part.kept.push_back(
                {{std::uint32_t(k), 0, 0}, clipped.source, clipped.backFacing, clipped.snappedInterpolation, true});
        }
        return;
    }
    const TriangleVerdict verdict =
        JudgeTriangle(a, b, c, job.cull, state.camera.width, state.camera.height, job.rejectBeyondFar);
    if (!KeptAndCounted(verdict, counts)) return;
    const std::array<std::uint32_t, 3> order = verdict.swap12 ? std::array<std::uint32_t, 3>{v[0], v[2], v[1]} : v;
    part.kept.push_back({order, std::uint32_t(t), verdict.backFacing, verdict.snappedInterpolation, false});
}

// World vertex i as the shared stage projects it for a triangle of the given side (its
// ScreenVertex: the projection, and the varyings the stage carries: position, normal, colour).
void ProjectedScreenVertex(const RendererState& state, const VertexColours& colours, std::uint32_t i, bool back,
                           ScreenVertex& s) {
    const ProjectedVertex& p = state.projected.vertices[i];
    s.x = p.x, s.y = p.y, s.sx = p.sx, s.sy = p.sy, s.zWin = p.zWin, s.q = p.q, s.viewDepth = p.viewDepth;
    // (Only the varyings this shading's set-up reads: SetUpTriangle's slots.)
    const int first = FirstSetUpSlot(state.params) - kSlotFirstVarying;
    const int end = EndSetUpSlot(state.params) - kSlotFirstVarying;
    if (first <= kVaryingPosition && kVaryingPosition < end)
        for (int k = 0; k < 3; ++k) s.varyings[std::size_t(kVaryingPosition + k)] = state.world.positions[i][k];
    if (first <= kVaryingNormal && kVaryingNormal < end)
        for (int k = 0; k < 3; ++k)
            s.varyings[std::size_t(kVaryingNormal + k)] =
                back && colours.negateBackNormals ? -state.world.normals[i][k] : state.world.normals[i][k];
    if (first <= kVaryingColour && kVaryingColour < end) {
        const std::vector<Vec3>* colour = back && colours.back ? colours.back : colours.front;
        for (int k = 0; k < 3; ++k) s.varyings[std::size_t(kVaryingColour + k)] = colour ? (*colour)[i][k] : 0.0;
    }
}

}  // namespace

// A kept triangle's corners: copies of the projected vertices (as the front-end oracle compares
// them; the frame's set-up reads them in place, SetUpProjectedTriangle), or pointers into the
// clipped geometry.
std::array<const ScreenVertex*, 3> CornersOf(const RendererState& state, const VertexColours& colours,
                                             const FrontEnd::PartialGeometry& part, const KeptTriangle& kept,
                                             Corners& scratch) {
    if (kept.clipped) {
        const auto& v = part.clipped.triangles[kept.v[0]].v;
        return {&part.clipped.vertices[v[0]], &part.clipped.vertices[v[1]], &part.clipped.vertices[v[2]]};
    }
    for (std::size_t k = 0; k < 3; ++k) ProjectedScreenVertex(state, colours, kept.v[k], kept.backFacing, scratch[k]);
    return {&scratch[0], &scratch[1], &scratch[2]};
}

VertexProjectionInput VertexProjectionFor(const CameraTransform& camera) {
    VertexProjectionInput in;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) in.viewProjection[4 * c + r] = camera.viewProjection[c][r];
    for (int k = 0; k < 3; ++k) in.eye[k] = camera.eye[k], in.forward[k] = camera.forward[k];
    in.width = double(camera.width), in.height = double(camera.height);
    in.guard = GuardBandNdc(camera);
    return in;
}

// The per-scene planes of the vectorised vertex stage (RendererState's constructor).
void MakeProjectionPlanes(RendererState& state) {
    ProjectedVertices& p = state.projected;
    const std::size_t n = state.world.positions.size(), padded = n + kRowPadding;
    for (auto* plane : {&p.px, &p.py, &p.pz}) plane->assign(padded, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        p.px[i] = state.world.positions[i].x, p.py[i] = state.world.positions[i].y,
        p.pz[i] = state.world.positions[i].z;
    p.vertices.assign(n, ProjectedVertex{});
}

namespace {

// Each chunk's triangles set up (kernel constants, walk, polygon piece, light terms, tile bounds)
// by one thread, which counts them per tile; total: the frame's triangles.
void SetUpChunks(RendererState& state, const VertexColours& colours, std::size_t total) {
    const std::size_t chunks = state.frontEnd.chunks.size();
    const std::size_t tiles = std::size_t(state.tilesX) * std::size_t(state.tilesY);
    const bool perspective = state.params.perspectiveInterpolation && state.camera.perspective;
    state.setUp.triangles.resize(total);
    state.setUp.sources.resize(total);
    state.setUp.pieces.resize(state.anyScanned ? total : 0);
    const std::size_t lightFloats = GouraudLightTerms(state.params) ? kLightColourFloats * state.lightFront.size() : 0;
    state.setUp.lightColours.resize(total * lightFloats);
    state.bins.bounds.resize(total);
    state.frontEnd.tileCounts.resize(chunks * state.frontEnd.tileStride);
    for (auto& list : state.frontEnd.setUpChunks) list.clear();
    state.pool->RunOwned(state.frontEnd.madeChunks, [&](int w, const WorkerPool::NextItem& next) {
        Corners scratch;
        for (std::uint32_t c; next(c);) {
            const Clock::time_point start = Clock::now();
            FrontEndChunk& chunk = state.frontEnd.chunks[c];
            chunk.setUpBy = std::size_t(w);
            state.frontEnd.setUpChunks[std::size_t(w)].push_back(c);
            const FrontEnd::PartialGeometry& part = state.frontEnd.partialGeometry[chunk.madeBy];
            std::uint32_t* count = &state.frontEnd.tileCounts[c * state.frontEnd.tileStride];
            std::fill(count, count + tiles, 0u);
            for (std::size_t k = chunk.localBegin, t = chunk.first; k < chunk.localEnd; ++k, ++t) {
                const KeptTriangle& kept = part.kept[k];
                state.setUp.sources[t] = kept.source;
                PolygonPiece* piece = state.setUp.pieces.empty() ? nullptr : &state.setUp.pieces[t];
                if (kept.clipped) {
                    const std::array<const ScreenVertex*, 3> v = CornersOf(state, colours, part, kept, scratch);
                    SetUpTriangle(state, v, kept.source, kept.backFacing, kept.snappedInterpolation, std::uint32_t(t),
                                  perspective, state.setUp.triangles[t].constants, state.setUp.triangles[t].walk,
                                  piece);
                    state.bins.bounds[t] = TileBounds(v, state.scene.width, state.scene.height, state.tileSize);
                    if (lightFloats > 0) {
                        float* out = &state.setUp.lightColours[t * lightFloats];
                        SetUpClippedLightColours(state, part, kept.v[0], perspective, out);
                        state.setUp.triangles[t].constants.lightColours = out;
                    }
                } else {  // (the projected vertices read in place)
                    SetUpProjectedTriangle(state, colours, kept.v, kept.backFacing, kept.source,
                                           kept.snappedInterpolation, std::uint32_t(t), perspective,
                                           state.setUp.triangles[t].constants, state.setUp.triangles[t].walk, piece);
                    if (lightFloats > 0) {
                        float* out = &state.setUp.lightColours[t * lightFloats];
                        SetUpProjectedLightColours(state, kept.v, kept.backFacing, perspective, out);
                        state.setUp.triangles[t].constants.lightColours = out;
                    }
                    const ProjectedVertex* p = state.projected.vertices.data();
                    state.bins.bounds[t] = TileBoundsOf(p[kept.v[0]], p[kept.v[1]], p[kept.v[2]], state.scene.width,
                                                        state.scene.height, state.tileSize);
                }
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
}

}  // namespace

// The front end on every worker, by chunks of the world's vertices and triangles, one per
// thread, in order. First each thread projects its chunk's vertices (the vectorised vertex
// stage). Then it assembles its chunk's triangles (JudgeTriangle: the shared stage's decisions
// on the projected vertices; a triangle that needs clipping goes through the shared stage)
// into its own list (WorkerPool::RunOwned: or another's, not yet started when it is done): a
// chunk's triangles are the one-thread stage's, in order, and the frame numbers them chunk after
// chunk, so that any split gives the same frame. The thread that assembled a chunk sets it up
// (its records still in its cache) and counts its triangles per tile; the counts give every
// chunk its places in the bins, and the thread that set a chunk up writes them.
void RunFrontEnd(RendererState& state, const VertexColours& colours) {
    const std::size_t workers = std::size_t(state.threads);
    state.pool->RunOwned(state.frontEnd.ownChunks, [&](int, const WorkerPool::NextItem& next) {
        for (std::uint32_t c; next(c);) {
            const Clock::time_point start = Clock::now();
            FrontEndChunk& chunk = state.frontEnd.chunks[c];
            ProjectVertices(state, chunk.vertexBegin, chunk.vertexEnd);
            chunk.lightMilliseconds += Milliseconds(Clock::now() - start);
        }
    });
    state.frontEnd.partialGeometry.resize(workers);
    std::vector<VertexStageStats> partialStats(workers);
    for (auto& list : state.frontEnd.madeChunks) list.clear();
    state.pool->RunOwned(state.frontEnd.ownChunks, [&](int w, const WorkerPool::NextItem& next) {
        const std::size_t i = std::size_t(w);
        VertexStageStats counts;  // on this thread's stack: adjacent counters would share a cache line
        FrontEnd::PartialGeometry& part = state.frontEnd.partialGeometry[i];
        part.kept.clear();
        part.clipping = false;
        part.lightStages.clear();
        std::vector<std::uint32_t>& made = state.frontEnd.madeChunks[i];
        VertexStageRunner& stage = state.frontEnd.vertexStages[i];
        const VertexStageRunner::Job job{state.camera, state.world, state.scene.render.cull, colours};
        // Chunks one after another into this thread's list, each timed (BalanceChunks).
        for (std::uint32_t c; next(c);) {
            const Clock::time_point start = Clock::now();
            FrontEndChunk& chunk = state.frontEnd.chunks[c];
            chunk.localBegin = part.kept.size();
            chunk.madeBy = i;
            made.push_back(c);
            for (std::size_t t = chunk.worldBegin; t < chunk.worldEnd; ++t)
                AssembleTriangle(state, job, stage, part, counts, t);
            chunk.localEnd = part.kept.size();
            chunk.milliseconds = Milliseconds(Clock::now() - start);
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
    SetUpChunks(state, colours, total);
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
