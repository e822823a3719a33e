// SPDX-License-Identifier: MIT
// Scanned polygons: projection, the convexity of the snapped outline, and the edge walk.
#include "core/polygon_scan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace slr {
namespace {

__extension__ using Int128 = __int128;  // a sum of 64 products of 2^58 (GCC and Clang)

int Sign(std::int64_t v) { return (v > 0) - (v < 0); }

// The number of sign changes around the closed sequence, zeros skipped.
int SignChanges(const int* signs, std::size_t n) {
    int first = 0, last = 0, changes = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const int s = signs[k];
        if (s == 0) continue;
        if (first == 0) first = s;
        if (last != 0 && s != last) ++changes;
        last = s;
    }
    if (first != 0 && last != first) ++changes;
    return changes;
}

// Convex in Fixed.8 integers, exactly: no corner turns against the area's sign, and x and y
// each change direction twice around the outline (once up and once down: no second loop).
// Collinear vertices and repeated points are allowed; zero area is not.
ScreenPolygon::Fate SnappedOutline(const std::vector<ScreenVertex>& v, std::int64_t* area2Sign) {
    const std::size_t n = v.size();
    Int128 area2 = 0;
    for (std::size_t k = 1; k + 1 < n; ++k) {
        const std::int64_t ax = v[k].x - v[0].x, ay = v[k].y - v[0].y;
        const std::int64_t bx = v[k + 1].x - v[0].x, by = v[k + 1].y - v[0].y;
        area2 += Int128(ax) * by - Int128(bx) * ay;
    }
    if (area2 == 0) return ScreenPolygon::Fate::kDegenerate;
    const int sign = area2 > 0 ? 1 : -1;
    *area2Sign = sign;
    if (n > std::size_t(kMaxPolygonVertices)) return ScreenPolygon::Fate::kNotConvex;  // (the loader's limit)
    std::array<int, kMaxPolygonVertices> dxs, dys;
    for (std::size_t k = 0; k < n; ++k) {
        const ScreenVertex& a = v[k];
        const ScreenVertex& b = v[(k + 1) % n];
        const ScreenVertex& c = v[(k + 2) % n];
        const std::int64_t cross = (b.x - a.x) * (c.y - b.y) - (c.x - b.x) * (b.y - a.y);
        if (Sign(cross) == -sign) return ScreenPolygon::Fate::kNotConvex;
        dxs[k] = Sign(b.x - a.x);
        dys[k] = Sign(b.y - a.y);
    }
    if (SignChanges(dxs.data(), n) != 2 || SignChanges(dys.data(), n) != 2) return ScreenPolygon::Fate::kNotConvex;
    return ScreenPolygon::Fate::kScanned;
}

double Pixels(std::int64_t fixed) { return double(fixed) / double(kSubpixelScale); }

}  // namespace

std::vector<ScreenPolygon> ProjectPolygons(const CameraTransform& camera, const WorldGeometry& world, Cull cull,
                                           const VertexColours& colours, PolygonStats* stats) {
    std::vector<ScreenPolygon> out;
    ProjectPolygons(camera, world, cull, colours, out, stats);
    return out;
}

void ProjectPolygons(const CameraTransform& camera, const WorldGeometry& world, Cull cull, const VertexColours& colours,
                     std::vector<ScreenPolygon>& out, PolygonStats* stats) {
    PolygonStats local;
    PolygonStats& st = stats ? *stats : local;
    out.resize(world.polygons.size());
    for (std::size_t p = 0; p < world.polygons.size(); ++p) {
        const WorldGeometry::Polygon& wp = world.polygons[p];
        ScreenPolygon& sp = out[p];
        sp.fate = ScreenPolygon::Fate::kScanned;
        sp.backFacing = false;
        sp.v.clear();
        bool inside = true;
        for (std::uint32_t i : wp.v) {
            const auto s = ProjectWorldVertex(camera, world, colours, i, false);
            if (!s) inside = false;
            if (inside) sp.v.push_back(*s);
        }
        if (!inside) {
            sp.fate = ScreenPolygon::Fate::kClipped, sp.v.clear(), ++st.clipped;
            continue;
        }
        std::int64_t sign = 0;
        sp.fate = SnappedOutline(sp.v, &sign);
        if (sp.fate == ScreenPolygon::Fate::kDegenerate) {
            ++st.degenerate;
            continue;
        }
        // As the vertex stage decides a triangle's facing: y down, counter-clockwise as seen is
        // a negative area. Every non-degenerate fan triangle of a convex outline has its sign.
        sp.backFacing = sign > 0;
        if (cull == Cull::kBack && sp.backFacing) {
            sp.fate = ScreenPolygon::Fate::kCulled, ++st.culled;
            continue;
        }
        if (sp.fate == ScreenPolygon::Fate::kNotConvex) {
            ++st.notConvex;
            continue;
        }
        if (sp.backFacing && (colours.back || colours.negateBackNormals))
            for (std::size_t k = 0; k < wp.v.size(); ++k)
                sp.v[k] = *ProjectWorldVertex(camera, world, colours, wp.v[k], true);
        if (!sp.backFacing) std::reverse(sp.v.begin(), sp.v.end());  // positive inside
        ++st.scanned;
    }
}

