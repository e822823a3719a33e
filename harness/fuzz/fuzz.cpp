// SPDX-License-Identifier: MIT
// Differential fuzzing of the SIMD renderer against the reference, with reduction.
#include "harness/fuzz/fuzz.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>
#include <tuple>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "core/geometry.h"
#include "harness/errors.h"
#include "harness/gl/gl_raster.h"
#include "harness/io/scene_io.h"
#include "harness/report/summary_file.h"
#include "oracle/error_budget.h"
#include "oracle/polygon_check.h"
#include "oracle/shared_stage_check.h"
#include "reference/renderer.h"
#include "reference/scanline.h"
#include "reference/shadows.h"
#include "simd/renderer.h"
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

namespace slr {
namespace {

std::uint64_t SplitMix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

class Random {
public:
    explicit Random(std::uint64_t seed) : rng_(seed) {}
    double Uniform(double lo = 0, double hi = 1) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
    int Int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
    bool Chance(double p) { return Uniform() < p; }
    Vec3 InBox(double r) { return {Uniform(-r, r), Uniform(-r, r), Uniform(-r, r)}; }
    Vec3 Unit() {
        for (;;) {
            const Vec3 v = InBox(1);
            const double l = glm::length(v);
            if (l > 0.1 && l <= 1) return v / l;
        }
    }
    // Log-uniform in [lo, hi], with a third of the draws at either extreme.
    double Exponent(double lo, double hi) {
        const double k = Uniform();
        if (k < 0.17) return lo;
        if (k < 0.34) return hi;
        return std::exp(Uniform(std::log(lo), std::log(hi)));
    }

private:
    std::mt19937_64 rng_;
};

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

bool IsValid(const Scene& scene) {
    try {
        ParseScene(SceneToJson(scene), ".");
        return true;
    } catch (const InputError&) {
        return false;
    }
}

}  // namespace

Scene GenerateFuzzCase(std::uint64_t seed, std::uint64_t index, int maxTriangles) {
    for (std::uint64_t attempt = 0;; ++attempt) {
        Random r(SplitMix(SplitMix(seed) ^ SplitMix(index * 1000003 + attempt)));
        Scene s;
        // Tiles of 8 to 64 px (24 and 40: no power of two, no multiple of the widest batch), so
        // that most frames have many tiles, and the default 128; images mostly 64 px, some
        // smaller, some larger.
        s.render.tileSize = std::array{8, 16, 24, 32, 40, 64, 128}[std::size_t(r.Int(0, 6))];
        const double size = r.Uniform();
        s.width = size < 0.7 ? 64 : size < 0.85 ? r.Int(8, 64) : r.Int(65, 160);
        s.height = size < 0.7 ? 64 : size < 0.85 ? r.Int(8, 64) : r.Int(65, 160);
        s.background = {r.Uniform(0, 0.1), r.Uniform(0, 0.1), r.Uniform(0, 0.1)};
        Camera& c = s.camera;
        c.projection = r.Chance(0.6) ? Projection::kPerspective : Projection::kOrthographic;
        c.eye = r.Unit() * r.Uniform(2.5, 6);
        c.target = r.InBox(0.3);
        c.up = std::abs(glm::normalize(c.target - c.eye).y) > 0.95 ? Vec3(0, 0, 1) : Vec3(0, 1, 0);
        c.fovYDeg = r.Uniform(20, 80);
        c.height = r.Uniform(1, 4);
        c.nearPlane = r.Chance(0.3) ? r.Uniform(1.5, 3) : r.Uniform(0.1, 1);  // sometimes through the scene
        c.farPlane = r.Uniform(15, 60);
        s.ambient = {r.Uniform(0, 0.3), r.Uniform(0, 0.3), r.Uniform(0, 0.3)};

        const int numMaterials = r.Int(1, 3);
        for (int m = 0; m < numMaterials; ++m) {
            Material mat;
            mat.name = "m" + std::to_string(m);
            mat.ka = {r.Uniform(), r.Uniform(), r.Uniform()};
            mat.kd = {r.Uniform(), r.Uniform(), r.Uniform()};
            const double k = r.Chance(0.2) ? 0.0 : r.Uniform();
            mat.ks = r.Chance(0.15) ? Vec3(r.Uniform(), r.Uniform(), r.Uniform()) : Vec3(k);
            mat.n = r.Exponent(1, 2000);
            // Integer exponents (the kernel's binary exponentiation) as often as others (exp2/log2).
            if (r.Chance(0.5)) mat.n = std::round(mat.n);
            s.materials.push_back(mat);
        }

        const CameraTransform cam = MakeCameraTransform(c, s.width, s.height);
        const int budget = r.Int(1, maxTriangles);
        int used = 0;
        while (used < budget) {
            const int material = r.Int(0, numMaterials - 1);
            std::vector<Vec3> p;
            std::vector<std::array<std::uint32_t, 3>> idx;
            const int kind = r.Int(0, 10);
            const int room = budget - used;
            if (kind >= 9) {  // polygons
                std::vector<std::vector<std::uint32_t>> faces;
                PolygonFaces(r, cam, s, room, p, faces);
                Object o = TrianglesOf(std::move(p), {}, r, material);
                SetMeshFaces(o.mesh, faces);
                used += int(o.mesh.indices.size());
                s.objects.push_back(std::move(o));
                if (r.Chance(0.25)) PlaceWithTransform(r, s.objects.back());
                continue;
            }
            if (kind == 0) {  // a triangle in the scene box
                p = {r.InBox(1.5), r.InBox(1.5), r.InBox(1.5)};
                idx = {{0, 1, 2}};
            } else if (kind == 1 && room >= 2) {  // a fan: shared edges around a centre
                const int n = std::min(room, r.Int(2, 6));
                const Vec3 centre = r.InBox(1), axis = r.Unit();
                const Vec3 t1 = glm::normalize(glm::cross(axis, r.Unit())), t2 = glm::cross(axis, t1);
                p.push_back(centre);
                const double radius = r.Uniform(0.2, 1.5);
                for (int k = 0; k <= n; ++k) {
                    const double a = 2 * std::acos(-1.0) * k / (n + 1);
                    p.push_back(centre + radius * (std::cos(a) * t1 + std::sin(a) * t2) + 0.1 * r.InBox(1));
                }
                for (int k = 0; k < n; ++k) idx.push_back({0, std::uint32_t(k + 1), std::uint32_t(k + 2)});
            } else if (kind == 2) {  // vertices at hard screen positions (sample points, grid)
                std::array<double, 3> sx, sy;
                for (int k = 0; k < 3; ++k) {
                    sx[std::size_t(k)] = HardScreenCoordinate(r, s.width, s.render.tileSize);
                    sy[std::size_t(k)] = HardScreenCoordinate(r, s.height, s.render.tileSize);
                }
                // Often a horizontal or vertical edge through a row or column of samples, where
                // the top-left rule alone decides (a top or bottom, left or right edge).
                if (r.Chance(0.4)) {
                    auto& along = r.Chance(0.5) ? sy : sx;
                    along[0] = along[1] = r.Int(-1, (&along == &sy ? s.height : s.width)) + 0.5;
                }
                for (int k = 0; k < 3; ++k)
                    p.push_back(Unproject(cam, sx[std::size_t(k)], sy[std::size_t(k)], r.Uniform(-0.9, 0.99)));
                idx = {{0, 1, 2}};
            } else if (kind == 3) {  // a sliver
                const Vec3 a = r.InBox(1.5), b = r.InBox(1.5);
                p = {a, b, 0.5 * (a + b) + r.Uniform(1e-4, 1e-2) * r.Unit()};
                idx = {{0, 1, 2}};
            } else if (kind == 4 && r.Chance(0.3)) {  // reaching the guard band: just inside or outside it
                const double band = GuardBandNdc(cam) * 0.5 * std::max(s.width, s.height);  // in pixels
                for (int k = 0; k < 3; ++k) {
                    double sx = r.Uniform(0, s.width), sy = r.Uniform(0, s.height);
                    if (k < 2) {  // two corners off to one side, 0.9 to 1.1 bands from the centre
                        double& along = r.Chance(0.5) ? sx : sy;
                        along = (&along == &sx ? 0.5 * s.width : 0.5 * s.height) +
                                (r.Chance(0.5) ? 1 : -1) * band * r.Uniform(0.9, 1.1);
                    }
                    p.push_back(Unproject(cam, sx, sy, r.Uniform(-0.9, 0.99)));
                }
                idx = {{0, 1, 2}};
            } else if (kind == 4 && r.Chance(0.3)) {
                // A diagonal edge from a sample on screen to a corner 2^18.55-2^18.95 pixels
                // away, through a sample on every row: exact integer quotients at every row, with
                // corners beyond the 2^24 subpixels where TileSpansKernel's double division is
                // exact (products above 2^53) but within the guard band. A kernel that took them
                // would floor some rows' bounds wrongly (tile_spans_exact_range_wide).
                const double bx = r.Int(0, s.width - 1) + 0.5, by = r.Int(0, s.height - 1) + 0.5;
                const double u = r.Chance(0.5) ? 1 : -1, v = r.Chance(0.5) ? 1 : -1;
                const double t = std::round(std::exp2(r.Uniform(18.55, 18.95)));
                p = {Unproject(cam, bx, by, r.Uniform(-0.9, 0.99)),
                     Unproject(cam, bx + t * u, by + t * v, r.Uniform(-0.9, 0.99)),
                     Unproject(cam, HardScreenCoordinate(r, s.width, s.render.tileSize),
                               HardScreenCoordinate(r, s.height, s.render.tileSize), r.Uniform(-0.9, 0.99))};
                idx = {{0, 1, 2}};
            } else if (kind == 4) {  // huge: far off screen, across the near plane
                p = {r.InBox(500), r.InBox(500), r.InBox(1)};
                idx = {{0, 1, 2}};
            } else if (kind == 5) {  // tiny: about a pixel or less
                const Vec3 a = r.InBox(1);
                p = {a, a + 0.01 * r.InBox(1), a + 0.01 * r.InBox(1)};
                idx = {{0, 1, 2}};
            } else if (kind == 6 && room >= 2) {  // coincident or coplanar overlap: depth ties
                const Vec3 a = r.InBox(1.2), b = r.InBox(1.2), cc = r.InBox(1.2);
                p = {a, b, cc, a, b, r.Chance(0.5) ? cc : (a + b + cc) / 3.0 + 0.5 * (cc - a)};
                idx = {{0, 1, 2}, {3, 4, 5}};
            } else if (kind == 8 && room >= 4) {  // a closed mesh (shadow volumes' silhouettes and caps)
                ClosedMesh(r, room, p, idx);
            } else {  // a small grid strip (shared edges, both diagonals)
                const int n = std::max(1, std::min(room / 2, 3));
                p = StripPoints(r, n);
                for (int k = 0; k < n; ++k) {
                    const auto a = std::uint32_t(2 * k), b = a + 1, cc = a + 2, d = a + 3;
                    idx.push_back({a, cc, b});
                    idx.push_back({b, cc, d});
                }
            }
            used += int(idx.size());
            s.objects.push_back(TrianglesOf(std::move(p), std::move(idx), r, material));
            if (r.Chance(0.25)) PlaceWithTransform(r, s.objects.back());
        }

        // Lights, sometimes grazing the first triangle's plane.
        const WorldGeometry world = BuildWorldGeometry(s);
        const Vec3 face = world.triangles.empty() ? Vec3(0, 0, 1) : world.triangles[0].faceNormal;
        const int numLights = r.Int(1, 3);
        for (int l = 0; l < numLights; ++l) {
            Light light;
            light.intensity = Vec3(r.Chance(0.15) ? 20.0 : 1.0) * Vec3(r.Uniform(), r.Uniform(), r.Uniform());
            const double kind = r.Uniform();
            if (kind < 0.3) {
                light.type = LightType::kDirectional;
                Vec3 d = r.Unit();
                if (r.Chance(0.3)) d = glm::normalize(glm::cross(face, r.Unit()) + 1e-4 * r.Uniform(-1, 1) * face);
                light.direction = d;
            } else if (kind < 0.85) {
                light.position = r.Unit() * r.Uniform(1, 5);
                if (r.Chance(0.5)) light.attenuation = r.Uniform(0.1, 3);
            } else {
                light.type = LightType::kArea;
                light.center = r.Unit() * r.Uniform(2, 5);
                light.u = 0.5 * r.Unit();
                light.v = 0.5 * r.Unit();
                light.samplesU = r.Int(1, 3);
                light.samplesV = r.Int(1, 3);
                if (r.Chance(0.3)) light.attenuation = r.Uniform(0.5, 3);
            }
            s.lights.push_back(light);
        }

        RenderSettings& rs = s.render;
        rs.shading = std::array{Shading::kFlat, Shading::kGouraud, Shading::kPhong}[std::size_t(r.Int(0, 2))];
        rs.interpolation = r.Chance(0.5) ? Interpolation::kPerspective : Interpolation::kScreen;
        rs.specular = r.Chance(0.5) ? SpecularModel::kPhong : SpecularModel::kBlinn;
        rs.twoSided = r.Chance(0.75);
        rs.cull = r.Chance(0.2) ? Cull::kBack : Cull::kNone;
        rs.polygons = r.Chance(0.85) ? PolygonMode::kScan : PolygonMode::kTriangulate;

        // Shadows (under Gouraud too: each light's term apart), on a receiver quad under the scene and
        // among the triangles themselves.
        if (r.Chance(0.4)) {
            ShadowSettings& sh = rs.shadows;
            sh.method = std::array{ShadowMethod::kProjected, ShadowMethod::kMap,
                                   ShadowMethod::kVolume}[std::size_t(r.Int(0, 2))];
            if (sh.method == ShadowMethod::kMap) {
                sh.mapSize = std::array{8, 32, 64, 256}[std::size_t(r.Int(0, 3))];
                sh.bias = r.Chance(0.2) ? 0.0 : r.Exponent(1e-4, 0.2);
                sh.pcf = r.Chance(0.6) ? 0 : r.Int(1, 2);
                if (r.Chance(0.5)) sh.slopeBias = r.Chance(0.4) ? 0.0 : r.Exponent(0.1, 4);
            }
            if (sh.method == ShadowMethod::kProjected || r.Chance(0.6)) {
                const Vec3 n = r.Chance(0.5) ? Vec3(0, 1, 0) : r.Unit();
                const Vec3 t1 = glm::normalize(glm::cross(n, r.Unit())), t2 = glm::cross(n, t1);
                const Vec3 o = -r.Uniform(0.5, 2) * n + 0.3 * r.InBox(1);
                const double e = r.Uniform(1.5, 4);
                Object quad =
                    TrianglesOf({o - e * t1 - e * t2, o + e * t1 - e * t2, o + e * t1 + e * t2, o - e * t1 + e * t2},
                                {{0, 1, 2}, {0, 2, 3}}, r, r.Int(0, numMaterials - 1));
                quad.normals = NormalMode::kFace;
                quad.mesh.normals.clear();
                quad.receiver = true;
                s.objects.push_back(std::move(quad));
            }
            // The camera inside a shadow volume: a closed tetrahedron between a light and the
            // eye (z-pass counting is wrong there; z-fail and the caps must get it right).
            const auto light = std::find_if(s.lights.begin(), s.lights.end(),
                                            [](const Light& l) { return l.type != LightType::kDirectional; });
            if (sh.method == ShadowMethod::kVolume && light != s.lights.end() && r.Chance(0.35)) {
                const Vec3 from = light->type == LightType::kArea ? light->center : light->position;
                std::vector<Vec3> p;
                std::vector<std::array<std::uint32_t, 3>> idx;
                ClosedMesh(r, 4, p, idx);
                const Vec3 at = from + r.Uniform(0.3, 0.7) * (c.eye - from);
                const double extent = r.Uniform(0.05, 0.3) * glm::length(c.eye - from);
                Vec3 mean(0);
                for (const Vec3& v : p) mean += v / double(p.size());
                for (Vec3& v : p) v = at + extent * (v - mean);
                s.objects.push_back(TrianglesOf(std::move(p), std::move(idx), r, r.Int(0, numMaterials - 1)));
            } else if (sh.method == ShadowMethod::kVolume && light != s.lights.end() &&
                       light->type == LightType::kPoint && r.Chance(0.2)) {
                // The light inside a closed mesh: no silhouette, every triangle its own volume
                // (the winding number decides which case it is).
                std::vector<Vec3> p;
                std::vector<std::array<std::uint32_t, 3>> idx;
                ClosedMesh(r, r.Int(4, 8), p, idx);
                Vec3 mean(0);
                for (const Vec3& v : p) mean += v / double(p.size());
                const double extent = r.Uniform(0.1, 0.6);
                for (Vec3& v : p) v = light->position + extent * (v - mean);
                s.objects.push_back(TrianglesOf(std::move(p), std::move(idx), r, r.Int(0, numMaterials - 1)));
            }
        }
        // Two-sided by facing (the default) or per sample (POV-Ray's rule): drawn last, so that
        // every earlier draw of a seed's cases stays where it was.
        s.render.twoSidedByNormal = s.render.twoSided && r.Chance(0.5);
        if (IsValid(s)) return s;
    }
}

namespace {

std::string PixelDetail(const simd::Agreement& a) {
    std::ostringstream d;
    d << "pixel (" << a.failX << "," << a.failY << ")";
    if (a.failChannel >= 0) d << " channel " << a.failChannel;
    d << ": simd " << a.failSimd << ", reference " << a.failReference << ", bound " << a.failBound;
    return d.str();
}

// Objects whose normals do not depend on their neighbours within the object (so that
// splitting or reordering them changes no normal).
bool LocalNormals(const Object& o) { return o.normals == NormalMode::kFile || o.normals == NormalMode::kFace; }

// Metamorphic bound for the double-precision reference under a translation of everything by
// t = (0.5, -0.25, 0.75), for scenes whose world coordinates stay within 10 units and whose
// triangles need no clipping (others are skipped and counted: clipping at the near plane lets
// perspective division amplify rounding by the triangle's depth ratio). Positions then move by
// their rounding, < 16 * 2^-53 * (|t| + 10) < 2e-14; a colour's relative sensitivity to position
// is below ~5e4 (n <= 2000 times gradients of 1/r over distances >= 0.1): < 1e-9 relative.
constexpr double kTranslationBound = 1e-9;
constexpr double kTranslationMaxCoordinate = 10;

// Whether the reference's shadow decision at pixel index k is within rounding of flipping for
// some light sample: its segment test within kTranslationShadowReach of an occluder's edge or
// plane. The translation moves points by their rounding, < 2e-14 (above), and moves the
// reference's touching distance kTouchingDistance (|p| + 1) by up to kTouchingDistance |t|
// < 1e-9 (|t| < 0.94): a surface between the two distances is ignored in one scene and not
// in the other. The reach covers the larger distance, 1e-9 (|p| + 1 + |t|) < 1.93e-8 with
// |p| <= sqrt(3) 10, and leaves 1e6 times the points' rounding.
constexpr double kTranslationShadowReach = 2e-8;
static_assert(kTranslationShadowReach >= ref::kTouchingDistance * (17.33 + 1 + 0.94));
bool ShadowAmbiguousAt(const Scene& scene, const ref::RenderOutputs& out, const WorldGeometry& world, std::uint32_t id,
                       std::size_t k) {
    if (!out.shadows || out.samples.empty() || id == kNoTriangle) return false;
    const int i = int(k % std::size_t(scene.width)), j = int(k / std::size_t(scene.width));
    const CameraTransform camera = MakeCameraTransform(scene.camera, scene.width, scene.height);
    const ref::SampleVaryings& s = out.samples[k];
    // The shading normal as ref::ShadeSample makes it (face or interpolated, flipped to the viewer).
    const auto& source = world.triangles[out.triangles[id].source];
    Vec3 normal = out.triangles[id].backFacing && FlipsBackFaces(scene.render) ? -source.faceNormal : source.faceNormal;
    if (scene.render.shading == Shading::kPhong && glm::length(s.normal) > 0) normal = glm::normalize(s.normal);
    if (FlipsPerSample(scene.render) && glm::dot(normal, camera.ViewVector(s.position)) < 0) normal = -normal;
    const ref::ShadowQuery query{s.position,
                                 ref::SurfacePoint(s, scene.render.interpolation, camera, i, j),
                                 normal,
                                 out.triangles[id].source,
                                 source.receiver,
                                 i,
                                 j};
    const std::size_t lights = ExpandLights(scene.lights).size();
    std::vector<double> vis(lights), ambiguity(lights);
    out.shadows->EvaluateWithAmbiguity(query, kTranslationShadowReach, vis.data(), ambiguity.data());
    return std::any_of(ambiguity.begin(), ambiguity.end(), [](double a) { return a > 0; });
}

FuzzFailure MetamorphicCheck(const Scene& scene, const Image& reference, const ref::RenderOutputs& out, int which,
                             FuzzStats* stats) {
    FuzzFailure f;
    f.target = "reference";
    if (which == 0) {
        // A scene split into two objects renders identically (same triangles, same order).
        Scene split = scene;
        split.objects.clear();
        bool didSplit = false;
        for (const Object& o : scene.objects) {
            const auto faces = MeshFaces(o.mesh);  // (a polygon stays whole)
            if (!didSplit && LocalNormals(o) && faces.size() >= 2 && o.transform == Mat4(1.0)) {
                Object a = o, b = o;
                const std::size_t half = faces.size() / 2;
                SetMeshFaces(a.mesh, {faces.begin(), faces.begin() + std::ptrdiff_t(half)});
                SetMeshFaces(b.mesh, {faces.begin() + std::ptrdiff_t(half), faces.end()});
                split.objects.push_back(a);
                split.objects.push_back(b);
                didSplit = true;
            } else {
                split.objects.push_back(o);
            }
        }
        if (!didSplit) return f;
        const Image img = ref::Render(split);
        for (std::size_t i = 0; i < img.rgb.size(); ++i)
            if (img.rgb[i] != reference.rgb[i] || img.triangle[i / 3] != reference.triangle[i / 3]) {
                f.kind = "split objects render differently";
                f.detail = "pixel index " + std::to_string(i / 3);
                return f;
            }
    } else if (which == 1) {
        // Reversing the triangle order changes nothing but the winners of depth ties.
        Scene reversed = scene;
        std::reverse(reversed.objects.begin(), reversed.objects.end());
        for (Object& o : reversed.objects)
            if (LocalNormals(o)) {
                auto faces = MeshFaces(o.mesh);
                std::reverse(faces.begin(), faces.end());
                SetMeshFaces(o.mesh, faces);
            }
        ref::RenderOutputs rout;
        const Image img = ref::Render(reversed, &rout);
        for (int j = 0; j < scene.height; ++j)
            for (int i = 0; i < scene.width; ++i) {
                const std::size_t k = reference.Index(i, j);
                const bool c1 = reference.triangle[k] != kNoTriangle, c2 = img.triangle[k] != kNoTriangle;
                if (c1 != c2) {
                    f.kind = "reordered triangles change coverage";
                    f.detail = "pixel (" + std::to_string(i) + "," + std::to_string(j) + ")";
                    return f;
                }
                if (!c1) continue;
                const double d1 = reference.depth[k], d2 = img.depth[k];
                if (std::abs(d1 - d2) > 1e-9 * d1 || glm::length(reference.Colour(i, j) - img.Colour(i, j)) > 1e-9) {
                    // A tie: the two winners' exact window depths at the sample coincide.
                    const double z1 = ref::ScanlineWalker(out.triangles[reference.triangle[k]], Interpolation::kScreen,
                                                          scene.width, scene.height)
                                          .DirectValue(kInterpZWin, i, j);
                    const double z2 = ref::ScanlineWalker(rout.triangles[img.triangle[k]], Interpolation::kScreen,
                                                          scene.width, scene.height)
                                          .DirectValue(kInterpZWin, i, j);
                    if (std::abs(z1 - z2) <= 1e-12) {
                        if (stats) ++stats->metamorphicAmbiguous;
                        continue;
                    }
                    f.kind = "reordered triangles change a non-tied pixel";
                    f.detail = "pixel (" + std::to_string(i) + "," + std::to_string(j) + ")";
                    return f;
                }
            }
    } else {
        // Moving the camera, the lights and the scene together changes only rounding.
        const WorldGeometry world = BuildWorldGeometry(scene);
        // Shadow maps store float depths, whose rounding a translation changes: a lookup at
        // its threshold may flip (the map comparison checks them against float reach instead).
        bool applies = out.stats.vertex.clippedNear == 0 && out.stats.vertex.clippedGuard == 0 &&
                       scene.render.shadows.method != ShadowMethod::kMap;
        for (const Vec3& p : world.positions)
            applies &= std::abs(p.x) <= kTranslationMaxCoordinate && std::abs(p.y) <= kTranslationMaxCoordinate &&
                       std::abs(p.z) <= kTranslationMaxCoordinate;
        if (!applies) {
            if (stats) ++stats->metamorphicSkipped;
            return f;
        }
        const Vec3 t(0.5, -0.25, 0.75);
        Scene moved = scene;
        moved.camera.eye += t;
        moved.camera.target += t;
        for (Light& l : moved.lights) l.position += t, l.center += t;
        for (Object& o : moved.objects) o.transform = glm::translate(Mat4(1.0), t) * o.transform;
        ref::RenderOutputs mout;
        const Image img = ref::Render(moved, &mout);
        // Coverage follows the snapped vertices: the translation moves a projection by rounding
        // alone, so a vertex may snap one grid step the other way (then the case is skipped,
        // counted) but never further; a triangle at a decision's edge (degenerate, culled, off
        // screen within rounding) may come or go (skipped, counted).
        bool sameSnap = mout.triangles.size() == out.triangles.size();
        // A triangle seen edge-on may face the other way after the translation, its corners
        // then in the other order: only where a grid step of each vertex (the most rounding
        // moves one) can take its snapped area through 0.
        for (std::size_t i = 0; sameSnap && i < out.triangles.size(); ++i) {
            if (out.triangles[i].backFacing == mout.triangles[i].backFacing) continue;
            const auto& v = out.triangles[i].v;
            const std::int64_t area2 = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (v[1].y - v[0].y);
            std::int64_t reach = 0;  // |d area2| for one grid step of every vertex
            for (int k = 0; k < 3; ++k)
                reach += std::abs(v[(k + 1) % 3].x - v[(k + 2) % 3].x) + std::abs(v[(k + 1) % 3].y - v[(k + 2) % 3].y);
            if (std::abs(area2) > reach) {
                f.kind = "translated scene projects elsewhere";
                f.detail = "screen triangle " + std::to_string(i) + " faces the other way";
                return f;
            }
            sameSnap = false;
        }
        for (std::size_t i = 0; sameSnap && i < out.triangles.size(); ++i)
            for (int k = 0; k < 3; ++k) {
                const std::int64_t dx = out.triangles[i].v[k].x - mout.triangles[i].v[k].x,
                                   dy = out.triangles[i].v[k].y - mout.triangles[i].v[k].y;
                if (std::abs(dx) > 1 || std::abs(dy) > 1) {
                    f.kind = "translated scene projects elsewhere";
                    f.detail = "screen triangle " + std::to_string(i) + " vertex " + std::to_string(k) + " moved by (" +
                               std::to_string(dx) + ", " + std::to_string(dy) + ")/256 px";
                    return f;
                }
                sameSnap &= dx == 0 && dy == 0;
            }
        if (!sameSnap) {
            if (stats) ++stats->metamorphicAmbiguous;
            return f;
        }
        for (std::size_t k = 0; k < img.triangle.size(); ++k) {
            if (img.triangle[k] != reference.triangle[k]) {
                // Same snapped triangles: only a depth tie can change the winner.
                if (stats) ++stats->metamorphicAmbiguous;
                continue;
            }
            for (int c = 0; c < 3; ++c)
                if (std::abs(img.rgb[3 * k + c] - reference.rgb[3 * k + c]) >
                    kTranslationBound * std::max(1.0, std::abs(reference.rgb[3 * k + c]))) {
                    // A shadow decision within rounding of flipping (an occluder's edge or plane
                    // through the point, e.g. a coincident triangle's) may flip: counted.
                    if (ShadowAmbiguousAt(scene, out, world, reference.triangle[k], k)) {
                        if (stats) ++stats->metamorphicAmbiguous;
                        break;
                    }
                    f.kind = "translated scene differs beyond rounding";
                    f.detail = "pixel index " + std::to_string(k) + " channel " + std::to_string(c);
                    return f;
                }
        }
    }
    return f;
}

}  // namespace

namespace {

// Bitwise equality: NaN is equal to itself, -0 differs from +0 (frames drawn the same way are the
// same bits).
template <class T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// The first pixel whose colour or depth is NaN or infinite; -1 if none.
std::ptrdiff_t FirstNonFinite(const Image& img) {
    for (std::size_t p = 0; p < img.triangle.size(); ++p) {
        if (img.triangle[p] == kNoTriangle) continue;
        if (!std::isfinite(img.depth[p])) return std::ptrdiff_t(p);
        for (std::size_t c = 0; c < 3; ++c)
            if (!std::isfinite(img.rgb[3 * p + c])) return std::ptrdiff_t(p);
    }
    return -1;
}

std::string PixelName(const Scene& scene, std::size_t p) {
    return "pixel (" + std::to_string(p % std::size_t(scene.width)) + "," +
           std::to_string(p / std::size_t(scene.width)) + ")";
}

// The display frame's rule (simd/span_kernel_impl.h, ResolveKernel): clamp to [0, 1] in float
// (NaN to 0), times 255, plus 0.5, truncated.
int Quantise(double v) {
    const float f = float(v);
    const float clamped = f > 1.0f ? 1.0f : (f > 0.0f ? f : 0.0f);
    return int(clamped * 255.0f + 0.5f);
}

// The RGBA8 frame is the float frame quantised: colour by Quantise, the background where
// nothing was drawn, coverage and depth as in the float frame.
FuzzFailure CheckDisplayFrame(const Scene& scene, const Image& exact, const Image& display, const char* target) {
    for (std::size_t p = 0; p < exact.triangle.size(); ++p) {
        const bool covered = exact.triangle[p] != kNoTriangle;
        if ((display.triangle[p] != kNoTriangle) != covered)
            return {"RGBA8 frame's coverage differs from the float frame's", target, PixelName(scene, p)};
        if (covered && std::memcmp(&display.depth[p], &exact.depth[p], sizeof(double)) != 0)
            return {"RGBA8 frame's depth differs from the float frame's", target,
                    PixelName(scene, p) + ": " + std::to_string(display.depth[p]) + " vs " +
                        std::to_string(exact.depth[p])};
        for (std::size_t c = 0; c < 3; ++c) {
            const int expected = Quantise(covered ? exact.rgb[3 * p + c] : scene.background[c]);
            const long got = std::lround(display.rgb[3 * p + c] * 255.0);
            if (got != expected)
                return {"RGBA8 frame is not the float frame quantised", target,
                        PixelName(scene, p) + " channel " + std::to_string(c) + ": " + std::to_string(got) +
                            ", float " + std::to_string(exact.rgb[3 * p + c]) + " quantises to " +
                            std::to_string(expected)};
        }
    }
    return {};
}

// The depth-test outcomes the reference's exact depths left open (a.depthAmbiguousPixels),
// decided by the renderer's own float depths: the nearest candidate wins, and of equal ones the
// first drawn (the kernel's test is strictly less, in submission order); against the cleared
// depth 1, strictly less too.
FuzzFailure CheckDepthOutcomes(const Scene& scene, const simd::Renderer& renderer, const Image& img,
                               const simd::Agreement& a, const char* target, FuzzStats* stats) {
    for (std::size_t p : a.depthAmbiguousPixels) {
        const int i = int(p % std::size_t(scene.width)), j = int(p / std::size_t(scene.width));
        const auto candidates = renderer.DepthCandidates(i, j);
        std::uint32_t expected = kNoTriangle;
        float nearest = 1.0f;
        bool tie = false;
        for (const auto& c : candidates) {
            if (c.z < nearest) {
                nearest = c.z, expected = c.triangle, tie = false;
            } else if (c.z == nearest && expected != kNoTriangle) {
                tie = true;
            }
        }
        if (stats) ++stats->depthDecidedByKernel, stats->depthKernelTies += tie;
        if (img.triangle[p] != expected) {
            std::ostringstream d;
            d << PixelName(scene, p) << ": drawn " << (img.triangle[p] == kNoTriangle ? -1 : int(img.triangle[p]))
              << ", the kernel's depths there choose " << (expected == kNoTriangle ? -1 : int(expected)) << " (";
            for (const auto& c : candidates) d << " triangle " << c.triangle << " z " << c.z;
            d << " )";
            return {tie ? "depth tie not won by the earlier triangle" : "depth test not won by the nearer kernel depth",
                    target, d.str()};
        }
    }
    return {};
}

// Shadow volumes: at the samples whose shadow decision the reference left open
// (a.shadowAmbiguousPixels), the frame's colour is the reference's shaded with the
// visibilities the renderer's own volumes give under the stencil rule
// (Renderer::VolumeVisibility, from its own float depths), within the budget without any
// shadow allowance. A decision its volumes do not make (a depth compare loosened by an ulp, a
// count's sign) fails here, where the budget's allowance of either decision passes it.
FuzzFailure CheckStencilDecisions(const Scene& scene, const simd::Renderer& renderer, const Image& img,
                                  const Image& reference, const ref::RenderOutputs& out,
                                  const simd::ErrorBudget& budget, const simd::Agreement& a, const char* target,
                                  FuzzStats* stats) {
    if (scene.render.shadows.method != ShadowMethod::kVolume || a.shadowAmbiguousPixels.empty()) return {};
    // ExpandLights' order from the kernel's (the directional samples first, each kind in order).
    const std::vector<LightSample> samples = ExpandLights(scene.lights);
    std::vector<std::size_t> kernelIndex(samples.size());
    std::size_t next = 0;
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t l = 0; l < samples.size(); ++l)
            if (samples[l].directional == (pass == 0)) kernelIndex[l] = next++;
    for (std::size_t p : a.shadowAmbiguousPixels) {
        if (img.triangle[p] != reference.triangle[p]) continue;  // (another surface: the depth oracle's)
        const int i = int(p % std::size_t(scene.width)), j = int(p / std::size_t(scene.width));
        const std::vector<float> decided = renderer.VolumeVisibility(i, j);
        if (decided.size() != samples.size()) return {};
        std::vector<double> vis(samples.size());
        for (std::size_t l = 0; l < samples.size(); ++l) vis[l] = decided[kernelIndex[l]];
        Vec3 expected(0);
        const simd::SampleBudget b = budget.Colour(reference.triangle[p], out.samples[p], i, j, &vis, &expected);
        if (stats) ++stats->stencilDecided;
        for (int c = 0; c < 3; ++c) {
            const double got = img.rgb[3 * p + std::size_t(c)];
            if (!(std::abs(got - expected[c]) <= b.colour[c])) {
                std::ostringstream d;
                d << PixelName(scene, p) << " channel " << c << ": simd " << got << ", the reference under the "
                  << "stencil's decisions (visibility";
                for (double v : vis) d << " " << v;
                d << ") " << expected[c] << " within " << b.colour[c];
                return {"shadow decision its own volumes do not make", target, d.str()};
            }
        }
    }
    return {};
}

// An object every edge of which (by position: seams count as shared) is shared by two faces.
bool HasClosedMesh(const Scene& scene) {
    for (const Object& o : scene.objects) {
        std::map<std::array<double, 6>, int> edges;
        for (const auto& t : o.mesh.indices)
            for (int k = 0; k < 3; ++k) {
                Vec3 a = o.mesh.positions[t[std::size_t(k)]], b = o.mesh.positions[t[std::size_t((k + 1) % 3)]];
                if (std::tie(b.x, b.y, b.z) < std::tie(a.x, a.y, a.z)) std::swap(a, b);
                ++edges[{a.x, a.y, a.z, b.x, b.y, b.z}];
            }
        if (!edges.empty() && std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second == 2; }))
            return true;
    }
    return false;
}

