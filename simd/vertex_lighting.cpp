// SPDX-License-Identifier: MIT
// Gouraud: the vertex colours, lit once per frame before the vertex stage interpolates them.
#include "simd/renderer_state.h"

#include <cmath>

namespace slr::simd {

namespace {

// The textbook model in float arithmetic, for Gouraud's vertex colours (error: error_budget.h).
glm::vec3 IlluminateFloat(const KernelParams& params, const MaterialConstants& m, const glm::vec3& p,
                          const glm::vec3& n, const glm::vec3& v) {
    const LightTable& lights = params.lights;
    glm::vec3 c(m.ambient[0], m.ambient[1], m.ambient[2]);
    for (int l = 0; l < lights.numDirectional + lights.numPoint; ++l) {
        glm::vec3 toLight(lights.x[l], lights.y[l], lights.z[l]);
        float att = 1.0f;
        if (l >= lights.numDirectional) {
            const glm::vec3 d = toLight - p;
            const float r = std::sqrt(glm::dot(d, d));
            if (r == 0.0f) continue;
            toLight = d / r;
            if (lights.attenuation[l] > 0) att = 1.0f / (r + lights.attenuation[l]);
        }
        const float nl = glm::dot(n, toLight);
        if (nl <= 0.0f) continue;
        float base;
        if (params.blinn) {
            const glm::vec3 h = toLight + v;
            const float len = std::sqrt(glm::dot(h, h));
            base = len > 0 ? glm::dot(n, h) / len : 0.0f;
        } else {
            base = 2.0f * nl * glm::dot(n, v) - glm::dot(toLight, v);
        }
        // exp2(n log2 x), flushed below 2^-126 (powf's subnormal results take a slow path that
        // made Gouraud frames of fine meshes 10x slower). Not the span kernel's arithmetic: it
        // raises integer exponents by squaring.
        float spec = 0.0f;
        if (base > 0.0f) {
            const float y = m.n * std::log2(base);
            spec = y < -126.0f ? 0.0f : std::exp2(y);
        }
        const glm::vec3 ip(lights.r[l], lights.g[l], lights.b[l]);
        const glm::vec3 kd(m.kd[0], m.kd[1], m.kd[2]), ks(m.ks[0], m.ks[1], m.ks[2]);
        c += att * ip * (kd * nl + ks * spec);
    }
    return c;
}

}  // namespace

void LightVertices(RendererState& state, std::vector<Vec3>& front, std::vector<Vec3>* back) {
    front.resize(state.world.positions.size());
    if (back) back->resize(state.world.positions.size());
    // Each vertex on its own. A thread lights its own chunk's vertices, mostly the same every
    // frame: it then rewrites the cache lines it wrote the frame before (on this machine taking
    // a line from the other core costs a round trip of 0.55 us).
    state.pool->RunOwned(state.frontEnd.ownChunks, [&](int, const WorkerPool::NextItem& next) {
        const glm::vec3 eye(state.params.eye[0], state.params.eye[1], state.params.eye[2]);
        const glm::vec3 viewVector(state.params.viewVector[0], state.params.viewVector[1], state.params.viewVector[2]);
        for (std::uint32_t c; next(c);) {
            const Clock::time_point start = Clock::now();
            FrontEndChunk& chunk = state.frontEnd.chunks[c];
            for (std::size_t v = chunk.vertexBegin; v < chunk.vertexEnd; ++v) {
                const glm::vec3 p(state.world.positions[v]);
                const glm::vec3 n(state.world.normals[v]);
                const glm::vec3 view = state.camera.perspective ? glm::normalize(eye - p) : viewVector;
                const MaterialConstants& m = state.materials[std::size_t(state.world.vertexMaterial[v])];
                front[v] = Vec3(IlluminateFloat(state.params, m, p, n, view));
                if (back) (*back)[v] = Vec3(IlluminateFloat(state.params, m, p, -n, view));
            }
            chunk.lightMilliseconds = Milliseconds(Clock::now() - start);
        }
    });
}

}  // namespace slr::simd
