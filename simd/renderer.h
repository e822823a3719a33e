// SPDX-License-Identifier: MIT
// The float32 SIMD renderer: shared vertex stage, exact edge stepping, the xsimd span kernel.
#pragma once

#include <cstdint>
#include <vector>

#include "reference/camera.h"
#include "reference/image.h"
#include "reference/vertex_stage.h"
#include "simd/dispatch.h"
#include "simd/span_kernel.h"

namespace slr::simd {

struct RenderStats {
    std::size_t screenTriangles = 0, spans = 0, samplesCovered = 0;
    VertexStageStats vertex;
};

// Scope: renders one scene repeatedly (a benchmark renders many frames): the constructor does
// the per-scene work (tessellated world geometry, light tables, materials); RenderFrame does
// the per-frame work (vertex lighting for Gouraud, the vertex stage, clear, spans). Does not:
// shadows (yet). The kernel target is fixed at construction: dispatch happens once.
class Renderer {
public:
    Renderer(const Scene& scene, Target target);

    void RenderFrame(RenderStats* stats = nullptr);
    Image ToImage() const;
    // Gouraud vertex colours (float arithmetic), per world vertex; front and back lit.
    void LightVertices(std::vector<Vec3>& front, std::vector<Vec3>* back) const;

    const std::vector<ScreenTriangle>& Triangles() const { return triangles_; }
    Target target() const { return target_; }

private:
    const Scene& scene_;
    Target target_;
    SpanFunction kernel_;
    WorldGeometry world_;
    CameraTransform camera_;
    KernelParams params_;
    std::vector<float> lightData_;  // SoA backing store of params_.lights
    std::vector<MaterialConstants> materials_;
    std::vector<ScreenTriangle> triangles_;
    std::vector<Vec3> front_, back_;

    std::ptrdiff_t stride_ = 0;
    std::vector<float> r_, g_, b_, z_, depth_;
    std::vector<std::uint32_t> id_;
};

// Convenience: one frame.
Image Render(const Scene& scene, Target target, RenderStats* stats = nullptr);

}  // namespace slr::simd
