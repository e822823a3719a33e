// SPDX-License-Identifier: MIT
#include "oracle/shared_stage_check.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <sstream>

namespace slr {
namespace {

constexpr double kUnitRoundoff = 0x1p-53;

// Rounding allowance, in units of u times the magnitude the value was computed from: the shared
// stage forms P*V (entries of up to four products), multiplies by (p, 1) (four more) and divides
// by w; this path subtracts the eye, takes dot products with the unit basis vectors (three
// products, two sums) and divides. Each path stays below 12 roundings of the largest term; 32
// covers both with room for the basis vectors' own rounding (normalize: 3u each).
constexpr double kRoundings = 32;

double MaxAbs(const Vec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

Vec3 TransformPoint(const Mat4& m, const Vec3& p) {  // by hand: row r of m is m[c][r]
    Vec3 out;
    for (int r = 0; r < 3; ++r) out[r] = m[0][r] * p.x + m[1][r] * p.y + m[2][r] * p.z + m[3][r];
    const double w = m[0][3] * p.x + m[1][3] * p.y + m[2][3] * p.z + m[3][3];
    return out / w;
}

// The camera from the scene's numbers: right-handed look-at basis, pinhole or parallel
// projection onto the image (y down), window depth in [0, 1].
struct IndependentCamera {
    Vec3 eye, forward, right, up;
    bool perspective;
    double tanHalf, halfHeight, aspect, nearPlane, farPlane;
    int width, height;

    explicit IndependentCamera(const Scene& s)
        : eye(s.camera.eye),
          perspective(s.camera.projection == Projection::kPerspective),
          tanHalf(std::tan(s.camera.fovYDeg * std::acos(-1.0) / 360.0)),
          halfHeight(s.camera.height / 2),
          aspect(double(s.width) / double(s.height)),
          nearPlane(s.camera.nearPlane),
          farPlane(s.camera.farPlane),
          width(s.width),
          height(s.height) {
        auto unit = [](const Vec3& v) { return v / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); };
        auto cross = [](const Vec3& a, const Vec3& b) {
            return Vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
        };
        forward = unit(s.camera.target - s.camera.eye);
        right = unit(cross(forward, s.camera.up));
        up = cross(right, forward);
    }

    struct Projected {
        double sx, sy, zWin, q, depth;
        double pixelTolerance, zTolerance, relativeTolerance;
        double xNdc, yNdc;
    };
    Projected Project(const Vec3& p) const {
        const Vec3 d = p - eye;
        const double x = right.x * d.x + right.y * d.y + right.z * d.z;
        const double y = up.x * d.x + up.y * d.y + up.z * d.z;
        const double depth = forward.x * d.x + forward.y * d.y + forward.z * d.z;
        const double magnitude = MaxAbs(p) + MaxAbs(eye) + 1;
        Projected r;
        r.depth = depth;
        double scaleX, scaleY;  // ndc per camera-space unit
        if (perspective) {
            scaleY = 1 / (tanHalf * depth);
            scaleX = scaleY / aspect;
            const double a = (farPlane + nearPlane) / (farPlane - nearPlane);
            const double b = 2 * farPlane * nearPlane / (farPlane - nearPlane);
            const double zNdc = a - b / depth;
            r.zWin = zNdc * 0.5 + 0.5;
            r.q = 1 / depth;
            r.zTolerance = kRoundings * kUnitRoundoff * ((a + b / std::abs(depth)) + b / (depth * depth) * magnitude);
            r.relativeTolerance = kRoundings * kUnitRoundoff * magnitude / std::abs(depth);
        } else {
            scaleY = 1 / halfHeight;
            scaleX = scaleY / aspect;
            r.zWin = (depth - nearPlane) / (farPlane - nearPlane);
            r.q = 1;
            r.zTolerance = kRoundings * kUnitRoundoff * (magnitude + farPlane) / (farPlane - nearPlane);
            r.relativeTolerance = kRoundings * kUnitRoundoff;
        }
        r.xNdc = x * scaleX;
        r.yNdc = y * scaleY;
        r.sx = (r.xNdc * 0.5 + 0.5) * width;
        r.sy = (0.5 - r.yNdc * 0.5) * height;
        // ndc = x / w: its error is the numerator's (roundings x magnitude x scale) plus |ndc|
        // times w's relative error (roundings x magnitude / depth: w cancels where the point is
        // far from the eye but near its image plane); in pixels, times the image's larger side;
        // plus the rounding of sx itself.
        const double ndc = std::max(std::abs(r.xNdc), std::abs(r.yNdc));
        r.pixelTolerance =
            (kRoundings * kUnitRoundoff * (magnitude * std::max(std::abs(scaleX), std::abs(scaleY)) + 1) +
             ndc * r.relativeTolerance) *
                std::max(width, height) +
            4 * kUnitRoundoff * std::max(std::abs(r.sx), std::abs(r.sy));
        return r;
    }
};

}  // namespace

SharedStageResult CheckSharedStage(const Scene& scene, const std::vector<ScreenTriangle>& triangles,
                                   const VertexStageStats* counts) {
    SharedStageResult result;
    bool everyTriangleChecked = true;
    const IndependentCamera camera(scene);
    auto fail = [&](const std::string& what) {
        if (result.failure.empty()) result.failure = what;
    };

    // The scene's triangles in world space, in the order both renderers number them: objects in
    // order, each object's faces in order, faces of zero area left out.
    struct World {
        std::array<Vec3, 3> p;
        Vec3 faceNormal;
        double magnitude;
    };
    std::vector<World> world;
    for (const Object& o : scene.objects)
        for (const auto& idx : o.mesh.indices) {
            World w;
            for (int k = 0; k < 3; ++k)
                w.p[std::size_t(k)] = TransformPoint(o.transform, o.mesh.positions[idx[std::size_t(k)]]);
            const Vec3 e1 = w.p[1] - w.p[0], e2 = w.p[2] - w.p[0];
            const Vec3 n(e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x);
            const double len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
            // Faces whose edges' cross product is below 1e-12 of the product of their lengths are
            // degenerate (rounding noise) and dropped, which renumbers those after them.
            auto length = [](const Vec3& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); };
            const double threshold = 1e-12 * length(e1) * length(e2);
            if (std::abs(len - threshold) <= 1e-6 * threshold) {
                result.applicable = false;  // the numbering itself is within rounding
                return result;
            }
            if (!(len > threshold) || !std::isfinite(len)) continue;
            w.faceNormal = n / len;
            w.magnitude = std::max({MaxAbs(w.p[0]), MaxAbs(w.p[1]), MaxAbs(w.p[2])}) + 1;
            world.push_back(w);
        }