// The front-end oracle: the frame's triangles and set-up as the vectorised front end made them
// against the shared scalar stage's, bit for bit.
FuzzFailure CheckFrontEnd(const simd::Renderer& renderer, const char* target, FuzzStats* stats) {
    std::size_t compared = 0;
    if (const std::string d = renderer.CompareFrontEndWithScalar(&compared); !d.empty())
        return {"vectorised front end differs from the shared scalar stage", target, d};
    if (stats) stats->frontEndTriangles += compared;
    return {};
}

}  // namespace

void (*gOnTarget)(const char* target) = nullptr;

namespace {
std::atomic<bool> gGlOracle{false};
}  // namespace

void UseGlOracle(bool on) {
    if (on) {
        std::string why;
        if (!GlRasterizer::Get(&why)) throw InputError("--gl: " + why);
    }
    gGlOracle = on;
}

bool GlOracleInUse() { return gGlOracle; }

FuzzFailure CheckCase(const Scene& scene, const std::vector<simd::Target>& targets, const SimdFaults& faults,
                      Metamorphic metamorphic, FuzzStats* stats) {
    ref::RenderOutputs out;
    out.wantSamples = true;
    const Image reference = ref::Render(scene, &out);
    if (stats && scene.render.shadows.method != ShadowMethod::kNone) {
        const ShadowMethod m = scene.render.shadows.method;
        ++stats->shadowCases[m == ShadowMethod::kProjected ? "projected" : m == ShadowMethod::kMap ? "map" : "volume"];
        if (GouraudLightTerms(scene.render)) ++stats->shadowCases[kGouraudShadowCases];
    }
    if (stats && HasClosedMesh(scene)) ++stats->closedMeshCases;
    // The shared stage first: every later oracle takes its triangles as given.
    const SharedStageResult shared = CheckSharedStage(scene, out.triangles, &out.stats.vertex);
    if (stats) {
        stats->sharedStageVertices += shared.verticesChecked;
        stats->sharedStageTriangles += shared.trianglesChecked;
        stats->sharedStageAmbiguous += shared.ambiguous;
        stats->sharedStageExactCounts += shared.countsExact;
        stats->sharedStageNormals += shared.normalsChecked;
        stats->sharedStageAmbiguous += shared.ambiguousNormals;
    }
    if (!shared.failure.empty())
        return {"shared vertex stage differs from the independent projection", "reference", shared.failure};
    // Scanned polygons: the shared rows against the direct evaluation, and coverage: the fan's.
    if (!out.polygons.empty()) {
        const PolygonCheckResult polygons = CheckScannedPolygons(scene, out);
        if (stats) {
            auto& c = stats->polygons;
            const PolygonStats& ps = out.stats.polygons;
            ++c["cases"];
            c["scanned"] += ps.scanned, c["fanned_clipped"] += ps.clipped, c["fanned_not_convex"] += ps.notConvex;
            c["fanned_degenerate"] += ps.degenerate, c["culled"] += ps.culled;
            c["rows_checked"] += polygons.rows;
        }
        if (!polygons.failure.empty())
            return {"scanned polygon rows differ from the direct evaluation", "reference", polygons.failure};
        if (out.stats.polygons.scanned > 0) {
            const Image fan = ref::Render(Triangulated(scene));
            if (!SameBits(fan.triangle, reference.triangle)) {
                std::size_t p = 0;
                while (fan.triangle[p] == reference.triangle[p]) ++p;
                return {"scanned polygons cover other samples than their fans", "reference", PixelName(scene, p)};
            }
            if (stats) ++stats->polygons["fan_coverage_frames"];
        }
    }
    // A conformant rasterizer's coverage: what both renderers share (the fill rule, the sample
    // rows and positions, the snapped vertices) against llvmpipe's.
    if (gGlOracle) {
        std::string why;
        GlRasterizer* gl = GlRasterizer::Get(&why);
        const GlComparison g =
            gl ? gl->Compare(out.triangles, reference, GlColoursOf(scene, out.stats.polygons.scanned)) : GlComparison{};
        if (!g.ran) return {"GL leg could not draw the case", "llvmpipe", gl ? g.skipped : why};
        if (stats) {
            ++stats->gl["cases"];
            stats->gl["samples"] += g.samplesCompared, stats->gl["ties"] += g.ties;
            stats->gl["excluded_samples"] += g.excludedSamples;
            stats->gl["colour_samples"] += g.colourCompared;
        }
        if (g.Differing() > 0)
            return {"GL coverage differs", "llvmpipe",
                    std::to_string(g.Differing()) + " samples (" + std::to_string(g.coverageDiffers) + " coverage, " +
                        std::to_string(g.winnerDiffers) + " winner, " + std::to_string(g.depthDiffers) +
                        " depth); first " + g.firstDifference};
    }
    // Shared by the targets: the bounds, and the SIMD renderer's shadow geometry.
    simd::BoundsByArithmetic bounds(scene, out.triangles, out.shadows);
    const auto shadowGeometry = simd::BuildShadowGeometry(scene);
    Image first;  // the first target's one-thread frame
    for (simd::Target t : targets) {
        const char* name = simd::Info(t).name;
        if (gOnTarget) gOnTarget(name);
        simd::Renderer renderer(scene, t, simd::FrameFormat::kFloat, shadowGeometry, faults);
        renderer.GuardRowPadding(true);
        renderer.RenderFrame();
        if (FuzzFailure f = CheckFrontEnd(renderer, name, stats); f.Failed()) return f;
        if (const std::string outside = renderer.PaddingViolation(); !outside.empty())
            return {"kernel wrote outside its spans (row padding)", name, outside};
        const Image img = renderer.ToImage();
        if (stats && t == targets.front() && renderer.tileSize() < std::max(scene.width, scene.height))
            ++stats->multiTileCases;
        if (t == targets.front()) first = img;
        if (const std::ptrdiff_t p = FirstNonFinite(img); p >= 0)
            return {"non-finite colour or depth", name, PixelName(scene, std::size_t(p))};
        const simd::Agreement a = simd::CompareToReference(scene, out.triangles, reference, out.samples, img,
                                                           bounds.For(simd::ArithmeticOf(t)));
        if (stats) {
            stats->covered += a.covered;
            stats->colourAmbiguous += a.colourAmbiguous;
            stats->depthAmbiguous += a.depthAmbiguous;
            stats->shadowAmbiguous += a.shadowAmbiguous;
            stats->shadowFlips += a.shadowFlips;
            stats->lightingFlips += a.lightingFlips;
            stats->mostShadowFlipsInCase = std::max(stats->mostShadowFlipsInCase, a.shadowFlips);
            double& worst = stats->maxErrorOverBound[name];
            worst = std::max(worst, a.maxErrorOverBound);
        }
        if (!a.Passed()) return {a.failKind, name, PixelDetail(a)};
        if (FuzzFailure f = CheckDepthOutcomes(scene, renderer, img, a, name, stats); f.Failed()) return f;
        if (FuzzFailure f = CheckStencilDecisions(scene, renderer, img, reference, out,
                                                  bounds.For(simd::ArithmeticOf(t)).Budget(), a, name, stats);
            f.Failed())
            return f;
        // The display frame of the same scene on the same target.
        simd::Renderer display(scene, t, simd::FrameFormat::kRgba8, shadowGeometry, faults);
        display.RenderFrame();
        if (FuzzFailure f = CheckDisplayFrame(scene, img, display.ToImage(), name); f.Failed()) return f;
        if (stats) ++stats->rgba8Frames;
    }
    // Threads: the first target's frame drawn on two threads, twice (the second frame draws from
    // the renderer's other set of set-up data), is its one-thread frame bit for bit.
    if (!targets.empty()) {
        // One pool for every case: its helper stays awake from case to case (a new thread per
        // case would rarely start before the caller had drawn the frame alone).
        // (One per checking thread: a pool serves one frame at a time.)
        thread_local const auto pool = std::make_shared<simd::WorkerPool>(2);
        pool->RunAvailable([](int) {});  // wakes the helper while the renderer is set up
        simd::Renderer two(scene, targets.front(), simd::FrameFormat::kFloat, shadowGeometry, faults);
        two.UsePool(pool);
        for (int frame = 1; frame <= 2; ++frame) {
            two.RenderFrame();
            if (FuzzFailure f = CheckFrontEnd(two, simd::Info(targets.front()).name, stats); f.Failed()) return f;
            const Image img = two.ToImage();
            if (!SameBits(img.rgb, first.rgb) || !SameBits(img.triangle, first.triangle) ||
                !SameBits(img.depth, first.depth))
                return {"two threads drew another frame than one", simd::Info(targets.front()).name,
                        "frame " + std::to_string(frame) + " of a two-thread renderer"};
        }
        if (stats) ++stats->twoThreadCases, stats->twoThreadHelperCases += two.HelperRuns() > 0;
    }
    for (int which = 0; which < 3; ++which) {
        if (metamorphic != Metamorphic::kAll && int(metamorphic) != which) continue;
        FuzzFailure f = MetamorphicCheck(scene, reference, out, which, stats);
        f.check = metamorphic;
        if (f.Failed()) return f;
    }
    return {};
}

