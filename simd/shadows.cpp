// SPDX-License-Identifier: MIT
// Shadow volumes, projected shadow polygons and flattened shadow maps.
#include "simd/shadows.h"

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "core/clip.h"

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

// One light sample's shadow volumes being built.
struct Volume {
    WorldGeometry geometry;
    std::vector<std::uint32_t> occluder;
    std::vector<VolumeRole> role;
    void Add(const Vec3& a, const Vec3& b, const Vec3& c, std::uint32_t source, VolumeRole r) {
        const std::size_t before = geometry.triangles.size();
        AddTriangle(geometry, a, b, c, source, &occluder);
        if (geometry.triangles.size() > before) role.push_back(r);
    }
};

// Which objects are closed meshes (every edge, by its end positions, shared by exactly two
// triangles that traverse it in opposite directions), and each triangle's neighbours.
struct MeshTopology {
    explicit MeshTopology(const WorldGeometry& world) {
        using Key = std::array<double, 6>;
        auto key = [&](std::uint32_t from, std::uint32_t to) {
            const Vec3& p = world.positions[from];
            const Vec3& q = world.positions[to];
            return Key{p.x, p.y, p.z, q.x, q.y, q.z};
        };
        int objects = 0;
        for (const auto& t : world.triangles) objects = std::max(objects, t.object + 1);
        closed.assign(std::size_t(objects), 1);
        std::map<Key, std::uint32_t> edges;  // directed edge -> triangle * 3 + corner
        for (std::uint32_t t = 0; t < world.triangles.size(); ++t) {
            const auto& tri = world.triangles[t];
            for (int k = 0; k < 3; ++k)
                if (!edges.emplace(key(tri.v[k], tri.v[(k + 1) % 3]), t * 3 + std::uint32_t(k)).second)
                    closed[std::size_t(tri.object)] = 0;  // an edge traversed twice the same way
        }
        neighbour.assign(3 * world.triangles.size(), kNone);
        for (std::uint32_t t = 0; t < world.triangles.size(); ++t) {
            const auto& tri = world.triangles[t];
            for (int k = 0; k < 3; ++k) {
                const auto it = edges.find(key(tri.v[(k + 1) % 3], tri.v[k]));
                if (it == edges.end() || world.triangles[it->second / 3].object != tri.object) {
                    closed[std::size_t(tri.object)] = 0;  // a boundary edge
                    continue;
                }
                neighbour[3 * t + std::uint32_t(k)] = it->second / 3;
            }
        }
    }
    // The triangle across edge (corner k, corner k + 1) of triangle t, in a closed object.
    std::uint32_t Neighbour(std::uint32_t t, int k) const { return neighbour[3 * t + std::uint32_t(k)]; }

    static constexpr std::uint32_t kNone = ~0u;
    std::vector<char> closed;  // per object
    std::vector<std::uint32_t> neighbour;
};

// The solid angle the triangle (a, b, c), seen from the origin, subtends, signed by its winding
// (Van Oosterom and Strackee).
double SignedSolidAngle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
    const double numerator = glm::dot(a, glm::cross(b, c));
    const double denominator = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
    return 2 * std::atan2(numerator, denominator);
}

// The polygon where dot(plane, p) >= 0 in homogeneous coordinates (p.w >= 0), so that points
// at infinity clip exactly.
std::vector<Vec4> ClipPolygon(const std::vector<Vec4>& in, const Vec4& plane) {
    return ClipToHalfSpace(
        in, [&](const Vec4& p) { return glm::dot(plane, p); },
        [](const Vec4& a, const Vec4& b, double t) { return a + t * (b - a); });
}

}  // namespace

