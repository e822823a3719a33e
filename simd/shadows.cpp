// SPDX-License-Identifier: MIT
// Shadow volumes, projected shadow polygons and flattened shadow maps.
#include "simd/shadows.h"

#include <cmath>
#include <limits>

namespace slr::simd {
namespace {

void AddTriangle(WorldGeometry& g, const Vec3& a, const Vec3& b, const Vec3& c, std::uint32_t tag,
                 std::vector<std::uint32_t>* tags) {
    const Vec3 n = FaceNormal(a, b, c);
    if (n == Vec3(0)) return;  // degenerate (e.g. a side of a sliver): contributes no coverage
    const auto base = std::uint32_t(g.positions.size());
    for (const Vec3& p : {a, b, c}) {
        g.positions.push_back(p);
        g.normals.push_back(n);
        g.vertexMaterial.push_back(0);
    }
    WorldGeometry::Triangle t;
    t.v = {base, base + 1, base + 2};
    t.faceNormal = n;
    g.triangles.push_back(t);
    if (tags) tags->push_back(tag);
}

// Sutherland-Hodgman against dot(n, p) >= d.
std::vector<Vec3> ClipPolygon(const std::vector<Vec3>& in, const Vec3& n, double d) {
    std::vector<Vec3> out;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const Vec3& a = in[i];
        const Vec3& b = in[(i + 1) % in.size()];
        const double da = glm::dot(n, a) - d, db = glm::dot(n, b) - d;
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) out.push_back(a + (da / (da - db)) * (b - a));
    }
    return out;
}

}  // namespace