Scene ReduceCase(const Scene& scene, const FuzzFailure& failure, const std::vector<simd::Target>& targets,
                 const SimdFaults& faults, int* stepsOut) {
    return ReduceCaseWhile(
        scene,
        [&](const Scene& candidate) {
            return CheckCase(candidate, targets, faults, failure.check).Signature() == failure.Signature();
        },
        stepsOut);
}

Scene ReduceCaseWhile(const Scene& scene, const std::function<bool(const Scene&)>& fails, int* stepsOut) {
    Scene cur = scene;
    int steps = 0;
    auto stillFails = [&](const Scene& candidate) { return IsValid(candidate) && fails(candidate); };
    auto attempt = [&](const Scene& candidate) {
        if (steps >= 2000 || !stillFails(candidate)) return false;
        cur = candidate;
        ++steps;
        return true;
    };
    for (bool progress = true; progress;) {
        progress = false;
        for (std::size_t o = 0; cur.objects.size() > 1 && o < cur.objects.size(); ++o) {
            Scene c = cur;
            c.objects.erase(c.objects.begin() + std::ptrdiff_t(o));
            if (attempt(c)) progress = true, --o;
        }
        for (std::size_t l = 0; cur.lights.size() > 1 && l < cur.lights.size(); ++l) {
            Scene c = cur;
            c.lights.erase(c.lights.begin() + std::ptrdiff_t(l));
            if (attempt(c)) progress = true, --l;
        }
        for (std::size_t o = 0; o < cur.objects.size(); ++o) {  // faces: halves, then single ones
            for (std::size_t chunk = std::max<std::size_t>(1, MeshFaces(cur.objects[o].mesh).size() / 2); chunk >= 1;
                 chunk /= 2) {
                for (std::size_t start = 0;;) {
                    const auto faces = MeshFaces(cur.objects[o].mesh);
                    if (faces.size() <= 1 || start >= faces.size()) break;
                    auto fewer = faces;
                    fewer.erase(fewer.begin() + std::ptrdiff_t(start),
                                fewer.begin() + std::ptrdiff_t(std::min(fewer.size(), start + chunk)));
                    Scene c = cur;
                    SetMeshFaces(c.objects[o].mesh, fewer);
                    if (!fewer.empty() && attempt(c))
                        progress = true;
                    else
                        start += chunk;
                }
                if (chunk == 1) break;
            }
        }
        for (std::size_t o = 0; o < cur.objects.size(); ++o) {  // a polygon loses a vertex (still convex)
            for (std::size_t f = 0; f < MeshFaces(cur.objects[o].mesh).size(); ++f) {
                for (std::size_t k = 0;; ++k) {
                    auto faces = MeshFaces(cur.objects[o].mesh);
                    if (faces[f].size() <= 3 || k >= faces[f].size()) break;
                    faces[f].erase(faces[f].begin() + std::ptrdiff_t(k));
                    Scene c = cur;
                    SetMeshFaces(c.objects[o].mesh, faces);
                    if (attempt(c)) progress = true, --k;
                }
            }
        }
        for (std::size_t o = 0; o < cur.objects.size(); ++o) {  // a polygon becomes its fan
            if (cur.objects[o].mesh.polygons.empty()) continue;
            Scene c = cur;
            c.objects[o].mesh.polygons.clear();
            if (attempt(c)) progress = true;
        }

        for (Light& l : cur.lights) {  // an area light becomes one point light
            if (l.type != LightType::kArea || (l.samplesU == 1 && l.samplesV == 1)) continue;
            Scene c = cur;
            Light& cl = c.lights[std::size_t(&l - cur.lights.data())];
            cl.samplesU = cl.samplesV = 1;
            if (attempt(c)) progress = true;
        }
        if (cur.width > 8 || cur.height > 8) {  // a smaller image, same view
            Scene c = cur;
            c.width = std::max(8, cur.width / 2);
            c.height = std::max(8, cur.height / 2);
            if (attempt(c)) progress = true;
        }
        for (int digits : {1, 2, 3}) {  // round every coordinate
            Scene c = cur;
            const double scale = std::pow(10.0, digits);
            auto round = [&](Vec3& v) { v = glm::round(v * scale) / scale; };
            for (Object& o : c.objects)
                for (Vec3& p : o.mesh.positions) round(p);
            for (Light& l : c.lights) round(l.position), round(l.center);
            round(c.camera.eye);
            round(c.camera.target);
            if (SceneToJson(c).dump() != SceneToJson(cur).dump() && attempt(c)) {
                progress = true;
                break;
            }
        }
    }
    // Drop unused vertices, unless that makes the case pass (a fault may depend on where a
    // vertex is in the list, e.g. in which lane of a batch it is lit).
    Scene compact = cur;
    for (Object& o : compact.objects) {
        std::vector<std::uint32_t> remap(o.mesh.positions.size(), UINT32_MAX);
        std::vector<Vec3> p, n;
        auto faces = MeshFaces(o.mesh);
        for (auto& f : faces)
            for (auto& v : f) {
                if (remap[v] == UINT32_MAX) {
                    remap[v] = std::uint32_t(p.size());
                    p.push_back(o.mesh.positions[v]);
                    if (!o.mesh.normals.empty()) n.push_back(o.mesh.normals[v]);
                }
                v = remap[v];
            }
        SetMeshFaces(o.mesh, faces);
        o.mesh.positions = p;
        o.mesh.normals = n;
    }
    if (stillFails(compact)) cur = std::move(compact);
    if (stepsOut) *stepsOut = steps;
    return cur;
}