VolumeExtrusion::VolumeExtrusion(const WorldGeometry& world, const LightSample& l) : light(l) {
    if (world.positions.empty()) return;
    if (l.directional) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const Vec3& p : world.positions) {
            const double along = glm::dot(p, l.toLight);
            lo = std::min(lo, along), hi = std::max(hi, along);
        }
        reach = 2 * std::max(hi - lo, 1e-6);
        return;
    }
    double farthest = 1e-6, cMin = 1;
    for (const Vec3& p : world.positions) farthest = std::max(farthest, glm::length(p - l.position));
    for (const auto& tri : world.triangles) {
        Vec3 d[3];
        bool atLight = false;
        for (int k = 0; k < 3; ++k) {
            const Vec3 r = world.positions[tri.v[k]] - l.position;
            atLight |= r == Vec3(0);
            d[k] = atLight ? r : glm::normalize(r);
        }
        if (atLight) continue;  // the light on a vertex: that triangle's volume is flat
        const Vec3 n = glm::cross(d[1] - d[0], d[2] - d[0]);
        const double len = glm::length(n);
        if (len > 0) cMin = std::min(cMin, std::abs(glm::dot(n, d[0])) / len);
    }
    reach = 2 * farthest / std::max(cMin, kMinCapCosine);
}

Vec3 VolumeExtrusion::Away(const Vec3& p) const {
    if (light.directional) return p - reach * light.toLight;
    const Vec3 r = p - light.position;
    return r == Vec3(0) ? p : light.position + reach * glm::normalize(r);
}

double MaxVolumeWindowDepth(const Scene& scene, const WorldGeometry& world, const std::vector<LightSample>& lights) {
    const double n = scene.camera.nearPlane, f = scene.camera.farPlane;
    if (scene.camera.projection == Projection::kPerspective) return f / (f - n);  // the limit at infinity
    // Orthographic: window depth (d - n) / (f - n) of the farthest extruded vertex.
    const Vec3 eye = scene.camera.eye, forward = glm::normalize(scene.camera.target - scene.camera.eye);
    double deepest = f;
    for (const LightSample& l : lights) {
        const VolumeExtrusion extrusion(world, l);
        for (const Vec3& p : world.positions) deepest = std::max(deepest, glm::dot(extrusion.Away(p) - eye, forward));
    }
    return (deepest - n) / (f - n);
}

ShadowGeometry::ShadowGeometry(const Scene& scene, const WorldGeometry& world, const std::vector<LightSample>& lights,
                               const std::vector<const ref::ShadowMap*>* builtMaps)
    : method(scene.render.shadows.method) {
    if (method == ShadowMethod::kVolume) BuildVolumes(world, lights);
    if (method == ShadowMethod::kProjected) BuildProjected(scene, world, lights);
    if (method == ShadowMethod::kMap) BuildMaps(scene, world, lights, builtMaps);
}

