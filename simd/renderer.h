// SPDX-License-Identifier: MIT
// The float32 SIMD renderer: shared vertex stage, binning into tiles, exact edge stepping, the
// xsimd span kernel on cache-resident tile buffers.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/image.h"
#include "core/polygon_scan.h"
#include "core/vertex_stage.h"
#include "simd/dispatch.h"
#include "simd/shadows.h"
#include "simd/span_kernel.h"
#include "simd/worker_pool.h"

namespace slr::simd {

struct RenderStats {
    std::size_t screenTriangles = 0, spans = 0, samplesCovered = 0, tileTriangles = 0;
    VertexStageStats vertex;
    PolygonStats polygons;
};

// What a frame is resolved into. kFloat keeps everything the cross-check compares (float RGB,
// window depth, triangle ids); kRgba8 is a display frame like an OpenGL one (RGBA8, coverage in
// alpha, plus float depth), which is what the llvmpipe peer writes and so what the frame
// benchmarks compare against.
enum class FrameFormat { kFloat, kRgba8 };

// Tiles are square, kDefaultTileSize pixels a side unless the scene sets render.tile_size: at 64
// their five float/uint32 planes (80 KiB) stay in L2 while every triangle that touches the tile
// is drawn, in submission order. Coverage and the depth test's rules do not depend on the size;
// values differ by rounding only (a span's barycentrics are computed at its start in its tile,
// error_budget.h step 1). The fuzzer varies it so that tile bounds, binning across tiles and
// tile-local span ends are exercised in every campaign.
// 128 by default: each tile row is then 512 bytes of every frame plane, and the resolve's
// streaming stores reach the memory's full write rate only from runs of about that length
// (64-pixel rows: two thirds of it; docs/performance-log.md, 2026-12-21).
inline constexpr int kDefaultTileSize = 128;
inline constexpr int kMinTileSize = 8, kMaxTileSize = 1024;

// Scope: renders one scene repeatedly (a benchmark renders many frames): the constructor does
// the per-scene work (tessellated world geometry, light tables, materials); RenderFrame does
// the per-frame work (vertex lighting for Gouraud, the vertex stage, triangle set-up, binning,
// per tile: clear, spans, shadows (render.shadows: stencil volumes, projected masks, map
// lookups in the kernel), resolve into the frame. The kernel target is fixed at construction:
// dispatch happens once.
struct RendererState;
struct TileScratch;

// A triangle's covered samples in one tile as spans (TileSpans, triangle_setup.cpp), and a
// scanned polygon's span constants (PolygonSpanConstants): the stages below the kernel that a
// renderer may be given in place of its own.
using TileSpansOfFunction = int (*)(const RendererState& state, const TriangleWalk& walk, int x0, int x1, int y0,
                                    int y1, TileScratch& scratch);
using PolygonSpanFunction = bool (*)(const RendererState& state, std::uint32_t t, int x0, int y0, SpanInput& span,
                                     TriangleConstants& out, float* lightScratch);

class Renderer {
public:
    Renderer(const Scene& scene, Target target, FrameFormat format = FrameFormat::kFloat);
    // With the scene's shadow geometry built once (BuildShadowGeometry) and shared by renderers
    // of the same scene: it does not depend on the target. Null: the scene has no shadows.
    Renderer(const Scene& scene, Target target, FrameFormat format, std::shared_ptr<const ShadowGeometry> shadows);

    // Stage functions this renderer calls in place of its target's own (null: its own). The one
    // seam through which the fuzzer's proofs plant faults (harness/fuzz/planted_faults.h): a
    // frame runs the same code with or without them, only through other functions.
    struct Stages {
        SpanFunction kernel = nullptr;
        ResolveFunction resolve = nullptr;
        VertexLightingFunction vertexLighting = nullptr;
        VertexProjectionFunction vertexProjection = nullptr;
        TileSpansOfFunction triangleSpans = nullptr;  // the scene's triangles' spans in a tile
        TileSpansOfFunction shadowSpans = nullptr;    // shadow volumes' and projected shadows' spans
        PolygonSpanFunction polygonSpan = nullptr;
    };
    Renderer(const Scene& scene, Target target, FrameFormat format, const Stages& stages);
    Renderer(const Scene& scene, Target target, FrameFormat format, std::shared_ptr<const ShadowGeometry> shadows,
             const Stages& stages);
    ~Renderer();
    Renderer(Renderer&&) noexcept;