std::vector<std::string> FuzzReport::SummaryLines() const {
    std::vector<std::string> lines;
    std::ostringstream s;
    s << stats.cases << " cases in " << seconds << " s (" << (seconds > 0 ? double(stats.cases) / seconds : 0)
      << " cases/s), " << stats.failures << " failing, " << stats.covered << " covered samples compared";
    lines.push_back(s.str());
    std::ostringstream amb;
    amb << "ambiguous (counted, checked with the widened bound or skipped as ties): " << stats.colourAmbiguous
        << " colour, " << stats.depthAmbiguous << " depth, " << stats.shadowAmbiguous << " shadow, "
        << stats.metamorphicAmbiguous
        << " metamorphic; decisions flipped (within the budget's allowance, apart from max error/bound): "
        << stats.shadowFlips << " shadow samples (at most " << stats.mostShadowFlipsInCase
        << " in one case on one target), " << stats.lightingFlips
        << " lighting samples; translation check not applicable (clipping, coordinates beyond 10, shadow maps): "
        << stats.metamorphicSkipped << " cases";
    lines.push_back(amb.str());
    lines.push_back("two-thread frames identical to one-thread frames (first target, two frames each): " +
                    std::to_string(stats.twoThreadCases) + " cases (the helper thread took part in " +
                    std::to_string(stats.twoThreadHelperCases) + ")");
    std::ostringstream more;
    more << "depth outcomes the exact depths left open, decided by the kernel's own depths: "
         << stats.depthDecidedByKernel << " (" << stats.depthKernelTies
         << " exact float ties); shadow-ambiguous volume samples checked under the stencil's own decisions: "
         << stats.stencilDecided << "; RGBA8 frames checked: " << stats.rgba8Frames
         << "; cases with several tiles: " << stats.multiTileCases << ", with a closed mesh: " << stats.closedMeshCases;
    lines.push_back(more.str());
    std::ostringstream shared;
    shared << "shared stage vs the independent projection: " << stats.sharedStageTriangles << " triangles, "
           << stats.sharedStageVertices << " vertices and " << stats.sharedStageNormals
           << " vertex normals (summed from their faces) checked, " << stats.sharedStageAmbiguous
           << " within rounding of a decision (counted, not checked), dropped-triangle counts equal in "
           << stats.sharedStageExactCounts
           << " cases (bounded below in the others); vectorised front end vs the "
              "shared scalar stage and set-up, bit for bit: "
           << stats.frontEndTriangles << " screen triangles";
    lines.push_back(shared.str());
    if (!stats.polygons.empty()) {
        const auto count = [&](const char* k) { return stats.polygons.count(k) ? stats.polygons.at(k) : 0; };
        std::ostringstream pg;
        pg << "polygons: " << count("cases") << " cases, " << count("scanned")
           << " scanned (rows against the direct evaluation: " << count("rows_checked")
           << ", frames whose coverage is the fan's: " << count("fan_coverage_frames")
           << "); drawn as fans (counted): " << count("fanned_clipped") << " clipped, " << count("fanned_not_convex")
           << " bent by snapping, " << count("fanned_degenerate") << " of no area; " << count("culled") << " culled";
        lines.push_back(pg.str());
    }
    if (!stats.gl.empty()) {
        const auto count = [&](const char* k) { return stats.gl.count(k) ? stats.gl.at(k) : 0; };
        lines.push_back("GL leg (llvmpipe): " + std::to_string(count("cases")) + " cases, " +
                        std::to_string(count("samples")) + " samples compared, " + std::to_string(count("ties")) +
                        " depth ties and " + std::to_string(count("excluded_samples")) +
                        " samples of triangles beyond GL's range counted, not compared");
    }
    if (!stats.shadowCases.empty()) {
        std::ostringstream sh;
        sh << "cases with shadows:";
        for (const auto& [method, n] : stats.shadowCases)
            if (method != kGouraudShadowCases) sh << " " << method << " " << n;
        if (const auto g = stats.shadowCases.find(kGouraudShadowCases); g != stats.shadowCases.end())
            sh << "; of them with Gouraud shading (each light's term shadowed apart) " << g->second;
        lines.push_back(sh.str());
    }
    for (const auto& [target, worst] : stats.maxErrorOverBound) {
        std::ostringstream t;
        t << "  " << target << ": max |simd - reference| / bound = " << worst
          << (worst <= 1 ? " (within)" : " (BEYOND)");
        if (const auto lib = simd::ParseTarget(target); lib && simd::Info(*lib).library)
            t << "; its budget from the declared " << simd::ArithmeticOf(*lib).Description();
        lines.push_back(t.str());
    }
    for (const auto& [sig, b] : buckets) {
        std::ostringstream f;
        f << "failure '" << sig << "': " << b.count << " case(s); first in " << b.firstCaseDir;
        if (!b.reducedScene.empty())
            f << "; reduced to " << b.reducedTriangles << " triangle(s), " << b.reducedLights
              << " light(s): " << b.command;
        lines.push_back(f.str());
    }
    return lines;
}