// Per light sample the volumes of its occluders: a closed mesh's silhouette and caps, any other
// triangle's own.
void ShadowGeometry::BuildVolumes(const WorldGeometry& world, const std::vector<LightSample>& lights) {
    const MeshTopology topology(world);
    for (const LightSample& l : lights) {
        const VolumeExtrusion extrusion(world, l);
        // A closed mesh around a point light shadows everything outside it, but none of its
        // triangles faces the light, so the silhouette volume would be empty: such a mesh
        // takes one volume per triangle instead (exact for any mesh and light).
        std::vector<char> aroundLight(topology.closed.size(), 0);
        if (!l.directional) {
            std::vector<double> solidAngle(topology.closed.size(), 0.0);
            for (const auto& tri : world.triangles)
                solidAngle[std::size_t(tri.object)] +=
                    SignedSolidAngle(world.positions[tri.v[0]] - l.position, world.positions[tri.v[1]] - l.position,
                                     world.positions[tri.v[2]] - l.position);
            // The winding number is 4 pi solid angle inside a closed surface, 0 outside.
            for (std::size_t o = 0; o < aroundLight.size(); ++o)
                aroundLight[o] = std::abs(solidAngle[o]) > 2 * std::acos(-1.0);
        }
        Volume v;
        for (std::uint32_t t = 0; t < world.triangles.size(); ++t) {
            const auto& tri = world.triangles[t];
            const Vec3& a0 = world.positions[tri.v[0]];
            const Vec3 toLight = l.directional ? l.toLight : l.position - a0;
            const bool facesLight = glm::dot(tri.faceNormal, toLight) > 0;
            const bool closed = topology.closed[std::size_t(tri.object)] && !aroundLight[std::size_t(tri.object)];
            // A closed mesh: one volume, the light-facing triangles and their silhouette.
            if (closed && !facesLight) continue;
            Vec3 corner[3] = {a0, world.positions[tri.v[1]], world.positions[tri.v[2]]};
            // Orient the near cap toward the light, so that every face points outwards.
            if (!facesLight) std::swap(corner[1], corner[2]);
            Vec3 far[3];
            for (int k = 0; k < 3; ++k) far[k] = extrusion.Away(corner[k]);
            const VolumeRole cap = closed ? VolumeRole::kMeshNearCap : VolumeRole::kTriangle;
            const VolumeRole rest = closed ? VolumeRole::kMeshOther : VolumeRole::kTriangle;
            v.Add(corner[0], corner[1], corner[2], t, cap);  // near cap
            v.Add(far[0], far[2], far[1], t, rest);          // far cap
            for (int k = 0; k < 3; ++k) {
                const int k1 = (k + 1) % 3;
                if (closed) {
                    const std::uint32_t n = topology.Neighbour(t, k);
                    const auto& other = world.triangles[n];
                    const Vec3 toLightN = l.directional ? l.toLight : l.position - world.positions[other.v[0]];
                    if (glm::dot(other.faceNormal, toLightN) > 0) continue;  // not a silhouette edge
                }
                v.Add(corner[k], far[k], far[k1], t, rest);  // side quad (p, p', q', q)
                v.Add(corner[k], far[k1], corner[k1], t, rest);
            }
        }
        volumes.push_back(std::move(v.geometry));
        occluder.push_back(std::move(v.occluder));
        role.push_back(std::move(v.role));
    }
}

