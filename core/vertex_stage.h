// SPDX-License-Identifier: MIT
// The shared vertex stage: world triangles -> clipped, projected, snapped screen triangles.
#pragma once

#include <array>
#include <cmath>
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

// Where vertex v sits for attribute interpolation, in pixels (v: a ScreenVertex, or any
// corner with its snapped x, y and exact sx, sy).
template <class Corner>
std::array<double, 2> InterpolationPoint(const Corner& v, bool snapped) {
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
    // Two-sided "facing" (FlipsBackFaces): a back-facing triangle's vertices carry negated
    // normals, so that no renderer decides a sample's side itself.
    bool negateBackNormals = false;
};

// The guard band in NDC for this camera (kGuardBandNdc above).
inline double GuardBandNdc(const CameraTransform& camera) {
    return 2.0 * kGuardBandPixels / double(camera.width > camera.height ? camera.width : camera.height);
}

// What the stage decides for one unclipped triangle from its corners in world order (any type
// with the snapped x, y, the exact sx, sy and zWin of ScreenVertex): dropped, and why, or kept
// with its facing, whether corners 1 and 2 swap (to make the snapped area positive) and whether
// attributes are interpolated over the snapped positions. One function for every front end, so
// that they keep and order the same triangles.
struct TriangleVerdict {
    enum class Fate { kKept, kDegenerate, kCulled, kOutside };
    Fate fate = Fate::kKept;
    bool backFacing = false, swap12 = false, snappedInterpolation = false;
};
inline constexpr double kMinExactAltitude = 0.3;  // pixels; 0.0028 / 0.3 < 0.01
template <class Corner>
[[gnu::always_inline]] inline TriangleVerdict JudgeTriangle(const Corner& v0, const Corner& v1, const Corner& v2,
                                                            Cull cull, int width, int height, bool rejectBeyondFar) {
    TriangleVerdict verdict;
    const std::int64_t area2 = (v1.x - v0.x) * (v2.y - v0.y) - (v2.x - v0.x) * (v1.y - v0.y);
    if (area2 == 0) {
        verdict.fate = TriangleVerdict::Fate::kDegenerate;
        return verdict;
    }
    // With y down, a triangle that is counter-clockwise as seen has area2 < 0.
    verdict.backFacing = area2 > 0;
    if (cull == Cull::kBack && verdict.backFacing) {
        verdict.fate = TriangleVerdict::Fate::kCulled;
        return verdict;
    }
    verdict.swap12 = !verdict.backFacing;  // make area2 > 0
    const Corner& a = v0;
    const Corner& b = verdict.swap12 ? v2 : v1;
    const Corner& c = verdict.swap12 ? v1 : v2;
    // Entirely off screen (no sample row or column inside) or beyond the far plane.
    auto min3 = [](std::int64_t p, std::int64_t q, std::int64_t r) {
        return p < q ? (p < r ? p : r) : (q < r ? q : r);
    };
    auto max3 = [](std::int64_t p, std::int64_t q, std::int64_t r) {
        return p > q ? (p > r ? p : r) : (q > r ? q : r);
    };
    const std::int64_t minX = min3(a.x, b.x, c.x), maxX = max3(a.x, b.x, c.x);
    const std::int64_t minY = min3(a.y, b.y, c.y), maxY = max3(a.y, b.y, c.y);
    const std::int64_t half = kSubpixelScale / 2;
    if (maxX < half || maxY < half || minX > (width - 1) * kSubpixelScale + half ||
        minY > (height - 1) * kSubpixelScale + half ||
        (rejectBeyondFar && a.zWin >= 1.0 && b.zWin >= 1.0 && c.zWin >= 1.0)) {
        verdict.fate = TriangleVerdict::Fate::kOutside;
        return verdict;
    }
    // Interpolate over the exact positions unless snapping matters to this triangle's shape:
    // it moves each vertex by at most 1/512 px per axis, which shifts barycentrics by at most
    // 0.0028 px / altitude; for altitudes below kMinExactAltitude (or a flipped orientation)
    // the snapped positions are used, so that samples stay within barycentric 1.01 of the
    // interpolation triangle (error_budget.h step 1 relies on it).
    const double exactArea2 = (b.sx - a.sx) * (c.sy - a.sy) - (c.sx - a.sx) * (b.sy - a.sy);
    const double snappedArea2 = double(area2 < 0 ? -area2 : area2) / double(kSubpixelScale * kSubpixelScale);
    // The longest edge: the root of the largest square (the correctly rounded root is monotonic,
    // so this is the largest of the three roots, with one root instead of three; hypot is 10x
    // slower), over 256 (exact).
    auto square = [](const Corner& p, const Corner& q) {
        const double dx = double(p.x - q.x), dy = double(p.y - q.y);
        return dx * dx + dy * dy;
    };
    const double ab = square(a, b), bc = square(b, c), ca = square(c, a);
    const double longest = std::sqrt(ab > bc ? (ab > ca ? ab : ca) : (bc > ca ? bc : ca)) / double(kSubpixelScale);
    verdict.snappedInterpolation = !(exactArea2 > 0) || snappedArea2 / longest < kMinExactAltitude;
    return verdict;
}

// Whether the verdict keeps the triangle; a dropped one counted in stats by its reason.
inline bool KeptAndCounted(const TriangleVerdict& verdict, VertexStageStats& stats) {
    switch (verdict.fate) {
        case TriangleVerdict::Fate::kDegenerate:
            ++stats.degenerate;
            return false;
        case TriangleVerdict::Fate::kCulled:
            ++stats.culledBack;
            return false;
        case TriangleVerdict::Fate::kOutside:
            ++stats.outside;
            return false;
        case TriangleVerdict::Fate::kKept:
            break;
    }
    return true;
}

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
