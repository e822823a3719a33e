// SPDX-License-Identifier: MIT
#include "oracle/shared_stage_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <sstream>

#include "oracle/independent_geometry.h"

namespace slr {

using namespace independent;

namespace {

// Interpolation over the exact positions unless the snapped triangle is a sliver (its
// altitude on the longest edge below kMinExactAltitude) or the exact projection is not
// oriented as the snapped one (vertex_stage.h): from the snapped integers and this
// oracle's own projections (hypot for the edges), undecided within rounding of either test.
// Empty if it agrees (or is within rounding: counted), else what differs.
std::string CheckInterpolationChoice(const std::array<IndependentCamera::Projected, 3>& pr,
                                     const std::array<std::int64_t, 3>& x, const std::array<std::int64_t, 3>& y,
                                     std::int64_t area2, const ScreenTriangle& t, SharedStageResult& result) {
    const double sign = area2 > 0 ? 1.0 : -1.0;
    const double exactArea2 =
        sign * ((pr[1].sx - pr[0].sx) * (pr[2].sy - pr[0].sy) - (pr[2].sx - pr[0].sx) * (pr[1].sy - pr[0].sy));
    double longest = 0, extent = 0, tolerance = 0;
    for (int k = 0; k < 3; ++k) {
        const int n = (k + 1) % 3;
        longest = std::max(longest, std::hypot(double(x[std::size_t(n)] - x[std::size_t(k)]),
                                               double(y[std::size_t(n)] - y[std::size_t(k)])));
        extent = std::max({extent, std::abs(pr[std::size_t(k)].sx), std::abs(pr[std::size_t(k)].sy)});
        tolerance = std::max(tolerance, pr[std::size_t(k)].pixelTolerance);
    }
    longest /= double(kSubpixelScale);
    // The exact area's error: each coordinate within its tolerance, products of extents.
    const double areaTolerance = 8 * tolerance * extent + 8 * kUnitRoundoff * extent * extent;
    const double altitude = double(area2 > 0 ? area2 : -area2) / double(kSubpixelScale * kSubpixelScale) / longest;
    if (std::abs(exactArea2) <= areaTolerance || std::abs(altitude - kMinExactAltitude) <= 1e-9) {
        ++result.ambiguous;
    } else if (const bool snapped = !(exactArea2 > 0) || altitude < kMinExactAltitude;
               t.snappedInterpolation != snapped) {
        return (snapped ? ": a sliver (altitude " : ": altitude ") + std::to_string(altitude) +
               " px), the shared stage interpolates over its " + (t.snappedInterpolation ? "snapped" : "exact") +
               " positions";
    }
    return {};
}

// Screen vertex k of world triangle w's screen triangle: one of its corners, snapped, projected,
// at its depths, with its faces' normal. Empty if it agrees, else what differs.
std::string CheckScreenVertex(const Scene& scene, const WorldTriangle& w,
                              const std::array<IndependentCamera::Projected, 3>& pr,
                              const std::array<std::int64_t, 3>& x, const std::array<std::int64_t, 3>& y,
                              bool backFacing, const ScreenVertex& sv, int k, const std::string& where,
                              SharedStageResult& result) {
    const Vec3 position(sv.varyings[kVaryingPosition], sv.varyings[kVaryingPosition + 1],
                        sv.varyings[kVaryingPosition + 2]);
    int corner = -1;
    for (int c = 0; c < 3; ++c)
        if (MaxAbs(position - w.p[std::size_t(c)]) <= kRoundings * kUnitRoundoff * w.magnitude) corner = c;
    std::ostringstream m;
    m << where << " vertex " << k;
    if (corner < 0) {
        m << ": its world position (" << position.x << ", " << position.y << ", " << position.z
          << ") is none of the scene triangle's corners";
        return m.str();
    }
    const auto& v = pr[std::size_t(corner)];
    ++result.verticesChecked;
    if (sv.x != x[std::size_t(corner)] || sv.y != y[std::size_t(corner)]) {
        m << ": snapped to (" << sv.x << ", " << sv.y << ")/256, the camera puts it at (" << v.sx << ", " << v.sy
          << ") px = (" << x[std::size_t(corner)] << ", " << y[std::size_t(corner)] << ")/256";
        return m.str();
    }
    if (!(std::abs(sv.sx - v.sx) <= v.pixelTolerance && std::abs(sv.sy - v.sy) <= v.pixelTolerance)) {
        m << ": projected to (" << sv.sx << ", " << sv.sy << ") px, the camera says (" << v.sx << ", " << v.sy
          << ") within " << v.pixelTolerance;
        return m.str();
    }
    if (!(std::abs(sv.zWin - v.zWin) <= v.zTolerance)) {
        m << ": window depth " << sv.zWin << ", the camera says " << v.zWin << ": they differ by "
          << std::abs(sv.zWin - v.zWin) << ", beyond " << v.zTolerance;
        return m.str();
    }
    const NormalEstimate& faces = w.normal[std::size_t(corner)];
    const Vec3 normal(sv.varyings[kVaryingNormal], sv.varyings[kVaryingNormal + 1], sv.varyings[kVaryingNormal + 2]);
    // Two-sided "facing": a back face carries its vertices' normals negated.
    const Vec3 sided = backFacing && FlipsBackFaces(scene.render) ? -faces.n : faces.n;
    if (faces.ambiguous) {
        ++result.ambiguousNormals;
    } else if (!(MaxAbs(normal - sided) <= faces.tolerance)) {
        m << ": vertex normal (" << normal.x << ", " << normal.y << ", " << normal.z << "), its faces say (" << sided.x
          << ", " << sided.y << ", " << sided.z << ") within " << faces.tolerance;
        return m.str();
    } else {
        ++result.normalsChecked;
    }
    if (!(std::abs(sv.q - v.q) <= v.relativeTolerance * std::abs(v.q) &&
          std::abs(sv.viewDepth - v.depth) <=
              v.relativeTolerance * std::abs(v.depth) + kRoundings * kUnitRoundoff * w.magnitude)) {
        m << ": 1/w " << sv.q << " and view depth " << sv.viewDepth << ", the camera says " << v.q << " and "
          << v.depth;
        return m.str();
    }
    return {};
}

// The stage's counts of dropped triangles against the prediction: equal where every triangle
// was checked, else at least the prediction.
void CheckDroppedCounts(const VertexStageStats& counts, SharedStageResult& result) {
    auto check = [&](const char* what, std::size_t stage, std::size_t predicted) {
        if (result.countsExact ? stage == predicted : stage >= predicted) return;
        std::ostringstream m;
        m << "the shared stage counted " << stage << " " << what << " triangles, the independent projection "
          << (result.countsExact ? "" : "at least ") << predicted;
        if (result.failure.empty()) result.failure = m.str();
    };
    check("degenerate", counts.degenerate, result.predicted.degenerate);
    check("culled", counts.culledBack, result.predicted.culledBack);
    check("off-screen or beyond-far", counts.outside, result.predicted.outside);
    check("near-clipped", counts.clippedNear, 0);
    check("guard-clipped", counts.clippedGuard, 0);
}

// The corners snapped to the subpixel grid as the stage snaps them; false if a coordinate lies
// within rounding of a half grid step (either way is right).
bool SnapCorners(const std::array<IndependentCamera::Projected, 3>& pr, std::array<std::int64_t, 3>& x,
                 std::array<std::int64_t, 3>& y) {
    bool snapAmbiguous = false;
    for (int k = 0; k < 3; ++k) {
        const auto& v = pr[std::size_t(k)];
        auto snap = [&](double pixels, std::int64_t& out) {
            const double units = pixels * double(kSubpixelScale);
            const double tolerance = v.pixelTolerance * double(kSubpixelScale);
            if (std::abs(units - std::floor(units) - 0.5) <= tolerance) snapAmbiguous = true;
            out = std::int64_t(std::nearbyint(units));
        };
        snap(v.sx, x[std::size_t(k)]);
        snap(v.sy, y[std::size_t(k)]);
    }
    return !snapAmbiguous;
}

// The screen triangles of each world triangle; or what is wrong with a source number.
std::string BySource(const std::vector<ScreenTriangle>& triangles, std::size_t worldTriangles,
                     std::map<std::uint32_t, std::vector<const ScreenTriangle*>>& bySource) {
    for (const ScreenTriangle& t : triangles) {
        if (t.source >= worldTriangles) {
            std::ostringstream m;
            m << "a screen triangle's source " << t.source << " is beyond the scene's " << worldTriangles
              << " non-degenerate triangles";
            return m.str();
        }
        bySource[t.source].push_back(&t);
    }
    return {};
}

}  // namespace

SharedStageResult CheckSharedStage(const Scene& scene, const std::vector<ScreenTriangle>& triangles,
                                   const VertexStageStats* counts) {
    SharedStageResult result;
    bool everyTriangleChecked = true;
    const IndependentCamera camera(scene);
    auto fail = [&](const std::string& what) {
        if (result.failure.empty()) result.failure = what;
    };

    std::vector<independent::WorldTriangle> world;
    if (!independent::WorldTriangles(scene, world)) {
        result.applicable = false;
        return result;
    }

    std::map<std::uint32_t, std::vector<const ScreenTriangle*>> bySource;
    if (const std::string d = BySource(triangles, world.size(), bySource); !d.empty()) {
        fail(d);
        return result;
    }

    const double guard = 2 * kGuardBandPixels / double(std::max(scene.width, scene.height));
    for (std::uint32_t s = 0; s < world.size(); ++s) {
        const independent::WorldTriangle& w = world[s];
        std::array<IndependentCamera::Projected, 3> pr;
        bool unclipped = true, nearAmbiguous = false;
        for (int k = 0; k < 3; ++k) {
            pr[std::size_t(k)] = camera.Project(w.p[std::size_t(k)]);
            const auto& v = pr[std::size_t(k)];
            // The shared stage clips at the near plane and the guard band: within rounding of
            // them the decision may go either way.
            const double depthTolerance = kRoundings * kUnitRoundoff * (w.magnitude + MaxAbs(camera.eye));
            if (v.depth < camera.nearPlane + depthTolerance) unclipped = false;
            if (std::abs(v.depth - camera.nearPlane) <= depthTolerance) nearAmbiguous = true;
            const double band = guard * (1 - 1e-9);
            if (!(std::abs(v.xNdc) < band && std::abs(v.yNdc) < band)) unclipped = false;
        }
        const auto found = bySource.find(s);
        const std::vector<const ScreenTriangle*> screen =
            found == bySource.end() ? std::vector<const ScreenTriangle*>{} : found->second;
        if (!unclipped) {
            if (nearAmbiguous) ++result.ambiguous;
            everyTriangleChecked = false;
            continue;  // clipped: new vertices; the differential check covers what follows
        }

        // Snapped positions, unless a coordinate lies within rounding of a half grid step.
        std::array<std::int64_t, 3> x{}, y{};
        const bool snapAmbiguous = !SnapCorners(pr, x, y);
        if (snapAmbiguous) {
            ++result.ambiguous;
            everyTriangleChecked = false;
            continue;
        }
        const std::int64_t area2 = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
        const bool backFacing = area2 > 0;  // y down: counter-clockwise as seen has area2 < 0
        const std::int64_t half = kSubpixelScale / 2;
        const std::int64_t minX = std::min({x[0], x[1], x[2]}), maxX = std::max({x[0], x[1], x[2]});
        const std::int64_t minY = std::min({y[0], y[1], y[2]}), maxY = std::max({y[0], y[1], y[2]});
        const bool offScreen = maxX < half || maxY < half || minX > (scene.width - 1) * kSubpixelScale + half ||
                               minY > (scene.height - 1) * kSubpixelScale + half;
        bool allBeyondFar = true, farAmbiguous = false;
        for (const auto& v : pr) {
            allBeyondFar &= v.zWin >= 1.0;
            farAmbiguous |= std::abs(v.zWin - 1.0) <= v.zTolerance;
        }
        if (farAmbiguous) {
            ++result.ambiguous;
            everyTriangleChecked = false;
            continue;
        }
        // The stage's verdict in its order: no area, then facing, then the screen and far plane.
        const bool culled = scene.render.cull == Cull::kBack && backFacing;
        if (area2 == 0)
            ++result.predicted.degenerate;
        else if (culled)
            ++result.predicted.culledBack;
        else if (offScreen || allBeyondFar)
            ++result.predicted.outside;
        const bool expected = area2 != 0 && !culled && !offScreen && !allBeyondFar;
        ++result.trianglesChecked;
        result.checkedSources.push_back(s);
        std::ostringstream where;
        where << "world triangle " << s;
        if (expected != !screen.empty()) {
            fail(where.str() +
                 (expected ? ": the shared stage dropped it (area, facing, screen and far plane say it is drawn)"
                           : ": the shared stage kept it (it is degenerate, culled, off screen or beyond far)"));
            return result;
        }
        if (screen.empty()) continue;
        if (screen.size() != 1) {
            fail(where.str() + ": an unclipped triangle became " + std::to_string(screen.size()) + " screen triangles");
            return result;
        }
        const ScreenTriangle& t = *screen.front();
        if (t.backFacing != backFacing) {
            fail(where.str() + (backFacing ? ": back-facing, the shared stage says front"
                                           : ": front-facing, the shared stage says back"));
            return result;
        }
        if (const std::string d = CheckInterpolationChoice(pr, x, y, area2, t, result); !d.empty()) {
            fail(where.str() + d);
            return result;
        }
        // Each screen vertex is one of the world triangle's corners, projected.
        for (int k = 0; k < 3; ++k)
            if (const std::string d =
                    CheckScreenVertex(scene, w, pr, x, y, backFacing, t.v[std::size_t(k)], k, where.str(), result);
                !d.empty()) {
                fail(d);
                return result;
            }
    }
    result.countsExact = everyTriangleChecked;
    if (counts) CheckDroppedCounts(*counts, result);
    return result;
}

}  // namespace slr