    // How shadow volumes are counted: z-fail (Carmack's reverse: faces behind the surface; right
    // with the camera inside a volume; the default) or z-pass (faces in front of it: the
    // textbook's first algorithm, wrong wherever the camera starts inside a volume). For tests
    // and the pictures that show the difference.
    enum class StencilCounting { kZFail, kZPass };
    void SetStencilCounting(StencilCounting counting);

    // For the fuzzer: each tile's rows past its last pixel (the padding a kernel may read and
    // rewrite unchanged, slr/kernel_abi.h) filled with a canary before the kernel runs and
    // checked after. PaddingViolation: the first change found in the frames so far (empty: none).
    void GuardRowPadding(bool on);
    std::string PaddingViolation() const;

    void RenderFrame(RenderStats* stats = nullptr);
    // The frame's front end alone: Gouraud's vertex lighting, the scanned polygons, the vertex
    // stage, triangle set-up and binning, and no tile (the front end's benchmark).
    void RunFrontEnd(RenderStats* stats = nullptr);
    // Frames drawn by this many threads (vertex lighting, the vertex stage, triangle set-up,
    // binning and tiles; only the bins' layout, a pass over tiles, stays on one); the frame is
    // identical for any count.
    void SetThreads(int threads);
    // Frames drawn by the threads of a pool that outlives the renderer (and may serve others,
    // one frame at a time): a caller that makes a renderer per scene, like the fuzzer, keeps
    // its helper threads awake from one scene to the next instead of starting new ones.
    void UsePool(std::shared_ptr<WorkerPool> pool);
    // The pool's helper threads onto CPUs (WorkerPool::PinHelpers: helper w on cpus[w]), e.g. to
    // time two threads on two given cores; until SetThreads changes the count.
    bool PinHelpers(const std::vector<int>& cpus);
    // The frame as an Image; view depth derived from the window depth (error_budget.h).
    Image ToImage() const;

    Target target() const;
    int tileSize() const;
    // How often the pool's helpers took part in this renderer's parallel stages so far (a busy
    // machine may leave the caller to do a frame alone: WorkerPool::RunAvailable).
    std::uint64_t HelperRuns() const;

    // For the oracles (oracle/front_end_check.h): the last frame's stage outputs, read only.
    const RendererState& State() const;

    // For the depth-test oracle, after a one-thread RenderFrame: every triangle of the frame
    // that covers pixel (i, j) and the depth its depth test compared there, computed by the
    // kernel's depth-only pass on that triangle's span in that tile alone; in submission order
    // (the frame's triangle numbers), nearest not yet decided.
    struct DepthCandidate {
        std::uint32_t triangle;
        float z;
    };
    std::vector<DepthCandidate> DepthCandidates(int i, int j) const;

    // For the stencil oracle, after a float-frame RenderFrame of a scene with shadow volumes
    // (z-fail counting): each light sample's visibility (kernel order) at pixel (i, j) as the
    // stencil rule decides it from this frame's own float depths: of the light's volume faces
    // covering the sample, those failing the depth test against the stored depth (not nearer)
    // count +1 facing away, -1 facing the camera, and a count of 0 is lit; the faces of the
    // visible surface's own volume count by their role (a triangle's own: not at all; a lit
    // near cap: as lying just on the light's side of it). Empty for other scenes.
    std::vector<float> VolumeVisibility(int i, int j) const;

private:
    std::unique_ptr<RendererState> state_;  // simd/renderer_state.h
};

// The vectorised vertex stage's camera inputs for this camera (positions, count and output
// left to the caller): what the front end passes its VertexProjectionFunction.
VertexProjectionInput VertexProjectionFor(const CameraTransform& camera);

// Convenience: one frame.
Image Render(const Scene& scene, Target target, RenderStats* stats = nullptr);
// The scene's shadow geometry in the kernel's light order, or null when it has no shadows.
// reference: the reference's shadow model of the same scene, whose shadow maps are then used
// rather than built again (the same maps: both renderers look up one map).
std::shared_ptr<const ShadowGeometry> BuildShadowGeometry(const Scene& scene,
                                                          const ref::ShadowModel* reference = nullptr);
Image Render(const Scene& scene, Target target, std::shared_ptr<const ShadowGeometry> shadows);
Image Render(const Scene& scene, Target target, const Renderer::Stages& stages);

}  // namespace slr::simd