nlohmann::json FuzzSummaryJson(const FuzzOptions& options, const FuzzReport& report) {
    const FuzzStats& st = report.stats;
    nlohmann::json j;
    j["kind"] = "fuzz";
    j["slr_version"] = SLR_VERSION;
    j["seed"] = options.seed;
    j["max_triangles"] = options.maxTriangles;
    j["jobs"] = options.jobs;
    j["shard"] = options.shard;
    j["shards"] = options.shards;
    j["complete"] = report.complete;
    j["cases"] = st.cases;
    j["failing_cases"] = st.failures;
    j["seconds"] = report.seconds;
    j["cases_per_second"] = report.seconds > 0 ? double(st.cases) / report.seconds : 0.0;
    j["covered_samples"] = st.covered;
    j["ambiguous"] = {{"colour", st.colourAmbiguous},
                      {"depth", st.depthAmbiguous},
                      {"shadow", st.shadowAmbiguous},
                      {"metamorphic", st.metamorphicAmbiguous},
                      {"translation_not_applicable", st.metamorphicSkipped},
                      {"shared_stage", st.sharedStageAmbiguous}};
    j["checked"] = {{"two_thread_cases", st.twoThreadCases},
                    {"two_thread_cases_with_helper", st.twoThreadHelperCases},
                    {"depth_decided_by_kernel", st.depthDecidedByKernel},
                    {"depth_kernel_ties", st.depthKernelTies},
                    {"stencil_decided", st.stencilDecided},
                    {"rgba8_frames", st.rgba8Frames},
                    {"multi_tile_cases", st.multiTileCases},
                    {"closed_mesh_cases", st.closedMeshCases},
                    {"shared_stage_triangles", st.sharedStageTriangles},
                    {"shared_stage_vertices", st.sharedStageVertices},
                    {"shared_stage_normals", st.sharedStageNormals},
                    {"front_end_triangles", st.frontEndTriangles}};
    j["shadow_flips"] = {{"samples", st.shadowFlips}, {"most_in_one_case", st.mostShadowFlipsInCase}};
    j["lighting_flips"] = st.lightingFlips;
    j["shadow_cases"] = st.shadowCases;
    j["polygons"] = st.polygons;
    j["gl"] = st.gl;
    j["max_error_over_bound"] = st.maxErrorOverBound;
    std::vector<std::string> targets;
    for (const auto& t : simd::Targets())
        if (t.available) targets.push_back(t.name);
    j["cpu_targets"] = targets;
    nlohmann::json arithmetic = nlohmann::json::object();  // the kernel libraries' declared budgets
    for (const auto& t : simd::Targets())
        if (t.library) arithmetic[t.name] = simd::ArithmeticOf(t.target).Description();
    if (!arithmetic.empty()) j["library_arithmetic"] = arithmetic;
    nlohmann::json failures = nlohmann::json::object();
    for (const auto& [signature, b] : report.buckets) {
        nlohmann::json f = {{"cases", b.count}, {"first_case", b.firstCase}, {"first_case_dir", b.firstCaseDir}};
        if (!b.reducedScene.empty()) {
            f["reduced_scene"] = b.reducedScene;
            f["reduced_triangles"] = b.reducedTriangles;
            f["reduced_lights"] = b.reducedLights;
            f["repro"] = b.command;
        }
        failures[signature] = f;
    }
    j["failures"] = failures;
    return j;
}

