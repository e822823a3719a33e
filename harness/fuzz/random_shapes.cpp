// SPDX-License-Identifier: MIT
#include "harness/fuzz/random_shapes.h"

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "core/geometry.h"
#include "harness/errors.h"
#include "harness/io/scene_io.h"

namespace slr::fuzzgen {

// A world point that the camera projects onto screen position (sx, sy) pixels at NDC depth z.
Vec3 Unproject(const CameraTransform& cam, double sx, double sy, double zNdc) {
    const Vec4 ndc(2 * sx / cam.width - 1, 1 - 2 * sy / cam.height, zNdc, 1);
    const Vec4 w = glm::inverse(cam.viewProjection) * ndc;
    return Vec3(w) / w.w;
}

// Screen coordinates biased toward the raster rules' hard cases, and the tiles' edges.
double HardScreenCoordinate(Random& r, int pixels, int tileSize) {
    const int i = r.Int(-2, pixels + 1);
    switch (r.Int(0, 5)) {
        case 5: {  // on or next to a tile boundary (a span that starts, ends or crosses there)
            const int edge = r.Int(0, pixels / tileSize + 1) * tileSize;
            return edge + std::array{0.0, 0.5, -0.5, 1.0 / 256, -1.0 / 256, 0.5 / 256}[std::size_t(r.Int(0, 5))];
        }
        case 0:
            return i + 0.5;  // a pixel centre (sample point)
        case 1:
            return double(i);  // a pixel corner
        case 2:
            return i + r.Int(0, 255) / 256.0;  // on the 1/256 snapping grid
        case 3:
            return i + (r.Int(0, 255) + 0.5) / 256.0;  // halfway between grid points
        default:
            return r.Uniform(-2, pixels + 2);
    }
}

Object TrianglesOf(std::vector<Vec3> positions, std::vector<std::array<std::uint32_t, 3>> indices, Random& r,
                   int material) {
    Object o;
    o.mesh.positions = std::move(positions);
    o.mesh.indices = std::move(indices);
    o.material = material;
    const int mode = r.Int(0, 3);
    if (mode == 0) {
        o.normals = NormalMode::kFace;
    } else if (mode == 1) {
        // Averaged by face or by area, chosen without a draw (so that every other draw of a
        // seed's cases stays where it was): by the vertex count.
        o.normals = o.mesh.positions.size() % 4 < 2 ? NormalMode::kAverage : NormalMode::kArea;
    } else {  // file normals: perturbed, sometimes strongly (opposite normals interpolate to ~0)
        o.normals = NormalMode::kFile;
        for (std::size_t i = 0; i < o.mesh.positions.size(); ++i)
            o.mesh.normals.push_back(r.Chance(0.1) ? r.Unit() : glm::normalize(Vec3(0, 0, 1) + 0.6 * r.InBox(1)));
    }
    return o;
}

// A closed convex mesh around the origin (tetrahedron, square pyramid, octahedron or box; the
// largest that fits in `room` triangles, or smaller), every face wound outward, so that shadow
// volumes extrude its silhouette and cap it. Sometimes with seams: some faces use a copy of a
// vertex at the same position (as meshes with texture seams have), closed in space but not by
// index.
void ClosedMesh(Random& r, int room, std::vector<Vec3>& p, std::vector<std::array<std::uint32_t, 3>>& idx) {
    std::vector<int> shapes = {0};
    if (room >= 6) shapes.push_back(1);
    if (room >= 8) shapes.push_back(2);
    if (room >= 12) shapes.push_back(3);
    const int shape = shapes[std::size_t(r.Int(0, int(shapes.size()) - 1))];
    std::vector<std::array<int, 3>> faces;
    if (shape == 0) {
        p = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
        faces = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
    } else if (shape == 1) {
        p = {{-1, -1, -0.5}, {1, -1, -0.5}, {1, 1, -0.5}, {-1, 1, -0.5}, {0, 0, 1}};
        faces = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}, {0, 1, 2}, {0, 2, 3}};
    } else if (shape == 2) {
        p = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (int a : {0, 1})
            for (int b : {2, 3})
                for (int c : {4, 5}) faces.push_back({a, b, c});
    } else {
        for (int k = 0; k < 8; ++k) p.push_back({k & 1 ? 1.0 : -1.0, k & 2 ? 1.0 : -1.0, k & 4 ? 1.0 : -1.0});
        for (const auto& q : std::vector<std::array<int, 4>>{
                 {0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}}) {
            faces.push_back({q[0], q[1], q[2]});
            faces.push_back({q[0], q[2], q[3]});
        }
    }
    // Scaled (per axis, a little), rotated and placed in the scene box.
    const Vec3 a1 = r.Unit(), a2 = glm::normalize(glm::cross(a1, r.Unit())), a3 = glm::cross(a1, a2);
    const Vec3 scale = r.Uniform(0.2, 1.0) * Vec3(r.Uniform(0.6, 1.4), r.Uniform(0.6, 1.4), r.Uniform(0.6, 1.4));
    const Vec3 centre = r.InBox(1);
    for (Vec3& v : p) v = centre + scale.x * v.x * a1 + scale.y * v.y * a2 + scale.z * v.z * a3;
    for (auto& f : faces) {  // outward: the face normal points away from the centre
        const Vec3 n =
            glm::cross(p[std::size_t(f[1])] - p[std::size_t(f[0])], p[std::size_t(f[2])] - p[std::size_t(f[0])]);
        if (glm::dot(n, p[std::size_t(f[0])] + p[std::size_t(f[1])] + p[std::size_t(f[2])] - 3.0 * centre) < 0)
            std::swap(f[1], f[2]);
        idx.push_back({std::uint32_t(f[0]), std::uint32_t(f[1]), std::uint32_t(f[2])});
    }
    if (r.Chance(0.3)) {  // a seam: half the faces around one vertex use a copy of it
        const std::uint32_t v = std::uint32_t(r.Int(0, int(p.size()) - 1)), copy = std::uint32_t(p.size());
        p.push_back(p[v]);
        bool flip = false;
        for (auto& f : idx)
            for (auto& corner : f)
                if (corner == v && (flip = !flip)) corner = copy;
    }
}

