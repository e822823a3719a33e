// SPDX-License-Identifier: MIT
// Scanned polygons: the shared rows against a direct evaluation, and step 2b's premise.
#include "oracle/polygon_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/geometry.h"
#include "reference/raster.h"
#include "reference/scanline.h"

namespace slr {
namespace {

double Pixels(std::int64_t fixed) { return double(fixed) / double(kSubpixelScale); }

// One edge's crossing with the sample line, directly: t = (y_s - y1) / (y2 - y1),
// I = I1 + t (I2 - I1) (another form than the walk's), and the bound on the walk's difference
// from it. The walk enters the edge with the textbook's formula (a few roundings of the
// operands' size M = max |I1|, |I2|) and then adds dI = (I2 - I1) / (y2 - y1) once per row: after
// k rows, k roundings of a running value <= M + |dI| and k times dI's own 3 roundings, with
// k |dI| <= 2M + |dI| (the edge spans k - 1 rows at least). With the direct form's 4 roundings:
//   |walk - direct| <= 2^-53 ((k + 8) (M + |dI|) + 6 (2M + |dI|)),
// doubled for the roundings of the interpolation parameter.
struct Crossing {
    double x, xTolerance;
    std::vector<double> value, tolerance;
};

double WalkTolerance(double m, double d, int k) { return 0x1p-52 * ((k + 8) * (m + d) + 6 * (2 * m + d)); }

}  // namespace

Scene Triangulated(const Scene& scene) {
    Scene s = scene;
    s.render.polygons = PolygonMode::kTriangulate;
    return s;
}

PolygonCheckResult CheckScannedPolygons(const Scene& scene, const ref::RenderOutputs& out) {
    PolygonCheckResult result;
    const Interpolation interpolation = scene.render.interpolation;
    const WorldGeometry world = BuildWorldGeometry(scene);
    // Each scanned polygon's pieces among the screen triangles.
    std::vector<std::vector<std::size_t>> pieces(out.polygons.size());
    for (std::size_t t = 0; t < out.triangles.size(); ++t) {
        const std::int32_t p = world.triangles[out.triangles[t].source].polygon;
        if (p != WorldGeometry::kNoPolygon) pieces[std::size_t(p)].push_back(t);
    }
    for (std::size_t p = 0; p < out.polygons.size(); ++p) {
        const ScreenPolygon& polygon = out.polygons[p];
        if (polygon.fate != ScreenPolygon::Fate::kScanned) continue;
        const std::size_t n = polygon.v.size();
        std::vector<std::array<double, kNumInterpolants>> vertexValues(n);
        std::vector<double> values;
        for (std::size_t k = 0; k < n; ++k) {
            vertexValues[k] = ref::VertexInterpolants(polygon.v[k], interpolation);
            values.insert(values.end(), vertexValues[k].begin(), vertexValues[k].end());
        }
        const PolygonRows rows(polygon, values, kNumInterpolants, scene.height);
        ++result.polygons;
        auto fail = [&](int j, const std::string& what) {
            std::ostringstream m;
            m << "polygon " << p << " (" << n << " vertices), row " << j << ": " << what;
            result.failure = m.str();
            return result;
        };
        for (int j = rows.RowBegin(); j < rows.RowEnd(); ++j) {
            ++result.rows;
            const double ys = j + 0.5;
            std::vector<Crossing> crossings;
            for (std::size_t k = 0; k < n; ++k) {
                const ScreenVertex& a = polygon.v[k];
                const ScreenVertex& b = polygon.v[(k + 1) % n];
                if (a.y == b.y) continue;
                const double y1 = Pixels(a.y), y2 = Pixels(b.y);
                if (ys < std::min(y1, y2) || ys > std::max(y1, y2)) continue;
                const double t = (ys - y1) / (y2 - y1);
                // Rows the walk may have stepped along this edge (from its first row).
                const int firstRow = std::max(rows.RowBegin(), int(std::ceil(std::min(y1, y2) - 0.5)));
                const int steps = j - firstRow;
                Crossing c;
                const double x1 = Pixels(a.x), x2 = Pixels(b.x);
                c.x = x1 + t * (x2 - x1);
                c.xTolerance =
                    WalkTolerance(std::max(std::abs(x1), std::abs(x2)), std::abs((x2 - x1) / (y2 - y1)), steps);
                const auto& i1 = vertexValues[k];
                const auto& i2 = vertexValues[(k + 1) % n];
                for (int s = 0; s < kNumInterpolants; ++s) {
                    c.value.push_back(i1[std::size_t(s)] + t * (i2[std::size_t(s)] - i1[std::size_t(s)]));
                    const double m = std::max(std::abs(i1[std::size_t(s)]), std::abs(i2[std::size_t(s)]));
                    c.tolerance.push_back(
                        WalkTolerance(m, std::abs((i2[std::size_t(s)] - i1[std::size_t(s)]) / (y2 - y1)), steps));
                }
                crossings.push_back(std::move(c));
            }
            if (crossings.size() < 2) return fail(j, "the sample line meets fewer than two edges");
            // The walk's crossings must be the outline's leftmost and rightmost, with their values
            // (at a vertex several edges cross at one point: any of them).
            auto matches = [&](double x, const double* v) {
                for (const Crossing& c : crossings) {
                    if (std::abs(c.x - x) > c.xTolerance) continue;
                    bool all = true;
                    for (int s = 0; s < kNumInterpolants && all; ++s)
                        all = std::abs(c.value[std::size_t(s)] - v[s]) <= c.tolerance[std::size_t(s)];
                    if (all) return true;
                }
                return false;
            };
            double lo = crossings[0].x, hi = lo;
            for (const Crossing& c : crossings) lo = std::min(lo, c.x), hi = std::max(hi, c.x);
            const double xTolerance = std::max_element(crossings.begin(), crossings.end(), [](auto& a, auto& b) {
                                          return a.xTolerance < b.xTolerance;
                                      })->xTolerance;
            if (std::abs(rows.Xa(j) - lo) > xTolerance || std::abs(rows.Xb(j) - hi) > xTolerance) {
                std::ostringstream m;
                m << "crossings " << rows.Xa(j) << ", " << rows.Xb(j) << " (walked) vs " << lo << ", " << hi
                  << " (direct)";
                return fail(j, m.str());
            }
            if (!matches(rows.Xa(j), rows.Ia(j)))
                return fail(j, "the values at the left crossing differ from the edge's");
            if (!matches(rows.Xb(j), rows.Ib(j)))
                return fail(j, "the values at the right crossing differ from the edge's");

            // Step 2b's premise: the pieces' samples on this row form one run between the crossings.
            std::vector<ref::Span> spans;
            for (std::size_t t : pieces[p]) {
                const ref::Span s =
                    ref::CoveredSpan(ref::SetupCoverage(out.triangles[t], scene.height), j, scene.width);
                if (!s.Empty()) spans.push_back(s);
            }
            std::sort(spans.begin(), spans.end(),
                      [](const ref::Span& a, const ref::Span& b) { return a.begin < b.begin; });
            for (std::size_t k = 0; k < spans.size(); ++k) {
                if (k > 0 && spans[k].begin != spans[k - 1].end)
                    return fail(j, "its fan's samples are not one run (a gap or an overlap at pixel " +
                                       std::to_string(spans[k].begin) + ")");
                if (spans[k].begin + 0.5 < rows.Xa(j) - xTolerance || spans[k].end - 0.5 > rows.Xb(j) + xTolerance)
                    return fail(j, "a sample of its fan lies outside the crossings");
            }
        }
    }
    return result;
}

}  // namespace slr
