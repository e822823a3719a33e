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
            // The stage's z_clip = a depth - b sums products of up to a x magnitude, and its
            // w = depth; z_ndc = z_clip / w is off by those errors over |w| (a point far to the
            // side of the view axis cancels a large magnitude down to a small depth), plus
            // |z_ndc| times w's relative error. This path's b / depth adds b / depth^2 times
            // depth's error (magnitude).
            const double cancellation = magnitude / std::abs(depth);
            r.zTolerance = kRoundings * kUnitRoundoff *
                           (a + (a + std::abs(zNdc)) * cancellation + b / std::abs(depth) * (1 + cancellation));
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

// The vertex normals of one object from the scene's numbers (docs/design.md section 3), apart
// from the shared stage's code: per mesh vertex, the sum over the faces that use it (a polygon
// counted once, by its Newell normal; a triangle by its edges' cross product; faces of no area
// left out) of the unit face normal (average) or of the face's area vector (area), normalised;
// a file's normals times the transform's cofactor matrix (the inverse transpose up to a
// positive or negative scale), normalised. Each with its rounding tolerance: both paths sum
// the same terms in double, each term within a few roundings of the positions' magnitude.
struct NormalEstimate {
    Vec3 n{0};
    double tolerance = 0;    // per component, covering both paths' rounding
    bool ambiguous = false;  // the sum is within rounding of vanishing (or of the 1e-12 cut-off)
};

Vec3 Cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double Length(const Vec3& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); }