// The same world triangles through an object transform: a rotation, a scale per axis and a
// translation, with the mesh's positions given in the object's own frame (so the transform
// path of the shared stage is exercised; the world geometry is the same up to rounding).
void PlaceWithTransform(Random& r, Object& o) {
    const Mat4 t = glm::translate(Mat4(1.0), r.InBox(2)) *
                   glm::rotate(Mat4(1.0), r.Uniform(0, 2 * std::acos(-1.0)), r.Unit()) *
                   glm::scale(Mat4(1.0), Vec3(r.Uniform(0.5, 2), r.Uniform(0.5, 2), r.Uniform(0.5, 2)));
    const Mat4 inverse = glm::inverse(t);
    for (Vec3& p : o.mesh.positions) p = Vec3(inverse * Vec4(p, 1.0));
    o.transform = t;
}

// The corners of a strip of `cells` parallelograms sharing edges, two per step along it
// (2k and 2k + 1 across from each other): triangle strips and quad strips both use it.
std::vector<Vec3> StripPoints(Random& r, int cells) {
    const Vec3 o = r.InBox(1), du = 0.6 * r.Unit(), dv = 0.6 * r.Unit();
    // Folded in a zigzag across du (each cell stays a parallelogram: planar and convex), so
    // that the cells meet at an angle and a vertex's averaged normal depends on how each face
    // is counted (a polygon once, not per fan triangle).
    const Vec3 across = glm::length(glm::cross(du, dv)) > 1e-3 ? 0.25 * glm::normalize(glm::cross(du, dv)) : Vec3(0);
    std::vector<Vec3> p;
    for (int k = 0; k <= cells; ++k) {
        const Vec3 fold = double(k % 2) * across;
        p.push_back(o + double(k) * du + fold);
        p.push_back(o + double(k) * du + dv + fold);
    }
    return p;
}

