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

namespace {

// The vertices lit under `params` (the frame's, or one light's alone).
void LightVerticesWith(RendererState& state, const KernelParams& params, std::vector<Vec3>& front,
                       std::vector<Vec3>* back) {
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
            state.lightVertices(params, in);
            for (std::size_t v = v0; v < chunk.vertexEnd; ++v) {
                front[v] = Vec3(planes.frontR[v], planes.frontG[v], planes.frontB[v]);
                if (back) (*back)[v] = Vec3(planes.backR[v], planes.backG[v], planes.backB[v]);
            }
            chunk.lightMilliseconds += Milliseconds(Clock::now() - start);
        }
    });
}

}  // namespace

void LightVertices(RendererState& state, std::vector<Vec3>& front, std::vector<Vec3>* back) {
    for (FrontEndChunk& chunk : state.frontEnd.chunks) chunk.lightMilliseconds = 0;
    LightVerticesWith(state, state.params, front, back);
}

// Each light sample's term by the same kernel as the whole colour, given that light alone and
// materials without their ambient term; the ambient term is the material's (as the kernel
// starts its sum).
void LightVertexTerms(RendererState& state) {
    for (FrontEndChunk& chunk : state.frontEnd.chunks) chunk.lightMilliseconds = 0;
    const bool twoSided = state.scene.render.twoSided;
    const std::size_t n = state.world.positions.size();
    state.front.resize(n);
    state.back.resize(twoSided ? n : 0);
    for (std::size_t v = 0; v < n; ++v) {
        const float* ambient = state.materials[std::size_t(state.world.vertexMaterial[v])].ambient;
        state.front[v] = Vec3(ambient[0], ambient[1], ambient[2]);
        if (twoSided) state.back[v] = state.front[v];
    }
    if (state.materialsWithoutAmbient.empty()) {
        state.materialsWithoutAmbient = state.materials;
        for (MaterialConstants& m : state.materialsWithoutAmbient) m.ambient[0] = m.ambient[1] = m.ambient[2] = 0;
    }
    const LightTable& all = state.params.lights;
    const std::size_t lights = std::size_t(all.numDirectional + all.numPoint);
    state.lightFront.resize(lights);
    state.lightBack.resize(twoSided ? lights : 0);
    for (std::size_t l = 0; l < lights; ++l) {
        KernelParams alone = state.params;
        alone.materials = state.materialsWithoutAmbient.data();
        alone.lights.numDirectional = int(l) < all.numDirectional ? 1 : 0;
        alone.lights.numPoint = 1 - alone.lights.numDirectional;
        alone.lights.x = all.x + l, alone.lights.y = all.y + l, alone.lights.z = all.z + l;
        alone.lights.r = all.r + l, alone.lights.g = all.g + l, alone.lights.b = all.b + l;
        alone.lights.attenuation = all.attenuation + l;
        LightVerticesWith(state, alone, state.lightFront[l], twoSided ? &state.lightBack[l] : nullptr);
    }
}

VertexColours LightColours(const RendererState& state, std::size_t l) {
    VertexColours colours;
    colours.negateBackNormals = FlipsBackFaces(state.scene.render);
    colours.front = &state.lightFront[l];
    colours.back = state.scene.render.twoSided ? &state.lightBack[l] : nullptr;
    return colours;
}

}  // namespace slr::simd