std::vector<NormalEstimate> ObjectVertexNormals(const Object& o, const std::vector<Vec3>& wp, double magnitude) {
    const std::size_t n = o.mesh.positions.size();
    std::vector<NormalEstimate> out(n);
    if (o.normals == NormalMode::kFace) return out;
    if (o.normals == NormalMode::kFile) {
        double a[3][3];  // row r, column c of the transform's linear part
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) a[r][c] = o.transform[c][r];
        double cof[3][3], norm = 0;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) {
                const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
                cof[r][c] = a[r1][c1] * a[r2][c2] - a[r1][c2] * a[r2][c1];  // cyclic: the sign included
                norm = std::max(norm, std::abs(cof[r][c]));
            }
        const double det = a[0][0] * cof[0][0] + a[0][1] * cof[0][1] + a[0][2] * cof[0][2];
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3& f = o.mesh.normals[i];
            Vec3 w;
            for (int r = 0; r < 3; ++r) w[r] = cof[r][0] * f.x + cof[r][1] * f.y + cof[r][2] * f.z;
            const double len = Length(w);
            out[i].n = det < 0 ? -w / len : w / len;
            out[i].tolerance = 2 * kRoundings * kUnitRoundoff * (3 * norm * Length(f) / len + 1);
        }
        return out;
    }
    const bool area = o.normals == NormalMode::kArea;
    std::vector<Vec3> sum(n, Vec3(0));
    std::vector<double> err(n, 0), terms(n, 0);
    const double ep = kRoundings * kUnitRoundoff * magnitude;  // a world position's error
    auto add = [&](const std::vector<std::uint32_t>& v, const Vec3& vec, double vecErr) {
        const double len = Length(vec);
        if (!(len > 0)) return;
        const Vec3 contribution = area ? 0.5 * vec : vec / len;
        const double contributionErr = area ? 0.5 * vecErr : 2 * vecErr / len + 3 * kUnitRoundoff;
        for (auto i : v) {
            sum[i] += contribution;
            err[i] += contributionErr;
            terms[i] += Length(contribution);
        }
    };
    std::vector<char> inPolygon(o.mesh.indices.size(), 0);
    for (const MeshPolygon& p : o.mesh.polygons) {
        std::fill_n(inPolygon.begin() + p.firstTriangle, p.v.size() - 2, 1);
        Vec3 newell(0);
        double newellErr = 0;
        for (std::size_t k = 0; k < p.v.size(); ++k) {
            const Vec3 &a = wp[p.v[k]], &b = wp[p.v[(k + 1) % p.v.size()]];
            newell += Vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
            newellErr += 8 * ep * magnitude + 8 * kUnitRoundoff * magnitude * magnitude;
        }
        add(p.v, newell, newellErr);
    }
    for (std::size_t t = 0; t < o.mesh.indices.size(); ++t) {
        if (inPolygon[t]) continue;
        const auto& idx = o.mesh.indices[t];
        const Vec3 e1 = wp[idx[1]] - wp[idx[0]], e2 = wp[idx[2]] - wp[idx[0]];
        const Vec3 c = Cross(e1, e2);
        const double l1 = Length(e1), l2 = Length(e2);
        if (!(Length(c) > 1e-12 * l1 * l2)) continue;  // degenerate faces take no part
        add({idx[0], idx[1], idx[2]}, c, 4 * ep * (l1 + l2) + 8 * kUnitRoundoff * l1 * l2);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const double len = Length(sum[i]);
        const double e = 2 * (err[i] + 8 * kUnitRoundoff * terms[i]);  // both paths' sums
        out[i].ambiguous = !(len > 2 * e) || std::abs(len - 1e-12) <= e;
        out[i].n = len > 1e-12 ? sum[i] / len : Vec3(0);
        out[i].tolerance = 2 * e / std::max(len, 1e-300) + 6 * kUnitRoundoff;
    }
    return out;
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

    // The scene's triangles in world space, in the order both renderers number them: objects in
    // order, each object's faces in order, faces of zero area left out.
    // Each corner's vertex normal: the object's estimate, or where the object's normals are
    // its faces' (or the estimate vanished) the face's: a scanned polygon's Newell normal.
    struct World {
        std::array<Vec3, 3> p;
        Vec3 faceNormal;
        double magnitude;
        std::array<NormalEstimate, 3> normal;
    };
    std::vector<World> world;
    const bool scan = scene.render.polygons == PolygonMode::kScan;
    for (const Object& o : scene.objects) {
        std::vector<Vec3> wp;
        double objectMagnitude = 1;
        for (const Vec3& p : o.mesh.positions) {
            wp.push_back(TransformPoint(o.transform, p));
            objectMagnitude = std::max(objectMagnitude, MaxAbs(wp.back()) + 1);
        }
        const std::vector<NormalEstimate> vertexNormals = ObjectVertexNormals(o, wp, objectMagnitude);
        std::vector<std::int64_t> polygonOf(o.mesh.indices.size(), -1);
        for (std::size_t k = 0; k < o.mesh.polygons.size(); ++k)
            std::fill_n(polygonOf.begin() + o.mesh.polygons[k].firstTriangle, o.mesh.polygons[k].v.size() - 2,
                        std::int64_t(k));
        for (std::size_t ti = 0; ti < o.mesh.indices.size(); ++ti) {
            const auto& idx = o.mesh.indices[ti];
            World w;
            for (int k = 0; k < 3; ++k) w.p[std::size_t(k)] = wp[idx[std::size_t(k)]];
            const Vec3 e1 = w.p[1] - w.p[0], e2 = w.p[2] - w.p[0];
            const Vec3 n(e1.y * e2.z - e1.z * e2.y, e1.z * e2.x - e1.x * e2.z, e1.x * e2.y - e1.y * e2.x);
            const double len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
            // Faces whose edges' cross product is below 1e-12 of the product of their lengths are
            // degenerate (rounding noise) and dropped, which renumbers those after them.
            auto length = [](const Vec3& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); };
            const double threshold = 1e-12 * length(e1) * length(e2);
            // The cross product's rounding, both paths (positions within ep of each other,
            // the products and sums): near the cut-off it is most of the length itself.
            const double ep = kRoundings * kUnitRoundoff * objectMagnitude;
            const double crossError = 4 * ep * (length(e1) + length(e2)) + 8 * kUnitRoundoff * length(e1) * length(e2);
            if (std::abs(len - threshold) <= crossError + 1e-6 * threshold) {
                result.applicable = false;  // the numbering itself is within rounding
                return result;
            }
            if (!(len > threshold) || !std::isfinite(len)) continue;
            w.faceNormal = n / len;
            w.magnitude = std::max({MaxAbs(w.p[0]), MaxAbs(w.p[1]), MaxAbs(w.p[2])}) + 1;
            // The face's own normal: the triangle's, or in scan mode its polygon's Newell normal.
            NormalEstimate face;
            face.n = w.faceNormal;
            face.tolerance = 2 * (2 * crossError / len) + 6 * kUnitRoundoff;
            if (scan && polygonOf[ti] >= 0) {
                const MeshPolygon& poly = o.mesh.polygons[std::size_t(polygonOf[ti])];
                Vec3 newell(0);
                for (std::size_t k = 0; k < poly.v.size(); ++k) {
                    const Vec3 &a = wp[poly.v[k]], &b = wp[poly.v[(k + 1) % poly.v.size()]];
                    newell += Vec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
                }
                const double nl = Length(newell);
                face.n = nl > 0 ? newell / nl : Vec3(0, 0, 1);
                face.tolerance =
                    2 * (2 * double(poly.v.size()) *
                         (8 * ep * objectMagnitude + 8 * kUnitRoundoff * objectMagnitude * objectMagnitude) /
                         std::max(nl, 1e-300)) +
                    6 * kUnitRoundoff;
                face.ambiguous = !(nl > face.tolerance * nl);
            }
            for (int k = 0; k < 3; ++k) {
                const NormalEstimate& v = vertexNormals[idx[std::size_t(k)]];
                // A vertex whose normal vanished takes the face's; within rounding of that, undecided.
                const bool useFace = o.normals == NormalMode::kFace || v.n == Vec3(0);
                w.normal[std::size_t(k)] = useFace ? face : v;
                if (o.normals != NormalMode::kFace && v.ambiguous) w.normal[std::size_t(k)].ambiguous = true;
            }
            world.push_back(w);
        }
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
                m << ": window depth " << sv.zWin << ", the camera says " << v.zWin << ": they differ by "
                  << std::abs(sv.zWin - v.zWin) << ", beyond " << v.zTolerance;
                fail(m.str());
                return result;
            }
            const NormalEstimate& faces = w.normal[std::size_t(corner)];
            const Vec3 normal(sv.varyings[kVaryingNormal], sv.varyings[kVaryingNormal + 1],
                              sv.varyings[kVaryingNormal + 2]);
            // Two-sided "facing": a back face carries its vertices' normals negated.
            const Vec3 sided = backFacing && FlipsBackFaces(scene.render) ? -faces.n : faces.n;
            if (faces.ambiguous) {
                ++result.ambiguousNormals;
            } else if (!(MaxAbs(normal - sided) <= faces.tolerance)) {
                m << ": vertex normal (" << normal.x << ", " << normal.y << ", " << normal.z << "), its faces say ("
                  << sided.x << ", " << sided.y << ", " << sided.z << ") within " << faces.tolerance;
                fail(m.str());
                return result;
            } else {
                ++result.normalsChecked;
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