namespace {

// A convex polygon of n vertices on the ellipse (rx, ry) in the plane through c spanned by
// t1, t2: its angles random but in order, so it is convex whatever they are.
std::vector<Vec3> ConvexOutline(Random& r, int n, const Vec3& c, const Vec3& t1, const Vec3& t2, double rx, double ry) {
    std::vector<double> angles;
    const double turn = 2 * std::acos(-1.0);
    if (r.Chance(0.5)) {  // regular, rotated
        const double phase = r.Uniform(0, turn);
        for (int k = 0; k < n; ++k) angles.push_back(phase + turn * k / n);
    } else {
        for (int k = 0; k < n; ++k) angles.push_back(r.Uniform(0, turn));
        std::sort(angles.begin(), angles.end());
    }
    std::vector<Vec3> p;
    for (double a : angles) p.push_back(c + rx * std::cos(a) * t1 + ry * std::sin(a) * t2);
    return p;
}

}  // namespace

// Polygons for the scan (render.polygons "scan"): quads most often, up to 8-gons; slivers,
// near-parallel edges, vertices at the raster's hard screen positions, and strips of quads
// sharing their edges. Each is planar and convex by construction (the loader checks: a
// candidate it refuses is drawn again).
void PolygonFaces(Random& r, const CameraTransform& cam, const Scene& s, int room, std::vector<Vec3>& p,
                  std::vector<std::vector<std::uint32_t>>& faces) {
    const int n = r.Chance(0.5) ? 4 : r.Int(3, std::min(8, room + 2));
    const Vec3 axis = r.Unit();
    const Vec3 t1 = glm::normalize(glm::cross(axis, r.Unit())), t2 = glm::cross(axis, t1);
    const int shape = r.Int(0, 4);
    if (shape == 0) {  // an ellipse's polygon
        p = ConvexOutline(r, n, r.InBox(1), t1, t2, r.Uniform(0.2, 1.5), r.Uniform(0.2, 1.5));
    } else if (shape == 1) {  // a sliver: thin across, long along
        p = ConvexOutline(r, n, r.InBox(1), t1, t2, r.Uniform(0.5, 2), r.Exponent(1e-3, 3e-2));
    } else if (shape == 2) {  // a trapezoid with nearly parallel sides
        const Vec3 c = r.InBox(1);
        const double a = r.Uniform(0.3, 1.2), h = r.Uniform(0.2, 1), b = a * (1 + r.Uniform(-1e-3, 1e-3));
        p = {c - a * t1 - h * t2, c + a * t1 - h * t2, c + b * t1 + h * t2, c - b * t1 + h * t2};
    } else if (shape == 3) {  // on screen: a convex outline around a hard position, at one depth
        const double sx = HardScreenCoordinate(r, s.width, s.render.tileSize);
        const double sy = HardScreenCoordinate(r, s.height, s.render.tileSize);
        const double radius = r.Exponent(0.5, 40), z = r.Uniform(-0.9, 0.99);
        const std::vector<Vec3> screen =
            ConvexOutline(r, n, Vec3(sx, sy, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), radius, radius * r.Uniform(0.2, 1));
        for (const Vec3& v : screen) {
            // Some vertices on a sample point (the fill rule alone decides there).
            const double x = r.Chance(0.3) ? std::floor(v.x) + 0.5 : v.x,
                         y = r.Chance(0.3) ? std::floor(v.y) + 0.5 : v.y;
            p.push_back(Unproject(cam, x, y, z));
        }
    } else {  // a strip of quads sharing edges
        const int quads = std::max(1, std::min(room / 2, 3));
        p = StripPoints(r, quads);
        for (int k = 0; k < quads; ++k) {
            const auto a = std::uint32_t(2 * k);
            faces.push_back({a, a + 2, a + 3, a + 1});
        }
        return;
    }
    std::vector<std::uint32_t> face;
    for (std::size_t k = 0; k < p.size(); ++k) face.push_back(std::uint32_t(k));
    if (r.Chance(0.5)) std::reverse(face.begin(), face.end());  // the other side faces the camera
    faces.push_back(face);
}

bool IsValidScene(const Scene& scene) {
    try {
        ParseScene(SceneToJson(scene), ".");
        return true;
    } catch (const InputError&) {
        return false;
    }
}

}  // namespace slr::fuzzgen