namespace {

// A case that crashes the process (a fault that corrupts memory, say) is not lost: before each
// case the record below is prepared, and a fatal signal writes it to OUT/crashed-case.txt with
// write(2) alone (nothing else is safe in a signal handler), then hands the signal on.
char gCrashPath[4096];
// One record per checking thread (--jobs): a crash in a checking thread writes its own case; a
// crash elsewhere (a thread of a renderer's pool, drawing for one of them) writes every case
// being checked, since any of them may be the one.
struct CrashRecord {
    char text[2048];
    std::atomic<std::size_t> length{0};
};
constexpr int kMaxCrashRecords = 256;  // --jobs at most
CrashRecord gCrashRecords[kMaxCrashRecords];
std::atomic<int> gCrashRecordCount{0};
thread_local int tCrashRecord = -1;  // this thread's record, if it checks cases
constexpr int kFatalSignals[] = {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT};
struct sigaction gPreviousActions[std::size(kFatalSignals)];

bool gDieOfSignal = false;  // DieOfFatalSignals: end with the signal itself, not a sanitizer's exit

extern "C" void RecordCrashedCase(int sig) {
    const int fd = open(gCrashPath, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
        char text[32] = "died of signal ";
        std::size_t n = std::strlen(text);
        if (sig >= 10) text[n++] = char('0' + sig / 10);
        text[n++] = char('0' + sig % 10);
        text[n++] = '\n';
        ssize_t ignored = write(fd, text, n);
        const int own = tCrashRecord;
        for (int r = 0; r < gCrashRecordCount.load(); ++r)
            if (own < 0 || r == own) ignored = write(fd, gCrashRecords[r].text, gCrashRecords[r].length.load());
        (void)ignored;
        close(fd);
    }
    for (std::size_t k = 0; k < std::size(kFatalSignals); ++k)
        if (kFatalSignals[k] == sig) {
            if (gDieOfSignal)
                signal(sig, SIG_DFL);
            else
                sigaction(sig, &gPreviousActions[k], nullptr);
        }
    raise(sig);
}

// Installs the handler for the campaign's length.
class CrashRecorder {
public:
    explicit CrashRecorder(const std::string& outDir) {
        std::filesystem::create_directories(outDir);
        std::snprintf(gCrashPath, sizeof gCrashPath, "%s/crashed-case.txt", outDir.c_str());
        std::error_code ec;
        std::filesystem::remove(gCrashPath, ec);  // an earlier run's: this run has not crashed
        struct sigaction action {};
        action.sa_handler = RecordCrashedCase;
        sigemptyset(&action.sa_mask);
        action.sa_flags = SA_RESETHAND | SA_NODEFER;
        for (std::size_t k = 0; k < std::size(kFatalSignals); ++k)
            sigaction(kFatalSignals[k], &action, &gPreviousActions[k]);
    }
    ~CrashRecorder() {
        gCrashRecordCount = 0;
        for (std::size_t k = 0; k < std::size(kFatalSignals); ++k)
            sigaction(kFatalSignals[k], &gPreviousActions[k], nullptr);
    }
    CrashRecorder(const CrashRecorder&) = delete;
    CrashRecorder& operator=(const CrashRecorder&) = delete;
    // Checking threads 0 .. count - 1.
    static void SetThreads(int count) { gCrashRecordCount = std::min(count, kMaxCrashRecords); }
    static void ThisThreadChecks(int slot) { tCrashRecord = slot; }
    // This thread's next case.
    // targetArgs: the --arch (and --kernel) options that select the campaign's targets.
    void Prepare(std::uint64_t seed, std::uint64_t index, int maxTriangles, const std::string& outDir,
                 const std::string& targetArgs) {
        CrashRecord& record = gCrashRecords[tCrashRecord];
        record.length = 0;  // (a crash meanwhile writes none of it)
        const int n =
            std::snprintf(record.text, sizeof record.text,
                          "while checking case %llu of seed %llu (--max-triangles %d). Its scene:\n"
                          "  slr fuzz --seed %llu --case %llu --max-triangles %d --save %s/crashed-case.json\n"
                          "and the crash again, e.g. under gdb:\n  slr fuzz --replay %s/crashed-case.json%s\n",
                          static_cast<unsigned long long>(index), static_cast<unsigned long long>(seed), maxTriangles,
                          static_cast<unsigned long long>(seed), static_cast<unsigned long long>(index), maxTriangles,
                          outDir.c_str(), outDir.c_str(), targetArgs.c_str());
        record.length = n < 0 ? 0 : std::min(std::size_t(n), sizeof record.text - 1);
    }
};

}  // namespace

