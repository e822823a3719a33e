// SPDX-License-Identifier: MIT
// The shared vertex stage: world triangles -> clipped, projected, snapped screen triangles.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/varyings.h"

namespace slr {

// Vertices are snapped to 1/256 pixel (8 subpixel bits). A screen coordinate in these units is a
// "Fixed.8" number held in an int64; pixel i's sample lies at 256*i + 128.
inline constexpr int kSubpixelBits = 8;
inline constexpr std::int64_t kSubpixelScale = std::int64_t{1} << kSubpixelBits;

// Guard band: triangles are clipped (in homogeneous space) to |x_ndc|, |y_ndc| <= kGuardBandNdc
// where kGuardBandNdc = 2 * kGuardBandPixels / max(width, height); snapped coordinates then stay
// within +-(2^20 + 2^13) pixels = +-2^28.1 subpixel units. The exact integer edge functions of
// raster.h need |coordinate| < 2^29 (products of two 2^30 differences stay below 2^62).
// Only triangles reaching outside the band are clipped, so on-screen triangles are never
// altered; a clipped triangle's new vertices lie a million pixels off screen.
inline constexpr double kGuardBandPixels = double(1 << 20);

struct ScreenVertex {
    std::int64_t x = 0, y = 0;  // snapped position, Fixed.8 pixels, y down (row 0 at the top)
    double sx = 0, sy = 0;      // the exact projection in pixels, before snapping
    double zWin = 0;            // window depth in [0, 1]: near 0, far 1; screen-linear
    double q = 1;               // 1 / w_clip; screen-linear; 1 for an orthographic camera
    double viewDepth = 0;       // distance along the camera's forward axis
    std::array<double, kNumVaryings> varyings{};
};

// Scope: one rasterisable triangle. Its vertices are ordered so that the edge functions of
// raster.h are positive inside (twice the signed area, y down, is > 0); backFacing records the
// original winding (counter-clockwise as seen = front, as in OpenGL).
// Snapping decides coverage; attributes are interpolated over the exact projected positions
// (sx, sy), so that a sample's interpolated world position is the ray's hit on the triangle (as
// a ray tracer finds it) instead of a point shifted by up to 1/512 pixel. Where snapping flips
// or collapses a (sliver) triangle's orientation, the snapped positions are used instead.
struct ScreenTriangle {
    std::array<ScreenVertex, 3> v;
    std::uint32_t source = 0;  // index into WorldGeometry::triangles
    bool backFacing = false;
    bool snappedInterpolation = false;
};

inline constexpr double kMinExactAltitude = 0.3;  // pixels; 0.0028 / 0.3 < 0.01

// Where vertex v sits for attribute interpolation, in pixels.
inline std::array<double, 2> InterpolationPoint(const ScreenVertex& v, bool snapped) {
    if (snapped) return {double(v.x) / double(kSubpixelScale), double(v.y) / double(kSubpixelScale)};
    return {v.sx, v.sy};
}

struct VertexStageStats {
    std::size_t culledBack = 0, clippedNear = 0, clippedGuard = 0, degenerate = 0, outside = 0;
};

// Optional Gouraud colours per world vertex, lit with the vertex normal (front) and with its
// negation (back, used for back-facing triangles when lighting is two-sided).
struct VertexColours {
    const std::vector<Vec3>* front = nullptr;
    const std::vector<Vec3>* back = nullptr;
};

// The vertex stage's output in indexed form: triangles refer to projected vertices (shared by
// the unclipped triangles of a mesh; clipping appends its own vertices).
struct ScreenGeometry {
    struct Triangle {
        std::array<std::uint32_t, 3> v;  // ordered as ScreenTriangle's
        std::uint32_t source = 0;
        bool backFacing = false;
        bool snappedInterpolation = false;
    };
    std::vector<ScreenVertex> vertices;
    std::vector<Triangle> triangles;