VolumeExtrusion::VolumeExtrusion(const Scene& scene, const WorldGeometry& world)
    : scale(scene.camera.projection == Projection::kPerspective ? kPerspectiveExtrusion
                                                                : kOrthographicExtrusion) {
    Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (const auto& p : world.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    if (!world.positions.empty()) {
        centre = 0.5 * (lo + hi);
        radius = std::max(1e-6, glm::length(hi - lo) / 2);
    }
}

Vec3 VolumeExtrusion::Away(const Vec3& p, const LightSample& l) const {
    const double reach = scale * (radius + glm::length(l.position - centre));
    const Vec3 d = l.directional ? -l.toLight : glm::normalize(p - l.position);
    return p + reach * d;
}

double MaxVolumeWindowDepth(const Scene& scene, const WorldGeometry& world,
                            const std::vector<LightSample>& lights) {
    const double n = scene.camera.nearPlane, f = scene.camera.farPlane;
    if (scene.camera.projection == Projection::kPerspective)
        return f / (f - n);  // the limit at infinity
    // Orthographic: window depth (d - n) / (f - n) of the farthest extruded vertex.
    const VolumeExtrusion extrusion(scene, world);
    const Vec3 eye = scene.camera.eye,
               forward = glm::normalize(scene.camera.target - scene.camera.eye);
    double deepest = f;
    for (const LightSample& l : lights)
        for (const Vec3& p : world.positions)
            deepest = std::max(deepest, glm::dot(extrusion.Away(p, l) - eye, forward));
    return (deepest - n) / (f - n);
}

ShadowGeometry::ShadowGeometry(const Scene& scene, const WorldGeometry& world,
                               const std::vector<LightSample>& lights)
    : method(scene.render.shadows.method) {
    if (method == ShadowMethod::kNone) return;

    if (method == ShadowMethod::kVolume) {
        const VolumeExtrusion extrusion(scene, world);
        for (const LightSample& l : lights) {
            WorldGeometry g;
            std::vector<std::uint32_t> tags;
            for (std::uint32_t t = 0; t < world.triangles.size(); ++t) {
                const auto& tri = world.triangles[t];
                Vec3 a = world.positions[tri.v[0]], b = world.positions[tri.v[1]],
                     c = world.positions[tri.v[2]];
                // Orient the near cap toward the light, so that every face points outwards.
                const Vec3 toLight = l.directional ? l.toLight : l.position - a;
                if (glm::dot(tri.faceNormal, toLight) < 0) std::swap(b, c);
                const Vec3 a2 = extrusion.Away(a, l), b2 = extrusion.Away(b, l),
                           c2 = extrusion.Away(c, l);
                AddTriangle(g, a, b, c, t, &tags);     // near cap
                AddTriangle(g, a2, c2, b2, t, &tags);  // far cap
                for (auto [p, q, p2, q2] :
                     {std::array<Vec3, 4>{a, b, a2, b2}, std::array<Vec3, 4>{b, c, b2, c2},
                      std::array<Vec3, 4>{c, a, c2, a2}}) {
                    AddTriangle(g, p, p2, q2, t, &tags);  // side quad (p, p', q', q)
                    AddTriangle(g, p, q2, q, t, &tags);
                }
            }
            volumes.push_back(std::move(g));
            occluder.push_back(std::move(tags));
        }
    } else if (method == ShadowMethod::kProjected) {
        // Receiver planes, one per receiver object.
        std::vector<std::pair<Vec3, double>> planes;
        std::vector<int> objectPlane(scene.objects.size(), -1);
        planeOf.assign(world.triangles.size(), -1);
        for (std::size_t t = 0; t < world.triangles.size(); ++t) {
            const auto& tri = world.triangles[t];
            if (!tri.receiver) continue;
            int& k = objectPlane[std::size_t(tri.object)];
            if (k < 0) {
                k = int(planes.size());
                planes.push_back(
                    {tri.faceNormal, glm::dot(tri.faceNormal, world.positions[tri.v[0]])});
            }
            planeOf[t] = k;
        }
        numPlanes = int(planes.size());
        for (const LightSample& l : lights) {
            WorldGeometry g;
            std::vector<std::uint32_t> tags;
            for (int k = 0; k < numPlanes; ++k) {
                Vec3 n = planes[std::size_t(k)].first;
                double d = planes[std::size_t(k)].second;
                // The side of the plane the light is on.
                const double side =
                    l.directional ? glm::dot(n, l.toLight) : glm::dot(n, l.position) - d;
                if (side == 0) continue;
                if (side < 0) n = -n, d = -d;
                if (l.directional && glm::dot(n, l.toLight) <= 0) continue;
                const double lightHeight = l.directional ? std::numeric_limits<double>::infinity()
                                                         : glm::dot(n, l.position) - d;
                for (std::uint32_t t = 0; t < world.triangles.size(); ++t) {
                    if (world.triangles[t].receiver) continue;
                    const auto& tri = world.triangles[t];
                    std::vector<Vec3> poly = {world.positions[tri.v[0]], world.positions[tri.v[1]],
                                              world.positions[tri.v[2]]};
                    // Keep the part between the plane and the light.
                    poly = ClipPolygon(poly, n, d);
                    if (!l.directional && poly.size() >= 3)
                        poly = ClipPolygon(poly, -n, -(d + lightHeight * (1 - 1e-9)));
                    if (poly.size() < 3) continue;
                    for (Vec3& p : poly) {  // project from the light onto the plane
                        if (l.directional) {
                            p -= l.toLight * ((glm::dot(n, p) - d) / glm::dot(n, l.toLight));
                        } else {
                            const double h = glm::dot(n, p) - d;
                            p = l.position + (p - l.position) * (lightHeight / (lightHeight - h));
                        }
                    }
                    for (std::size_t i = 1; i + 1 < poly.size(); ++i)
                        AddTriangle(g, poly[0], poly[i], poly[i + 1], std::uint32_t(k), &tags);
                }
            }
            projected.push_back(std::move(g));
            projectedPlane.emplace_back(tags.begin(), tags.end());
        }
    } else {  // maps
        const int size = scene.render.shadows.mapSize;
        for (const LightSample& l : lights) {
            const ref::ShadowMap map = ref::BuildShadowMap(world, l, size);
            firstFace_.push_back(int(faceMatrix_.size() / 16));
            cube_.push_back(map.cube ? 1 : 0);
            for (int k = 0; k < 3; ++k) lightPosition_.push_back(float(l.position[k]));
            for (const ref::ShadowMapFace& face : map.faces) {
                // Texel space: X/W, Y/W (pixel units, y down), and the view depth D.
                const Mat4& vp = face.camera.viewProjection;  // GLM: vp[col][row]
                auto row = [&](int r) { return Vec4(vp[0][r], vp[1][r], vp[2][r], vp[3][r]); };
                const Vec4 x = double(size) * (0.5 * row(0) + 0.5 * row(3));
                const Vec4 y = double(size) * (0.5 * row(3) - 0.5 * row(1));
                const Vec4 w = row(3);
                const Vec4 dd(face.camera.forward, -glm::dot(face.camera.forward, face.camera.eye));
                for (const Vec4& r : {x, y, w, dd})
                    for (int k = 0; k < 4; ++k) faceMatrix_.push_back(float(r[k]));
                mapDepth_.insert(mapDepth_.end(), face.depth.begin(), face.depth.end());
            }
        }
        maps.size = size;
        maps.bias = float(scene.render.shadows.bias);
        maps.pcf = scene.render.shadows.pcf;
        maps.depth = mapDepth_.data();
        maps.faceMatrix = faceMatrix_.data();
        maps.firstFace = firstFace_.data();
        maps.cube = cube_.data();
        maps.lightPosition = lightPosition_.data();
    }
}

}  // namespace slr::simd
