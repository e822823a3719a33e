// SPDX-License-Identifier: MIT
#include "oracle/independent_geometry.h"

#include <cstdint>
#include <limits>

namespace slr::independent {
namespace {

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

// The scene's triangles in world space, in the order both renderers number them: objects in
// order, each object's faces in order, faces of zero area left out. Each corner's vertex normal:
// the object's estimate, or where the object's normals are its faces' (or the estimate
// vanished) the face's: a scanned polygon's Newell normal.
bool WorldTriangles(const Scene& scene, std::vector<WorldTriangle>& world) {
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
            WorldTriangle w;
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
                return false;  // the numbering itself is within rounding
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
    return true;
}

}  // namespace slr::independent