// Per light sample the occluders projected onto each receiver plane, clipped to the receiver.
void ShadowGeometry::BuildProjected(const Scene& scene, const WorldGeometry& world,
                                    const std::vector<LightSample>& lights) {
    // Receiver planes, one per receiver object, with the receiver's bounding rectangle in
    // the plane (the shadow polygons are clipped to it).
    struct Plane {
        Vec3 n;
        double d;
        Vec3 t1, t2;
        double lo1 = std::numeric_limits<double>::infinity(), hi1 = -lo1, lo2 = lo1, hi2 = -lo1;
    };
    std::vector<Plane> planes;
    std::vector<int> objectPlane(scene.objects.size(), -1);
    planeOf.assign(world.triangles.size(), -1);
    for (std::size_t t = 0; t < world.triangles.size(); ++t) {
        const auto& tri = world.triangles[t];
        if (!tri.receiver) continue;
        int& k = objectPlane[std::size_t(tri.object)];
        if (k < 0) {
            k = int(planes.size());
            Plane p{tri.faceNormal, glm::dot(tri.faceNormal, world.positions[tri.v[0]]), {}, {}};
            const Vec3 other = std::abs(p.n.x) < 0.6 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
            p.t1 = glm::normalize(glm::cross(p.n, other));
            p.t2 = glm::cross(p.n, p.t1);
            planes.push_back(p);
        }
        planeOf[t] = k;
        Plane& p = planes[std::size_t(k)];
        for (auto v : tri.v) {
            const double a = glm::dot(p.t1, world.positions[v]), b = glm::dot(p.t2, world.positions[v]);
            p.lo1 = std::min(p.lo1, a), p.hi1 = std::max(p.hi1, a);
            p.lo2 = std::min(p.lo2, b), p.hi2 = std::max(p.hi2, b);
        }
    }
    numPlanes = int(planes.size());
    for (const LightSample& l : lights) {
        WorldGeometry g;
        std::vector<std::uint32_t> tags;
        for (int k = 0; k < numPlanes; ++k) {
            const Plane& plane = planes[std::size_t(k)];
            Vec3 n = plane.n;
            double d = plane.d;
            // The side of the plane the light is on.
            const double side = l.directional ? glm::dot(n, l.toLight) : glm::dot(n, l.position) - d;
            if (side == 0) continue;
            if (side < 0) n = -n, d = -d;
            const double lightHeight = l.directional ? 0 : glm::dot(n, l.position) - d;
            // The receiver's rectangle, a little wider (the mask only applies on receivers).
            const double m1 = 1e-3 * (plane.hi1 - plane.lo1) + 1e-9, m2 = 1e-3 * (plane.hi2 - plane.lo2) + 1e-9;
            const Vec4 bounds[4] = {Vec4(plane.t1, -(plane.lo1 - m1)), Vec4(-plane.t1, plane.hi1 + m1),
                                    Vec4(plane.t2, -(plane.lo2 - m2)), Vec4(-plane.t2, plane.hi2 + m2)};
            for (std::uint32_t t = 0; t < world.triangles.size(); ++t) {
                if (world.triangles[t].receiver) continue;
                const auto& tri = world.triangles[t];
                std::vector<Vec4> poly;
                for (auto v : tri.v) poly.emplace_back(world.positions[v], 1.0);
                // Keep the part between the plane and the light.
                poly = ClipPolygon(poly, Vec4(n, -d));
                if (!l.directional) poly = ClipPolygon(poly, Vec4(-n, d + lightHeight));
                if (poly.size() < 3) continue;
                // Project from the light onto the plane, homogeneously: a point at the
                // light's height goes to infinity (w = 0), and the rectangle bounds it.
                for (Vec4& p : poly) {
                    const Vec3 x(p);
                    const double h = glm::dot(n, x) - d;
                    if (l.directional) {
                        p = Vec4(x - l.toLight * (h / glm::dot(n, l.toLight)), 1.0);
                    } else {
                        p = Vec4(lightHeight * x - h * l.position, lightHeight - h);
                    }
                }
                for (const Vec4& b : bounds) poly = ClipPolygon(poly, b);
                if (poly.size() < 3) continue;
                std::vector<Vec3> flat;
                for (const Vec4& p : poly)
                    if (p.w > 0) flat.push_back(Vec3(p) / p.w);
                if (flat.size() != poly.size()) continue;  // not bounded: numerically degenerate
                for (std::size_t i = 1; i + 1 < flat.size(); ++i)
                    AddTriangle(g, flat[0], flat[i], flat[i + 1], std::uint32_t(k), &tags);
            }
        }
        projected.push_back(std::move(g));
        projectedPlane.emplace_back(tags.begin(), tags.end());
    }
}

// The shared shadow maps (ref::BuildShadowMap, or those given, built for the same scene and
// lights) in the kernel's layout: per face its texel-space matrix and depths.
void ShadowGeometry::BuildMaps(const Scene& scene, const WorldGeometry& world, const std::vector<LightSample>& lights,
                               const std::vector<const ref::ShadowMap*>* builtMaps) {
    const int size = scene.render.shadows.mapSize;
    std::vector<ref::ShadowMap> own;
    std::vector<const ref::ShadowMap*> built;
    if (builtMaps) {
        built = *builtMaps;
    } else {
        own.reserve(lights.size());
        for (const LightSample& l : lights) {
            own.push_back(
                ref::BuildShadowMap(world, l, size, scene.render.shadows.slopeBias, scene.render.shadows.pcf));
            built.push_back(&own.back());
        }
    }
    if (built.size() != lights.size()) throw std::logic_error("ShadowGeometry: a shadow map per light sample");
    std::size_t texels = 0;
    for (const ref::ShadowMap* map : built) texels += map->faces.size() * std::size_t(size) * std::size_t(size);
    mapDepth_.reserve(texels);  // one copy of each face, no regrowth
    for (std::size_t li = 0; li < lights.size(); ++li) {
        const LightSample& l = lights[li];
        const ref::ShadowMap& map = *built[li];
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

}  // namespace slr::simd
