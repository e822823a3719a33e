// SPDX-License-Identifier: MIT
// The fuzz case generator: a case's scene drawn in steps (image and camera, materials, geometry,
// lights, render settings, shadows) from one random source. The order of the steps and of the
// draws within them is the seed's: a case drawn before a change is drawn the same after it.
#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "core/geometry.h"
#include "harness/fuzz/fuzz.h"
#include "harness/fuzz/random_shapes.h"

namespace slr {
namespace {

using fuzzgen::Random;

// Image size, tiles, background, camera and ambient light.
void DrawImageAndCamera(Random& r, Scene& s) {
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
}

// 1-3 materials; the count is returned for the objects' draws.
int DrawMaterials(Random& r, Scene& s) {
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
    return numMaterials;
}

// The triangles of one object of the given kind (0-8: a triangle in the scene box, a fan, hard
// screen positions, a sliver, the guard band or a huge one, a tiny one, coincident ones, a
// closed mesh, a strip), within `room` triangles.
void DrawTriangles(Random& r, const Scene& s, const CameraTransform& cam, int kind, int room, std::vector<Vec3>& p,
                   std::vector<std::array<std::uint32_t, 3>>& idx) {
    using fuzzgen::ClosedMesh, fuzzgen::HardScreenCoordinate, fuzzgen::StripPoints, fuzzgen::Unproject;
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
}

// Objects until 1..maxTriangles triangles are used; polygons among them.
void DrawGeometry(Random& r, Scene& s, int maxTriangles, int numMaterials) {
    using fuzzgen::PlaceWithTransform, fuzzgen::PolygonFaces, fuzzgen::TrianglesOf;
    const Camera& c = s.camera;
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
        DrawTriangles(r, s, cam, kind, room, p, idx);
        used += int(idx.size());
        s.objects.push_back(TrianglesOf(std::move(p), std::move(idx), r, material));
        if (r.Chance(0.25)) PlaceWithTransform(r, s.objects.back());
    }
}

// 1-3 lights of every kind, sometimes grazing the first triangle's plane.
void DrawLights(Random& r, Scene& s) {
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
}

void DrawRenderSettings(Random& r, Scene& s) {
    RenderSettings& rs = s.render;
    rs.shading = std::array{Shading::kFlat, Shading::kGouraud, Shading::kPhong}[std::size_t(r.Int(0, 2))];
    rs.interpolation = r.Chance(0.5) ? Interpolation::kPerspective : Interpolation::kScreen;
    rs.specular = r.Chance(0.5) ? SpecularModel::kPhong : SpecularModel::kBlinn;
    rs.twoSided = r.Chance(0.75);
    rs.cull = r.Chance(0.2) ? Cull::kBack : Cull::kNone;
    rs.polygons = r.Chance(0.85) ? PolygonMode::kScan : PolygonMode::kTriangulate;
}

// Shadows in 40% of the cases, each method alike.
void DrawShadows(Random& r, Scene& s, int numMaterials) {
    using fuzzgen::ClosedMesh, fuzzgen::TrianglesOf;
    const Camera& c = s.camera;
    RenderSettings& rs = s.render;
    // Shadows (under Gouraud too: each light's term apart), on a receiver quad under the scene and
    // among the triangles themselves.
    if (r.Chance(0.4)) {
        ShadowSettings& sh = rs.shadows;
        sh.method =
            std::array{ShadowMethod::kProjected, ShadowMethod::kMap, ShadowMethod::kVolume}[std::size_t(r.Int(0, 2))];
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
        } else if (sh.method == ShadowMethod::kVolume && light != s.lights.end() && light->type == LightType::kPoint &&
                   r.Chance(0.2)) {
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
}

}  // namespace

Scene GenerateFuzzCase(std::uint64_t seed, std::uint64_t index, int maxTriangles) {
    using fuzzgen::SplitMix;
    for (std::uint64_t attempt = 0;; ++attempt) {
        Random r(SplitMix(SplitMix(seed) ^ SplitMix(index * 1000003 + attempt)));
        Scene s;
        DrawImageAndCamera(r, s);
        const int numMaterials = DrawMaterials(r, s);
        DrawGeometry(r, s, maxTriangles, numMaterials);
        DrawLights(r, s);
        DrawRenderSettings(r, s);
        DrawShadows(r, s, numMaterials);
        // Two-sided by facing (the default) or per sample (POV-Ray's rule): drawn last, so that
        // every earlier draw of a seed's cases stays where it was.
        s.render.twoSidedByNormal = s.render.twoSided && r.Chance(0.5);
        if (fuzzgen::IsValidScene(s)) return s;
    }
}

}  // namespace slr