nlohmann::json FuzzStatsJson(const FuzzStats& s) {
    return {{"cases", s.cases},
            {"failures", s.failures},
            {"covered", s.covered},
            {"colour_ambiguous", s.colourAmbiguous},
            {"depth_ambiguous", s.depthAmbiguous},
            {"shadow_ambiguous", s.shadowAmbiguous},
            {"shadow_flips", s.shadowFlips},
            {"most_shadow_flips_in_case", s.mostShadowFlipsInCase},
            {"lighting_flips", s.lightingFlips},
            {"metamorphic_ambiguous", s.metamorphicAmbiguous},
            {"metamorphic_skipped", s.metamorphicSkipped},
            {"two_thread_cases", s.twoThreadCases},
            {"two_thread_helper_cases", s.twoThreadHelperCases},
            {"depth_decided_by_kernel", s.depthDecidedByKernel},
            {"depth_kernel_ties", s.depthKernelTies},
            {"stencil_decided", s.stencilDecided},
            {"rgba8_frames", s.rgba8Frames},
            {"multi_tile_cases", s.multiTileCases},
            {"closed_mesh_cases", s.closedMeshCases},
            {"shared_stage_vertices", s.sharedStageVertices},
            {"shared_stage_triangles", s.sharedStageTriangles},
            {"shared_stage_ambiguous", s.sharedStageAmbiguous},
            {"shared_stage_exact_counts", s.sharedStageExactCounts},
            {"shared_stage_normals", s.sharedStageNormals},
            {"front_end_triangles", s.frontEndTriangles},
            {"shadow_cases", s.shadowCases},
            {"polygons", s.polygons},
            {"gl", s.gl},
            {"max_error_over_bound", s.maxErrorOverBound}};
}

FuzzStats FuzzStatsFromJson(const nlohmann::json& j) {
    FuzzStats s;
    s.cases = j.at("cases"), s.failures = j.at("failures"), s.covered = j.at("covered");
    s.colourAmbiguous = j.at("colour_ambiguous"), s.depthAmbiguous = j.at("depth_ambiguous");
    s.shadowAmbiguous = j.at("shadow_ambiguous"), s.metamorphicAmbiguous = j.at("metamorphic_ambiguous");
    s.metamorphicSkipped = j.at("metamorphic_skipped"), s.twoThreadCases = j.at("two_thread_cases");
    s.twoThreadHelperCases = j.at("two_thread_helper_cases"), s.depthDecidedByKernel = j.at("depth_decided_by_kernel");
    s.depthKernelTies = j.at("depth_kernel_ties"), s.rgba8Frames = j.at("rgba8_frames");
    s.stencilDecided = j.value("stencil_decided", std::size_t{0});  // (absent in older summaries)
    s.multiTileCases = j.at("multi_tile_cases"), s.closedMeshCases = j.at("closed_mesh_cases");
    s.sharedStageVertices = j.at("shared_stage_vertices"), s.sharedStageTriangles = j.at("shared_stage_triangles");
    s.sharedStageAmbiguous = j.at("shared_stage_ambiguous");
    s.sharedStageExactCounts = j.value("shared_stage_exact_counts", std::size_t{0});  // (absent in older summaries)
    s.frontEndTriangles = j.value("front_end_triangles", std::size_t{0});             // (absent in older summaries)
    s.sharedStageNormals = j.value("shared_stage_normals", std::size_t{0});           // (absent in older summaries)
    s.shadowFlips = j.value("shadow_flips", std::size_t{0});                          // (absent in older summaries)
    s.mostShadowFlipsInCase = j.value("most_shadow_flips_in_case", std::size_t{0});
    s.lightingFlips = j.value("lighting_flips", std::size_t{0});
    s.shadowCases = j.at("shadow_cases").get<std::map<std::string, std::size_t>>();
    s.polygons = j.at("polygons").get<std::map<std::string, std::size_t>>();
    if (j.contains("gl")) s.gl = j.at("gl").get<std::map<std::string, std::size_t>>();
    s.maxErrorOverBound = j.at("max_error_over_bound").get<std::map<std::string, double>>();
    return s;
}

