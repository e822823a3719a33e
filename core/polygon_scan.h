// SPDX-License-Identifier: MIT
// Scanned polygons: which polygon faces are drawn by the textbook's edge-and-span interpolation,
// their screen vertices, and the edge walk that gives each scanline's two crossings.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/geometry.h"
#include "core/vertex_stage.h"

namespace slr {

// Scope: one world polygon (WorldGeometry::polygons) as this frame draws it. Coverage is always
// its fan triangles' (exact, raster.h), so a scanned polygon covers exactly the samples of its
// fan. Interpolation is the polygon's own where its snapped outline is convex and unclipped:
// its vertices are those the vertex stage gives its fan (ProjectWorldVertex), ordered as a
// ScreenTriangle's (positive inside, y down) and lit for its side. Otherwise the fan is drawn
// as triangles, and `fate` says why (counted in PolygonStats, reported by the harness).
struct ScreenPolygon {
    enum class Fate {
        kScanned,
        kClipped,     // a vertex beyond the near plane or the guard band: the fan is clipped
        kNotConvex,   // snapping to 1/256 px bent the outline (a sliver seen edge-on)
        kDegenerate,  // zero area after snapping
        kCulled,      // back-facing, with back-face culling (its fan is culled too)
    };
    Fate fate = Fate::kScanned;
    bool backFacing = false;
    std::vector<ScreenVertex> v;
};

struct PolygonStats {
    std::size_t scanned = 0, clipped = 0, notConvex = 0, degenerate = 0, culled = 0;
    std::size_t Fanned() const { return clipped + notConvex + degenerate; }
};

// One entry per world polygon, in order. Deterministic, like the vertex stage: both renderers
// (and the error budget) call it and see the same polygons.
std::vector<ScreenPolygon> ProjectPolygons(const CameraTransform& camera, const WorldGeometry& world, Cull cull,
                                           const VertexColours& colours, PolygonStats* stats = nullptr);
// The same into out, reusing its memory (a renderer that draws frame after frame).
void ProjectPolygons(const CameraTransform& camera, const WorldGeometry& world, Cull cull, const VertexColours& colours,
                     std::vector<ScreenPolygon>& out, PolygonStats* stats = nullptr);

// Whether a screen triangle of `world` is a piece of a scanned polygon; the polygon's index if so.
inline const ScreenPolygon* ScannedPolygonOf(const WorldGeometry& world, const std::vector<ScreenPolygon>& polygons,
                                             std::uint32_t sourceTriangle) {
    const std::int32_t p = world.triangles[sourceTriangle].polygon;
    if (p == WorldGeometry::kNoPolygon) return nullptr;
    const ScreenPolygon& sp = polygons[std::size_t(p)];
    return sp.fate == ScreenPolygon::Fate::kScanned ? &sp : nullptr;
}

// Scope: the textbook's scan of one scanned polygon's edges (its snapped outline, convex).
// Row j's sample line y_s = j + 1/2 crosses the outline twice, at x_a <= x_b; along an edge
// from vertex 1 to vertex 2 the values at the crossing are
//   I = [I_1 (y_s - y_2) + I_2 (y_1 - y_s)] / (y_1 - y_2),
// evaluated so on the edge's first row and then stepped incrementally, I(j+1) = I(j) + dI/dy
// (and x likewise), as the active edge list of the textbook's algorithm does. Rows are those
// whose sample line meets the outline's y range (the fan's rows), clamped to the image.
// Values: `count` doubles per vertex, vertex after vertex, in the polygon's vertex order.
class PolygonRows {
public:
    PolygonRows() = default;
    PolygonRows(const ScreenPolygon& polygon, const std::vector<double>& values, int count, int height) {
        Walk(polygon, values.data(), count, height);
    }
    // The same, anew, reusing this object's memory. count <= kMaxCount.
    void Walk(const ScreenPolygon& polygon, const double* values, int count, int height);
    static constexpr int kMaxCount = 16;

    int RowBegin() const { return rowBegin_; }
    int RowEnd() const { return rowEnd_; }
    int Count() const { return count_; }
    // Row j's crossings (pixels) and the values there; j in [RowBegin, RowEnd).
    double Xa(int j) const { return table_[Offset(j)]; }
    double Xb(int j) const { return table_[Offset(j) + 1]; }
    const double* Ia(int j) const { return &table_[Offset(j) + 2]; }
    const double* Ib(int j) const { return &table_[Offset(j) + 2 + std::size_t(count_)]; }

    // The textbook's span on row j from the centre of pixel x0: the value there and its step per
    // pixel, I_s = I_a + (x_s - x_a) dI with dI = (I_b - I_a) / (x_b - x_a) (0 on a row the
    // outline touches at one point), the division as (I_b - I_a) times 1 / (x_b - x_a). Both
    // renderers start their spans here.
    void Span(int j, int x0, double* start, double* step) const {
        const double xa = Xa(j), w = Xb(j) - xa, s = x0 + 0.5 - xa;
        const double perPixel = w > 0 ? 1 / w : 0.0;  // (one division per span, not per value)
        const double* a = Ia(j);
        const double* b = Ib(j);
        for (int k = 0; k < count_; ++k) {
            const double d = (b[k] - a[k]) * perPixel;
            step[k] = d;
            start[k] = a[k] + s * d;
        }
    }

private:
    std::size_t Offset(int j) const { return std::size_t(j - rowBegin_) * std::size_t(2 + 2 * count_); }
    int rowBegin_ = 0, rowEnd_ = 0, count_ = 0;
    std::vector<double> table_;
};

}  // namespace slr
