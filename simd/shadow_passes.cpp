// SPDX-License-Identifier: MIT
// The shadow passes of a frame: volume and projected geometry to screen, and per tile the
// stencil counts and the projected masks that the kernel's shading pass reads.
#include <algorithm>

#include "simd/renderer_state.h"

namespace slr::simd {

// Every light sample's shadow volumes or projected polygons through the vertex stage and into
// bins of their own. Volumes keep their parts beyond the far plane: z-fail counts them.
// Projected polygons lie in their receivers' planes: clipped at the camera's near plane they
// would end where their receivers end, up to rounding, so they are clipped nearer (maskCamera:
// the same screen positions, other depths, which masks do not use).
void ProjectShadowGeometry(RendererState& state) {
    if (!state.shadows) return;
    const ShadowMethod method = state.shadows->method;
    if (method != ShadowMethod::kVolume && method != ShadowMethod::kProjected) return;
    const bool volume = method == ShadowMethod::kVolume;
    const auto& worlds = volume ? state.shadows->volumes : state.shadows->projected;
    state.shadowScreen.resize(worlds.size());
    state.shadowBins.resize(worlds.size());
    for (std::size_t l = 0; l < worlds.size(); ++l) {
        state.frontEnd.vertexStages[0].Run(
            {volume ? state.camera : state.maskCamera, worlds[l], Cull::kNone, {}, !volume}, state.shadowScreen[l]);
        BinTriangles(state.shadowScreen[l], state.scene.width, state.scene.height, state.tileSize, state.tilesX,
                     state.tilesY, state.shadowBins[l]);
    }
}

// Z-fail stencil counting (Carmack's reverse) of every light sample's shadow volumes against
// the tile's depth after the depth-only pass: a volume face behind the visible surface counts
// +1 if it faces away from the camera, -1 if towards it; a sample is lit where the sum is 0.
// The facing is the snapped screen triangle's: the count is then the inside-ness of the snapped
// (still closed) volume, even where snapping flips a sliver.
// At a triangle's own samples its faces count by VolumeRole. Z-pass (SetStencilCounting)
// counts the faces in front instead, with the opposite signs.
void StencilVolumes(const RendererState& state, std::size_t bin, int x0, int x1, int y0, int y1, TileScratch& s) {
    const std::size_t lights = state.shadowScreen.size();
    const bool zPass = state.stencilCounting == Renderer::StencilCounting::kZPass;
    for (std::size_t l = 0; l < lights; ++l) {
        std::fill(s.stencil.begin(), s.stencil.end(), std::int16_t(0));
        const Bins& bins = state.shadowBins[l];
        for (std::uint32_t k = bins.start[bin]; k < bins.start[bin + 1]; ++k) {
            const ScreenGeometry& g = state.shadowScreen[l];
            const std::uint32_t v = bins.tris[k];
            const ScreenGeometry::Triangle& tri = g.triangles[v];
            const std::uint32_t occluder = state.shadows->occluder[l][tri.source];
            const VolumeRole role = state.shadows->role[l][tri.source];
            const int n = state.shadowSpans(state, PrepareWalk(g, v), x0, x1, y0, y1, s);
            const double z0 = g.vertices[tri.v[0]].zWin;
            const float a0 = float(z0), d1 = float(g.vertices[tri.v[1]].zWin - z0),
                        d2 = float(g.vertices[tri.v[2]].zWin - z0);
            const std::int16_t step = tri.backFacing ? 1 : -1;
            for (int si = 0; si < n; ++si) {
                const SpanInput& sp = s.spans[std::size_t(si)];
                const std::size_t rowStart = std::size_t(sp.y) * std::size_t(state.tileStride);
                for (int x = sp.x0; x < sp.x1; ++x) {
                    const std::size_t idx = rowStart + std::size_t(x);
                    const std::uint32_t winner = s.id[idx];
                    if (winner == kNoTriangle) continue;
                    bool behind;
                    if (state.setUp.sources[winner] == occluder && role != VolumeRole::kMeshOther) {
                        if (role == VolumeRole::kTriangle) continue;  // no surface shadows itself
                        // The surface is this near cap, and lit: it counts as a point just on
                        // the light's side of the cap. Seen from outside the volume (the cap
                        // faces the camera) the ray enters the volume behind it; seen from
                        // inside (the camera in the volume, the cap back-facing) it has left
                        // the volume before it.
                        behind = !tri.backFacing;
                    } else {
                        const float t = float(x - sp.x0);
                        const float b1 = sp.b1 + t * sp.db1, b2 = sp.b2 + t * sp.db2;
                        behind = a0 + b1 * d1 + b2 * d2 >= s.z[idx];
                    }
                    if (behind != zPass) s.stencil[idx] = std::int16_t(s.stencil[idx] + (zPass ? -step : step));
                }
            }
        }
        TilePlane<float>& vis = s.vis[l];
        for (int j = 0; j < y1 - y0; ++j)
            for (int i = 0; i < x1 - x0; ++i) {
                const std::size_t idx = std::size_t(j) * std::size_t(state.tileStride) + std::size_t(i);
                vis[idx] = s.stencil[idx] == 0 ? 1.0f : 0.0f;
            }
    }
}

// Projected shadows: per light sample and receiver plane, the samples covered by the occluders'
// projections onto that plane are shadowed (each once: no double darkening).
void ProjectedMasks(const RendererState& state, std::size_t bin, int x0, int x1, int y0, int y1, TileScratch& s) {
    const std::size_t lights = state.shadowScreen.size();
    for (auto& plane : s.vis) std::fill(plane.begin(), plane.end(), 1.0f);
    for (std::size_t l = 0; l < lights; ++l) {
        const Bins& bins = state.shadowBins[l];
        for (std::uint32_t k = bins.start[bin]; k < bins.start[bin + 1]; ++k) {
            const std::uint32_t t = bins.tris[k];
            const int plane = state.shadows->projectedPlane[l][state.shadowScreen[l].triangles[t].source];
            TilePlane<float>& vis = s.vis[std::size_t(plane) * lights + l];
            const int n = state.shadowSpans(state, PrepareWalk(state.shadowScreen[l], t), x0, x1, y0, y1, s);
            for (int si = 0; si < n; ++si) {
                const SpanInput& sp = s.spans[std::size_t(si)];
                std::fill_n(vis.begin() +
                                std::ptrdiff_t(std::size_t(sp.y) * std::size_t(state.tileStride) + std::size_t(sp.x0)),
                            sp.x1 - sp.x0, 0.0f);
            }
        }
    }
}

}  // namespace slr::simd
