// SPDX-License-Identifier: MIT
// Gouraud: the vertex colours, lit once per frame before the vertex stage interpolates them,
// by the target's VertexLightingKernel (the span kernel's own lighting function).
#include "simd/renderer_state.h"

namespace slr::simd {

VertexLightingPlanes::VertexLightingPlanes(const WorldGeometry& world, bool twoSided) {
    const std::size_t n = world.positions.size(), padded = n + kRowPadding;
    for (auto* plane : {&x, &y, &z, &nx, &ny, &nz, &frontR, &frontG, &frontB}) plane->assign(padded, 0.0f);
    if (twoSided)
        for (auto* plane : {&backR, &backG, &backB}) plane->assign(padded, 0.0f);
    material.assign(padded, 0);
    for (std::size_t v = 0; v < n; ++v) {  // (the inputs rounded to float once)
        x[v] = float(world.positions[v].x), y[v] = float(world.positions[v].y), z[v] = float(world.positions[v].z);
        nx[v] = float(world.normals[v].x), ny[v] = float(world.normals[v].y), nz[v] = float(world.normals[v].z);
        material[v] = world.vertexMaterial[v];
    }
}

void LightVertices(RendererState& state, std::vector<Vec3>& front, std::vector<Vec3>* back) {
    VertexLightingPlanes& planes = state.vertexLighting;
    front.resize(state.world.positions.size());
    if (back) back->resize(state.world.positions.size());
    // By chunks of vertices. A thread lights its own chunk's vertices, mostly the same every
    // frame: it then rewrites the cache lines it wrote the frame before instead of taking them
    // from another core.
    state.pool->RunOwned(state.frontEnd.ownChunks, [&](int, const WorkerPool::NextItem& next) {
        for (std::uint32_t c; next(c);) {
            const Clock::time_point start = Clock::now();
            FrontEndChunk& chunk = state.frontEnd.chunks[c];
            const std::size_t v0 = chunk.vertexBegin;
            VertexLightingInput in;
            in.x = planes.x.data() + v0, in.y = planes.y.data() + v0, in.z = planes.z.data() + v0;
            in.nx = planes.nx.data() + v0, in.ny = planes.ny.data() + v0, in.nz = planes.nz.data() + v0;
            in.material = planes.material.data() + v0;
            in.count = int(chunk.vertexEnd - v0);
            in.frontR = planes.frontR.data() + v0, in.frontG = planes.frontG.data() + v0;
            in.frontB = planes.frontB.data() + v0;
            if (back) {
                in.backR = planes.backR.data() + v0, in.backG = planes.backG.data() + v0;
                in.backB = planes.backB.data() + v0;
            }
            state.lightVertices(state.params, in);
            for (std::size_t v = v0; v < chunk.vertexEnd; ++v) {
                front[v] = Vec3(planes.frontR[v], planes.frontG[v], planes.frontB[v]);
                if (back) (*back)[v] = Vec3(planes.backR[v], planes.backG[v], planes.backB[v]);
            }
            chunk.lightMilliseconds = Milliseconds(Clock::now() - start);
        }
    });
}

}  // namespace slr::simd