    std::size_t size() const { return triangles.size(); }
    ScreenTriangle Get(std::size_t i) const {
        const Triangle& t = triangles[i];
        return {{vertices[t.v[0]], vertices[t.v[1]], vertices[t.v[2]]}, t.source, t.backFacing, t.snappedInterpolation};
    }
};

// Scope: does transform, near-plane and guard-band clipping in homogeneous space, perspective
// division, viewport mapping, snapping, facing and culling, removal of zero-area and entirely
// off-screen or beyond-far triangles. Does not: lighting (the caller passes vertex colours),
// rasterisation. Deterministic: both renderers consume its output, so coverage is identical.
// Vertices inside the near plane and the guard band are projected once (in the order the
// triangles first use them); only triangles that reach outside them go through the clipper.
// rejectBeyondFar = false keeps triangles entirely beyond the far plane (shadow volumes: their
// far caps must still be counted).
ScreenGeometry RunVertexStageIndexed(const CameraTransform& camera, const WorldGeometry& world, Cull cull,
                                     const VertexColours& colours, VertexStageStats* stats = nullptr,
                                     bool rejectBeyondFar = true);

// Scope: the same stage for a caller that runs it every frame, whole or in parts (the SIMD
// renderer's threads). Its working memory and the caller's output persist from run to run, so
// that no frame allocates (and page-faults in) megabytes of vertex arrays anew.
class VertexStageRunner {
public:
    struct Job {
        const CameraTransform& camera;
        const WorldGeometry& world;
        Cull cull = Cull::kNone;
        VertexColours colours{};
        bool rejectBeyondFar = true;  // as RunVertexStageIndexed's
    };
    VertexStageRunner();
    ~VertexStageRunner();
    VertexStageRunner(VertexStageRunner&&) noexcept;
    VertexStageRunner& operator=(VertexStageRunner&&) noexcept;

    // The whole world into out (its previous contents replaced, its capacity reused).
    void Run(const Job& job, ScreenGeometry& out, VertexStageStats* stats = nullptr);

    // In parts: Start empties out; each Append adds the world triangles [begin, end), in order,
    // the same triangles as that part of the whole (a vertex two parts share is transformed
    // once; the vertices' order in out may differ). After an Append, out.size() is where its
    // triangles end. The job's camera and world, out and stats
    // must outlive the Appends.
    void Start(const Job& job, ScreenGeometry& out, VertexStageStats* stats = nullptr);
    void Append(std::size_t begin, std::size_t end);

private:
    struct State;  // vertex_stage.cpp
    std::unique_ptr<State> state_;
};

// The same triangles, each with its own copy of its vertices.
std::vector<ScreenTriangle> RunVertexStage(const CameraTransform& camera, const WorldGeometry& world, Cull cull,
                                           const VertexColours& colours, VertexStageStats* stats = nullptr);

// World vertex i as the vertex stage projects it, lit for the given side (VertexColours), or
// nothing where the stage would clip it (beyond the near plane or the guard band).
std::optional<ScreenVertex> ProjectWorldVertex(const CameraTransform& camera, const WorldGeometry& world,
                                               const VertexColours& colours, std::uint32_t i, bool back);

// floor(a / b) and ceil(a / b) for b > 0 (C++ division truncates toward zero).
inline std::int64_t FloorDiv(std::int64_t a, std::int64_t b) {
    const std::int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}
inline std::int64_t CeilDiv(std::int64_t a, std::int64_t b) {
    const std::int64_t q = a / b;
    return (a % b != 0 && a > 0) ? q + 1 : q;
}

// The rows [begin, end) whose sample line y = 256 j + 128 (Fixed.8) lies within [minY, maxY],
// clamped to the image's [0, height): a triangle's or a polygon's rows.
struct RowRange {
    int begin = 0, end = 0;
};
inline RowRange SampleRows(std::int64_t minY, std::int64_t maxY, int height) {
    const std::int64_t half = kSubpixelScale / 2;
    auto clamp = [height](std::int64_t v) { return int(v < 0 ? 0 : v > height ? height : v); };
    return {clamp(CeilDiv(minY - half, kSubpixelScale)), clamp(FloorDiv(maxY - half, kSubpixelScale) + 1)};
}

// Snaps a screen coordinate in pixels to Fixed.8 (round half to even).
std::int64_t SnapToSubpixel(double pixels);

}  // namespace slr