    std::map<std::uint32_t, std::vector<const ScreenTriangle*>> bySource;
    for (const ScreenTriangle& t : triangles) {
        if (t.source >= world.size()) {
            std::ostringstream m;
            m << "a screen triangle's source " << t.source << " is beyond the scene's " << world.size()
              << " non-degenerate triangles";
            fail(m.str());
            return result;
        }
        bySource[t.source].push_back(&t);
    }

    const double guard = 2 * kGuardBandPixels / double(std::max(scene.width, scene.height));
    for (std::uint32_t s = 0; s < world.size(); ++s) {
        const World& w = world[s];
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
        // Interpolation over the exact positions unless the snapped triangle is a sliver (its
        // altitude on the longest edge below kMinExactAltitude) or the exact projection is not
        // oriented as the snapped one (vertex_stage.h): from the snapped integers and this
        // oracle's own projections (hypot for the edges), undecided within rounding of either test.
        {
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
            const double altitude =
                double(area2 > 0 ? area2 : -area2) / double(kSubpixelScale * kSubpixelScale) / longest;
            if (std::abs(exactArea2) <= areaTolerance || std::abs(altitude - kMinExactAltitude) <= 1e-9) {
                ++result.ambiguous;
            } else if (const bool snapped = !(exactArea2 > 0) || altitude < kMinExactAltitude;
                       t.snappedInterpolation != snapped) {
                fail(where.str() + (snapped ? ": a sliver (altitude " : ": altitude ") + std::to_string(altitude) +
                     " px), the shared stage interpolates over its " + (t.snappedInterpolation ? "snapped" : "exact") +
                     " positions");
                return result;
            }
        }
        // Each screen vertex is one of the world triangle's corners, projected.
        for (int k = 0; k < 3; ++k) {
            const ScreenVertex& sv = t.v[std::size_t(k)];
            const Vec3 position(sv.varyings[kVaryingPosition], sv.varyings[kVaryingPosition + 1],
                                sv.varyings[kVaryingPosition + 2]);
            int corner = -1;
            for (int c = 0; c < 3; ++c)
                if (MaxAbs(position - w.p[std::size_t(c)]) <= kRoundings * kUnitRoundoff * w.magnitude) corner = c;
            std::ostringstream m;
            m << where.str() << " vertex " << k;
            if (corner < 0) {
                m << ": its world position (" << position.x << ", " << position.y << ", " << position.z
                  << ") is none of the scene triangle's corners";
                fail(m.str());
                return result;
            }
            const auto& v = pr[std::size_t(corner)];
            ++result.verticesChecked;
            if (sv.x != x[std::size_t(corner)] || sv.y != y[std::size_t(corner)]) {
                m << ": snapped to (" << sv.x << ", " << sv.y << ")/256, the camera puts it at (" << v.sx << ", "
                  << v.sy << ") px = (" << x[std::size_t(corner)] << ", " << y[std::size_t(corner)] << ")/256";
                fail(m.str());
                return result;
            }
            if (!(std::abs(sv.sx - v.sx) <= v.pixelTolerance && std::abs(sv.sy - v.sy) <= v.pixelTolerance)) {
                m << ": projected to (" << sv.sx << ", " << sv.sy << ") px, the camera says (" << v.sx << ", " << v.sy
                  << ") within " << v.pixelTolerance;
                fail(m.str());
                return result;
            }
            if (!(std::abs(sv.zWin - v.zWin) <= v.zTolerance)) {
                m << ": window depth " << sv.zWin << ", the camera says " << v.zWin << " within " << v.zTolerance;
                fail(m.str());
                return result;
            }
            if (!(std::abs(sv.q - v.q) <= v.relativeTolerance * std::abs(v.q) &&
                  std::abs(sv.viewDepth - v.depth) <=
                      v.relativeTolerance * std::abs(v.depth) + kRoundings * kUnitRoundoff * w.magnitude)) {
                m << ": 1/w " << sv.q << " and view depth " << sv.viewDepth << ", the camera says " << v.q << " and "
                  << v.depth;
                fail(m.str());
                return result;
            }
        }
    }
    result.countsExact = everyTriangleChecked;
    if (counts) {
        auto check = [&](const char* what, std::size_t stage, std::size_t predicted) {
            if (result.countsExact ? stage == predicted : stage >= predicted) return;
            std::ostringstream m;
            m << "the shared stage counted " << stage << " " << what << " triangles, the independent projection "
              << (result.countsExact ? "" : "at least ") << predicted;
            fail(m.str());
        };
        check("degenerate", counts->degenerate, result.predicted.degenerate);
        check("culled", counts->culledBack, result.predicted.culledBack);
        check("off-screen or beyond-far", counts->outside, result.predicted.outside);
        check("near-clipped", counts->clippedNear, 0);
        check("guard-clipped", counts->clippedGuard, 0);
    }
    return result;
}

}  // namespace slr
