// SPDX-License-Identifier: MIT
#include "harness/gl/gl_raster.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <sstream>

#include "core/varyings.h"
#include "harness/gl/gl_compare.h"
#include "reference/raster.h"
#include <unistd.h>

#if SLR_WITH_GL
#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#endif

namespace slr {

std::string GlComparison::Summary() const {
    if (!ran) return "skipped: " + skipped;
    std::ostringstream s;
    s << samplesCompared << " samples compared with " << renderer << ": ";
    if (Differing() == 0)
        s << "identical";
    else
        s << Differing() << " differ (" << coverageDiffers << " coverage, " << winnerDiffers << " winner, "
          << depthDiffers << " depth, " << colourDiffers << " colour; first " << firstDifference << ")";
    s << "; " << ties << " depth ties excluded";
    if (excludedTriangles > 0)
        s << "; " << excludedSamples << " samples of " << excludedTriangles
          << " triangles beyond GL's unclipped range not compared";
    s << "; max depth error/tolerance " << maxDepthErrorOverTolerance;
    if (colourCompared > 0)
        s << "; Gouraud colours at " << colourCompared << " samples, max error/bound " << maxColourErrorOverBound;
    return s.str();
}

RgbImage GlDifferenceMap(const GlComparison& c, const Image& reference) {
    RgbImage map;
    map.width = reference.width;
    map.height = reference.height;
    map.rgb.assign(reference.triangle.size() * 3, 0.0f);
    for (std::size_t k = 0; k < reference.triangle.size(); ++k)
        if (reference.triangle[k] != kNoTriangle) map.rgb[3 * k] = map.rgb[3 * k + 1] = map.rgb[3 * k + 2] = 0.15f;
    auto paint = [&](const std::vector<std::size_t>& pixels, float r, float g, float b) {
        for (std::size_t k : pixels)
            if (k < reference.triangle.size()) map.rgb[3 * k] = r, map.rgb[3 * k + 1] = g, map.rgb[3 * k + 2] = b;
    };
    paint(c.excludedPixels, 0.2f, 0.3f, 0.9f);
    paint(c.tiePixels, 1.0f, 0.9f, 0.0f);
    paint(c.differingPixels, 1.0f, 0.1f, 0.1f);
    return map;
}

namespace {

constexpr double kU = 0x1p-24;
constexpr double kGlRoundings = 256;  // GlDepthTolerance

struct Plane {
    double x0, y0, z0, dzdx, dzdy, slack;  // slack: the coefficients' rounding reach per pixel
};

Plane PlaneOf(const std::array<std::array<double, 2>, 3>& p, const std::array<double, 3>& value) {
    const double x1 = p[1][0] - p[0][0], y1 = p[1][1] - p[0][1], x2 = p[2][0] - p[0][0], y2 = p[2][1] - p[0][1];
    const double z1 = value[1] - value[0], z2 = value[2] - value[0];
    const double area = x1 * y2 - x2 * y1;
    Plane pl{p[0][0], p[0][1], value[0], 0, 0, 0};
    if (area == 0) return pl;
    pl.dzdx = (z1 * y2 - z2 * y1) / area;
    pl.dzdy = (x1 * z2 - x2 * z1) / area;
    pl.slack =
        (std::abs(z1) * (std::abs(x2) + std::abs(y2)) + std::abs(z2) * (std::abs(x1) + std::abs(y1))) / std::abs(area);
    return pl;
}

std::array<double, 3> Depths(const ScreenTriangle& t) { return {t.v[0].zWin, t.v[1].zWin, t.v[2].zWin}; }

Plane PlaneOf(const std::array<std::array<double, 2>, 3>& p, const ScreenTriangle& t) { return PlaneOf(p, Depths(t)); }

std::array<std::array<double, 2>, 3> Snapped(const ScreenTriangle& t) {
    std::array<std::array<double, 2>, 3> p{};
    for (int k = 0; k < 3; ++k) p[std::size_t(k)] = InterpolationPoint(t.v[std::size_t(k)], true);
    return p;
}

double DepthAt(const Plane& pl, int i, int j) {
    return pl.z0 + pl.dzdx * (i + 0.5 - pl.x0) + pl.dzdy * (j + 0.5 - pl.y0);
}

}  // namespace

double SnappedDepthAt(const ScreenTriangle& t, int i, int j) { return DepthAt(PlaneOf(Snapped(t), t), i, j); }

namespace {

// The float32 reach of a plane of these vertex values at the sample (GlDepthTolerance's model).
double PlaneTolerance(const ScreenTriangle& t, const std::array<double, 3>& value, int i, int j) {
    // The plane as llvmpipe may evaluate it, from the window's origin: z = a0 + dzdx x + dzdy y
    // with a0 = z0 - dzdx x0 - dzdy y0, so the terms' magnitudes are those of x0 and x.
    const Plane pl = PlaneOf(Snapped(t), value);
    const double dx = std::abs(i + 0.5) + std::abs(pl.x0), dy = std::abs(j + 0.5) + std::abs(pl.y0);
    const double zMax = std::max({std::abs(value[0]), std::abs(value[1]), std::abs(value[2])});
    return kGlRoundings * kU * (zMax + (std::abs(pl.dzdx) + pl.slack) * dx + (std::abs(pl.dzdy) + pl.slack) * dy);
}

}  // namespace

double GlDepthTolerance(const ScreenTriangle& t, int i, int j) { return PlaneTolerance(t, Depths(t), i, j); }

GlColours GlColoursOf(const Scene& scene, std::size_t scannedPolygons) {
    GlColours c;
    c.compare = scene.render.shading == Shading::kGouraud && scannedPolygons == 0 &&
                scene.render.shadows.method == ShadowMethod::kNone;
    c.perspective = scene.render.interpolation == Interpolation::kPerspective;
    return c;
}

double GlColourBound(const ScreenTriangle& t, int i, int j, int c, bool perspective, double referenceColour) {
    std::array<double, 3> cq{}, q{};
    for (int k = 0; k < 3; ++k) {
        const ScreenVertex& v = t.v[std::size_t(k)];
        q[std::size_t(k)] = perspective ? v.q : 1.0;
        cq[std::size_t(k)] = v.varyings[std::size_t(kVaryingColour + c)] * q[std::size_t(k)];
    }
    const auto p = Snapped(t);
    const double n = DepthAt(PlaneOf(p, cq), i, j), d = DepthAt(PlaneOf(p, q), i, j);
    const double colour = n / d;
    // The quotient of two planes off by their tolerances (first order: e_n / |d| + |n / d| e_d / |d|),
    // the division's and the store's roundings.
    return PlaneTolerance(t, cq, i, j) / std::abs(d) +
           std::abs(colour) * (PlaneTolerance(t, q, i, j) / std::abs(d) + 2 * kU) + std::abs(colour - referenceColour);
}

#if SLR_WITH_GL

namespace {

// The reference's own depth of t at the sample: over the positions it interpolates with.
double ExactDepthAt(const ScreenTriangle& t, int i, int j) {
    std::array<std::array<double, 2>, 3> p{};
    for (int k = 0; k < 3; ++k) p[std::size_t(k)] = InterpolationPoint(t.v[std::size_t(k)], t.snappedInterpolation);
    return DepthAt(PlaneOf(p, t), i, j);
}

}  // namespace

// The comparison of GL's ids and depths with the reference's, given what GL drew.
GlComparison CompareFrames(const std::vector<ScreenTriangle>& triangles, const Image& reference,
                           const std::vector<char>& drawn, const std::vector<std::uint32_t>& glId,
                           const std::vector<float>& glDepth, const std::vector<float>& glColour,
                           const GlColours& colours, std::string renderer) {
    GlComparison c;
    c.ran = true;
    c.renderer = std::move(renderer);
    for (char d : drawn) c.excludedTriangles += d == 0;
    const int w = reference.width, h = reference.height;
    std::vector<std::unique_ptr<ref::TriangleCoverage>> coverage(triangles.size());
    // Two triangles compete by depth at a sample only where no fill rule tells them apart (not
    // slr's, which a fault may share with this comparison, nor GL's): the sample is in both
    // closed triangles, and not on an edge the two share in opposite directions (neighbours
    // across an edge: there the rule alone gives the sample to one of them). On an edge of one
    // inside the other, or on a coincident pair's common edge, both cover it and depth decides.
    auto edgesThrough = [&](std::uint32_t t, int i, int j, std::vector<std::array<std::int64_t, 2>>* on) {
        if (!coverage[t]) coverage[t] = std::make_unique<ref::TriangleCoverage>(ref::SetupCoverage(triangles[t], h));
        for (const ref::Edge& e : coverage[t]->edges) {
            const std::int64_t value = e.Evaluate(ref::SampleCoordinate(i), ref::SampleCoordinate(j));
            if (value < 0) return false;
            if (value == 0) on->push_back({e.dx, e.dy});
        }
        return true;
    };
    auto competeByDepth = [&](std::uint32_t a, std::uint32_t b, int i, int j) {
        std::vector<std::array<std::int64_t, 2>> onA, onB;
        if (!edgesThrough(a, i, j, &onA) || !edgesThrough(b, i, j, &onB)) return false;
        for (const auto& d : onA)
            for (const auto& e : onB)  // collinear (both pass through the sample) and opposed
                if (d[0] * e[1] == d[1] * e[0] && d[0] * e[0] + d[1] * e[1] < 0) return false;
        return true;
    };
    auto differ = [&](std::size_t k, std::size_t& count, const std::string& what) {
        ++count;
        c.differingPixels.push_back(k);
        if (c.firstDifference.empty())
            c.firstDifference = "pixel (" + std::to_string(k % std::size_t(w)) + ", " +
                                std::to_string(k / std::size_t(w)) + "): " + what;
    };
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const std::size_t k = reference.Index(i, j);
            const std::uint32_t a = reference.triangle[k], b = glId[k];
            if (a != kNoTriangle && !drawn[a]) {
                ++c.excludedSamples;
                c.excludedPixels.push_back(k);
                continue;
            }
            ++c.samplesCompared;
            const std::string ids = "reference triangle " + (a == kNoTriangle ? "none" : std::to_string(a)) +
                                    ", GL triangle " + (b == kNoTriangle ? "none" : std::to_string(b));
            if (a == b) {
                if (a == kNoTriangle) continue;
                const double tol = GlDepthTolerance(triangles[a], i, j);
                const double err = std::abs(2.0 * double(glDepth[k]) - SnappedDepthAt(triangles[a], i, j));
                c.maxDepthErrorOverTolerance = std::max(c.maxDepthErrorOverTolerance, tol > 0 ? err / tol : 0.0);
                if (err > tol) {
                    std::ostringstream what;
                    what << ids << ", its depth off by " << err << " (tolerance " << tol << ")";
                    differ(k, c.depthDiffers, what.str());
                    continue;
                }
                if (!colours.compare || glColour.empty()) continue;
                ++c.colourCompared;
                for (int ch = 0; ch < 3; ++ch) {
                    const double ref = reference.rgb[3 * k + std::size_t(ch)];
                    const double bound = GlColourBound(triangles[a], i, j, ch, colours.perspective, ref);
                    const double e = std::abs(double(glColour[4 * k + std::size_t(ch)]) - ref);
                    c.maxColourErrorOverBound = std::max(c.maxColourErrorOverBound, bound > 0 ? e / bound : 0.0);
                    if (e > bound) {
                        std::ostringstream what;
                        what << ids << ", channel " << ch << " of its colour " << glColour[4 * k + std::size_t(ch)]
                             << " against " << ref << " (bound " << bound << ")";
                        differ(k, c.colourDiffers, what.str());
                        break;
                    }
                }
            } else if (a == kNoTriangle || b == kNoTriangle || b >= triangles.size()) {
                differ(k, c.coverageDiffers, ids);
            } else if (!competeByDepth(a, b, i, j)) {
                differ(k, c.winnerDiffers, ids + " (the fill rule decides there)");
            } else {
                const double za = SnappedDepthAt(triangles[a], i, j), zb = SnappedDepthAt(triangles[b], i, j);
                const double reach = GlDepthTolerance(triangles[a], i, j) + GlDepthTolerance(triangles[b], i, j) +
                                     std::abs(za - ExactDepthAt(triangles[a], i, j)) +
                                     std::abs(zb - ExactDepthAt(triangles[b], i, j));
                if (std::abs(za - zb) <= reach) {
                    ++c.ties;
                    c.tiePixels.push_back(k);
                } else {
                    differ(k, c.winnerDiffers,
                           ids + " (depths " + std::to_string(za) + ", " + std::to_string(zb) + ")");
                }
            }
        }
    return c;
}

#endif  // SLR_WITH_GL

}  // namespace slr