void DieOfFatalSignals() {
    gDieOfSignal = true;
    for (int sig : kFatalSignals) signal(sig, SIG_DFL);
}

void FuzzStats::Add(const FuzzStats& o) {
    cases += o.cases, failures += o.failures, covered += o.covered;
    colourAmbiguous += o.colourAmbiguous, depthAmbiguous += o.depthAmbiguous, shadowAmbiguous += o.shadowAmbiguous;
    shadowFlips += o.shadowFlips, lightingFlips += o.lightingFlips,
        mostShadowFlipsInCase = std::max(mostShadowFlipsInCase, o.mostShadowFlipsInCase);
    metamorphicAmbiguous += o.metamorphicAmbiguous, metamorphicSkipped += o.metamorphicSkipped;
    twoThreadCases += o.twoThreadCases, twoThreadHelperCases += o.twoThreadHelperCases;
    depthDecidedByKernel += o.depthDecidedByKernel, depthKernelTies += o.depthKernelTies;
    stencilDecided += o.stencilDecided;
    rgba8Frames += o.rgba8Frames, multiTileCases += o.multiTileCases, closedMeshCases += o.closedMeshCases;
    sharedStageVertices += o.sharedStageVertices, sharedStageTriangles += o.sharedStageTriangles;
    sharedStageAmbiguous += o.sharedStageAmbiguous, frontEndTriangles += o.frontEndTriangles;
    sharedStageNormals += o.sharedStageNormals;
    sharedStageExactCounts += o.sharedStageExactCounts;
    for (const auto& [method, n] : o.shadowCases) shadowCases[method] += n;
    for (const auto& [what, n] : o.polygons) polygons[what] += n;
    for (const auto& [what, n] : o.gl) gl[what] += n;
    for (const auto& [target, worst] : o.maxErrorOverBound) {
        auto [it, fresh] = maxErrorOverBound.emplace(target, worst);
        if (!fresh) it->second = std::max(it->second, worst);
    }
}

FuzzReport RunFuzz(const FuzzOptions& options) {
    if (options.jobs < 1 || options.jobs > 256) throw InputError("fuzz: --jobs must be in 1..256");
    if (options.gl) UseGlOracle(true);
    if (options.isolate) return RunFuzzIsolated(options);
    FuzzReport report;
    std::vector<simd::Target> targets = options.targets;
    if (targets.empty())
        for (const auto& t : simd::Targets())
            if (t.available) targets.push_back(t.target);
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    double lastProgress = 0;
    const bool tty = isatty(2) != 0;  // a terminal gets one updating line, a log file one per second
    CrashRecorder crashes(options.outDir);
    std::string targetArgs, libraries;  // " --arch A,B --kernel LIB": the campaign's targets on a command line
    for (simd::Target t : targets) {
        targetArgs += (targetArgs.empty() ? " --arch " : ",") + std::string(simd::Info(t).name);
        const std::string library = std::string(" --kernel ") + simd::Info(t).archName;
        if (simd::Info(t).library && libraries.find(library) == std::string::npos) libraries += library;
    }
    targetArgs += libraries;

    // The shard's cases are handed out in order from one counter; each checking thread adds its
    // results under the lock. With --cases N the same N cases are checked for any --jobs.
    std::mutex lock;
    std::uint64_t claimed = 0;
    bool stop = false;
    std::string error;  // an InputError in a thread (the output folder unwritable), rethrown here
    auto claim = [&](std::uint64_t& index) {
        std::lock_guard<std::mutex> hold(lock);
        if (stop) return false;
        if ((options.cases && claimed >= *options.cases) || (options.onlyCase && claimed >= 1) ||
            (options.seconds && elapsed() >= *options.seconds) ||
            (options.stopAfterFailures > 0 && report.stats.failures >= options.stopAfterFailures))
            return false;
        index = options.onlyCase
                    ? *options.onlyCase
                    : std::uint64_t(options.shard) + (options.firstClaim + claimed) * std::uint64_t(options.shards);
        ++claimed;
        return true;
    };
    auto tick = [&] {  // under the lock; once a second: summary file, progress line
        if (elapsed() - lastProgress < 1.0) return;
        lastProgress = elapsed();
        report.seconds = lastProgress;
        report.timeline.push_back({lastProgress, report.stats.cases, report.stats.maxErrorOverBound});
        if (options.writeSummary)
            WriteJsonAtomically(options.outDir + "/summary.json", FuzzSummaryJson(options, report));
        if (!options.progress) return;
        std::fprintf(stderr, "%sfuzz: %zu cases (%.0f/s), %zu failing, max err/bound:", tty ? "\r" : "",
                     report.stats.cases, double(report.stats.cases) / lastProgress, report.stats.failures);
        for (const auto& [t, w] : report.stats.maxErrorOverBound) std::fprintf(stderr, " %s %.3f", t.c_str(), w);
        if (!tty) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    };
    auto check = [&] {
        std::uint64_t index = 0;
        while (claim(index)) {
            crashes.Prepare(options.seed, index, options.maxTriangles, options.outDir, targetArgs);
            if (options.onEvent) options.onEvent(nlohmann::json{{"start", index}});
            const Scene scene = GenerateFuzzCase(options.seed, index, options.maxTriangles);
            FuzzStats stats;
            const FuzzFailure failure = CheckCase(scene, targets, options.faults, Metamorphic(index % 3), &stats);
            ++stats.cases;
            std::unique_lock<std::mutex> hold(lock);
            report.stats.Add(stats);
            // Said when the case is done, after its failure is on disk and reduced.
            struct Done {
                const FuzzOptions& options;
                std::uint64_t index;
                const FuzzStats& stats;
                const FuzzFailure& failure;
                const FuzzReport& report;
                ~Done() {
                    if (!options.onEvent) return;
                    nlohmann::json e{{"done", index}, {"stats", FuzzStatsJson(stats)}};
                    if (failure.Failed()) {
                        const FuzzReport::Bucket& b = report.buckets.at(failure.Signature());
                        e["failure"] = {{"signature", failure.Signature()}, {"dir", b.firstCaseDir}};
                        if (b.firstCase == index && !b.reducedScene.empty())
                            e["failure"]["reduced"] = {{"scene", b.reducedScene},
                                                       {"triangles", b.reducedTriangles},
                                                       {"lights", b.reducedLights},
                                                       {"command", b.command}};
                    }
                    options.onEvent(e);
                }
            } done{options, index, stats, failure, report};
            if (failure.Failed()) {
                ++report.stats.failures;
                // Written to disk before anything else happens.
                std::string bucketName = failure.Signature();
                for (char& ch : bucketName)
                    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                const std::string dir = options.outDir + "/" + bucketName + "/case-" + std::to_string(options.seed) +
                                        "-" + std::to_string(index);
                std::filesystem::create_directories(dir);
                SaveSceneFile(scene, dir + "/scene.json");
                std::ofstream(dir + "/failure.txt")
                    << failure.Signature() << "\n"
                    << failure.detail << "\nseed " << options.seed << " case " << index << "\n";
                FuzzReport::Bucket& b = report.buckets[failure.Signature()];
                if (b.count++ == 0) {
                    b.firstCase = index;
                    b.firstCaseDir = dir;
                    if (options.reduce) {
                        hold.unlock();  // the other threads go on checking meanwhile
                        int steps = 0;
                        const Scene reduced = ReduceCase(scene, failure, targets, options.faults, &steps);
                        SaveSceneFile(reduced, dir + "/reduced.json");
                        const bool onTarget = failure.target != "reference" && failure.target != "llvmpipe";
                        std::string command = "slr fuzz --replay " + dir + "/reduced.json --arch " +
                                              (onTarget ? failure.target : std::string("best")) +
                                              (gGlOracle ? " --gl" : "");
                        // A kernel library's target: the library too.
                        if (const auto t = simd::ParseTarget(failure.target); t && simd::Info(*t).library)
                            command += std::string(" --kernel ") + simd::Info(*t).archName;
                        std::ofstream(dir + "/repro.txt") << command << "\n";
                        hold.lock();
                        FuzzReport::Bucket& r = report.buckets[failure.Signature()];
                        r.reducedScene = dir + "/reduced.json";
                        for (const auto& o : reduced.objects) r.reducedTriangles += o.mesh.indices.size();
                        r.reducedLights = reduced.lights.size();
                        r.command = command;
                    }
                }
            }
            tick();
        }
    };
    CrashRecorder::SetThreads(options.jobs);
    auto guarded = [&](int slot) {
        CrashRecorder::ThisThreadChecks(slot);
        try {
            check();
        } catch (const InputError& e) {
            std::lock_guard<std::mutex> hold(lock);
            stop = true;
            if (error.empty()) error = e.what();
        }
    };
    report.timeline.push_back({0.0, 0, {}});
    // At once: a shard that dies in its first second still says which shard it was.
    if (options.writeSummary) WriteJsonAtomically(options.outDir + "/summary.json", FuzzSummaryJson(options, report));
    std::vector<std::thread> helpers;
    for (int k = 1; k < options.jobs; ++k) helpers.emplace_back(guarded, k);
    guarded(0);
    CrashRecorder::ThisThreadChecks(-1);
    for (auto& h : helpers) h.join();
    if (!error.empty()) throw InputError(error);
    if (options.progress && tty) std::fprintf(stderr, "\n");
    report.seconds = elapsed();
    report.complete = true;
    report.timeline.push_back({report.seconds, report.stats.cases, report.stats.maxErrorOverBound});
    if (options.writeSummary) WriteJsonAtomically(options.outDir + "/summary.json", FuzzSummaryJson(options, report));
    return report;
}

}  // namespace slr