void PolygonRows::Walk(const ScreenPolygon& polygon, const double* values, int count, int height) {
    if (count > kMaxCount || polygon.v.size() > std::size_t(kMaxPolygonVertices))
        throw std::logic_error("PolygonRows: more values or vertices than it holds");
    count_ = count;
    const std::vector<ScreenVertex>& v = polygon.v;
    const std::size_t n = v.size();
    std::size_t top = 0, bottom = 0;
    for (std::size_t k = 1; k < n; ++k) {
        if (v[k].y < v[top].y) top = k;
        if (v[k].y > v[bottom].y) bottom = k;
    }
    // The fan's rows (raster.h's SetupCoverage).
    const RowRange rows = SampleRows(v[top].y, v[bottom].y, height);
    rowBegin_ = rows.begin, rowEnd_ = rows.end;
    if (rowEnd_ <= rowBegin_) {
        rowEnd_ = rowBegin_;
        return;
    }
    table_.resize(std::size_t(rowEnd_ - rowBegin_) * std::size_t(2 + 2 * count_));  // (every entry written below)

    // Each chain from the top vertex to the bottom one, one way round and the other: its edges
    // that are not horizontal (y is monotone along a chain of a convex outline, so theirs
    // follow one another down), each active while the sample line lies within it.
    for (int chain = 0; chain < 2; ++chain) {
        const std::size_t forward = chain == 0 ? 1 : n - 1;  // +1 or -1 modulo n
        std::array<std::array<std::size_t, 2>, kMaxPolygonVertices> edges;
        std::size_t numEdges = 0;
        for (std::size_t a = top; a != bottom; a = (a + forward) % n)
            if (v[(a + forward) % n].y != v[a].y) edges[numEdges++] = {a, (a + forward) % n};
        std::size_t active = 0;
        double x = 0, dx = 0;
        std::array<double, kMaxCount> value{}, dValue{};
        bool entered = false;
        for (int j = rowBegin_; j < rowEnd_; ++j) {
            const double ys = j + 0.5;
            while (active + 1 < numEdges && Pixels(v[edges[active][1]].y) < ys) ++active, entered = false;
            const std::size_t a = edges[active][0], b = edges[active][1];
            const double y1 = Pixels(v[a].y), y2 = Pixels(v[b].y);
            const double* i1 = &values[a * std::size_t(count_)];
            const double* i2 = &values[b * std::size_t(count_)];
            if (!entered) {  // the edge's first row: the textbook's formula
                const double x1 = Pixels(v[a].x), x2 = Pixels(v[b].x);
                x = (x1 * (ys - y2) + x2 * (y1 - ys)) / (y1 - y2);
                dx = (x2 - x1) / (y2 - y1);
                for (int k = 0; k < count_; ++k) {
                    value[std::size_t(k)] = (i1[k] * (ys - y2) + i2[k] * (y1 - ys)) / (y1 - y2);
                    dValue[std::size_t(k)] = (i2[k] - i1[k]) / (y2 - y1);
                }
                entered = true;
            } else {  // stepping along it: I(j+1) = I(j) + dI/dy
                x += dx;
                for (int k = 0; k < count_; ++k) value[std::size_t(k)] += dValue[std::size_t(k)];
            }
            double* row = &table_[Offset(j)];
            row[chain] = x;
            std::copy_n(value.begin(), count_, row + 2 + chain * count_);
        }
    }
    // x_a is the left crossing: which chain is left depends on the orientation alone, but is
    // taken row by row (at the top and bottom vertices the two coincide).
    for (int j = rowBegin_; j < rowEnd_; ++j) {
        double* row = &table_[Offset(j)];
        if (row[0] > row[1]) {
            std::swap(row[0], row[1]);
            std::swap_ranges(row + 2, row + 2 + count_, row + 2 + count_);
        }
    }
}

}  // namespace slr
