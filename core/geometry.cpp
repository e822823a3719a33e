// SPDX-License-Identifier: MIT
// Tessellation, transforms and vertex normals.
#include "core/geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_inverse.hpp>

namespace slr {

TriangleMesh TessellateSphere(const Vec3& center, double radius, int slices, int stacks, bool quads) {
    TriangleMesh mesh;
    const double pi = std::acos(-1.0);
    auto ringVertex = [&](int ring, int slice) {  // ring 1..stacks-1
        return static_cast<std::uint32_t>(1 + (ring - 1) * slices + slice % slices);
    };
    mesh.positions.push_back(center + Vec3(0, radius, 0));  // north pole
    for (int ring = 1; ring < stacks; ++ring) {
        const double theta = pi * ring / stacks;  // polar angle from +y
        for (int s = 0; s < slices; ++s) {
            const double phi = 2 * pi * s / slices;
            const Vec3 dir(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
            mesh.positions.push_back(center + radius * dir);
        }
    }
    mesh.positions.push_back(center + Vec3(0, -radius, 0));  // south pole
    const auto south = static_cast<std::uint32_t>(mesh.positions.size() - 1);
    for (int s = 0; s < slices; ++s) {
        mesh.indices.push_back({0, ringVertex(1, s), ringVertex(1, s + 1)});
        for (int ring = 1; ring + 1 < stacks; ++ring) {
            const auto a = ringVertex(ring, s), b = ringVertex(ring, s + 1);
            const auto c = ringVertex(ring + 1, s), d = ringVertex(ring + 1, s + 1);
            if (quads) {
                AddFace(mesh, {a, c, d, b});
            } else {
                mesh.indices.push_back({a, c, d});
                mesh.indices.push_back({a, d, b});
            }
        }
        mesh.indices.push_back({ringVertex(stacks - 1, s), south, ringVertex(stacks - 1, s + 1)});
    }
    return mesh;
}

TriangleMesh TessellateQuad(const std::array<Vec3, 4>& corners) {
    TriangleMesh mesh;
    mesh.positions.assign(corners.begin(), corners.end());
    mesh.indices = {{0, 1, 2}, {0, 2, 3}};
    return mesh;
}

void AddFace(TriangleMesh& mesh, const std::vector<std::uint32_t>& v) {
    if (v.size() > 3) mesh.polygons.push_back({v, std::uint32_t(mesh.indices.size())});
    for (std::size_t k = 1; k + 1 < v.size(); ++k) mesh.indices.push_back({v[0], v[k], v[k + 1]});
}

std::vector<std::vector<std::uint32_t>> MeshFaces(const TriangleMesh& mesh) {
    std::vector<std::vector<std::uint32_t>> faces;
    std::size_t next = 0;  // the next polygon, by its fan's start
    for (std::size_t i = 0; i < mesh.indices.size();) {
        if (next < mesh.polygons.size() && mesh.polygons[next].firstTriangle == i) {
            faces.push_back(mesh.polygons[next].v);
            i += mesh.polygons[next++].v.size() - 2;
        } else {
            faces.push_back({mesh.indices[i][0], mesh.indices[i][1], mesh.indices[i][2]});
            ++i;
        }
    }
    return faces;
}

void SetMeshFaces(TriangleMesh& mesh, const std::vector<std::vector<std::uint32_t>>& faces) {
    mesh.indices.clear();
    mesh.polygons.clear();
    for (const auto& f : faces) AddFace(mesh, f);
}

Vec3 NewellNormal(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& v) {
    Vec3 n(0);
    const Vec3& origin = positions[v[0]];  // (relative to a vertex: no cancellation far from 0)
    for (std::size_t k = 0; k < v.size(); ++k)
        n += glm::cross(positions[v[k]] - origin, positions[v[(k + 1) % v.size()]] - origin);
    return n;
}

namespace {
std::string Fixed(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}
}  // namespace

std::string PolygonDefect(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& v) {
    const std::size_t n = v.size();
    if (n < 3 || n > std::size_t(kMaxPolygonVertices))
        return "has " + std::to_string(n) + " vertices (3 to " + std::to_string(kMaxPolygonVertices) + ")";
    const Vec3 normal = NewellNormal(positions, v);
    double diameter = 0;
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b)
            diameter = std::max(diameter, glm::length(positions[v[a]] - positions[v[b]]));
    const double len = glm::length(normal);
    if (!(len > 1e-12 * diameter * diameter)) return "is degenerate (no area)";
    const Vec3 unit = normal / len;
    // The plane through the centroid: the vertex farthest from it is named.
    Vec3 centroid(0);
    for (auto i : v) centroid += positions[i] / double(n);
    std::size_t farthest = 0;
    double distance = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double d = std::abs(glm::dot(positions[v[k]] - centroid, unit));
        if (d > distance) farthest = k, distance = d;
    }
    if (distance > kPolygonPlanarity * diameter)
        return "is not planar (vertex " + std::to_string(farthest) + " lies off its plane by " + Fixed(distance) +
               ", more than 1e-6 of its size)";
    // Strictly convex: every corner turns left about the normal, and the turns add up to one
    // full turn (a pentagram turns left at every corner too, twice around).
    const double pi = std::acos(-1.0);
    double turned = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3 e0 = positions[v[(k + 1) % n]] - positions[v[k]];
        const Vec3 e1 = positions[v[(k + 2) % n]] - positions[v[(k + 1) % n]];
        if (glm::length(e0) == 0) return "has two vertices at one point (" + std::to_string(k) + ")";
        const double sine = glm::dot(glm::cross(e0, e1), unit), cosine = glm::dot(e0, e1);
        if (!(sine > 1e-12 * glm::length(e0) * glm::length(e1)))
            return "is not convex (it turns the wrong way or not at all at vertex " + std::to_string((k + 1) % n) + ")";
        turned += std::atan2(sine, cosine);
    }
    if (std::abs(turned - 2 * pi) > 1e-6) return "is not convex (it winds around more than once)";
    return "";
}

Vec3 FaceNormal(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = glm::cross(b - a, c - a);
    const double len = glm::length(n);
    // A relative threshold: the cross product of nearly parallel edges is pure rounding noise.
    const double scale = glm::length(b - a) * glm::length(c - a);
    if (!(len > 1e-12 * scale) || !std::isfinite(len)) return Vec3(0);
    return n / len;
}

std::vector<Vec3> AverageVertexNormals(const TriangleMesh& mesh, bool areaWeighted) {
    std::vector<Vec3> sum(mesh.positions.size(), Vec3(0));
    std::vector<char> inPolygon(mesh.indices.size(), 0);
    for (const MeshPolygon& p : mesh.polygons) {
        std::fill_n(inPolygon.begin() + p.firstTriangle, p.v.size() - 2, 1);
        const Vec3 newell = NewellNormal(mesh.positions, p.v);
        const double len = glm::length(newell);
        if (!(len > 0)) continue;
        const Vec3 contribution = areaWeighted ? 0.5 * newell : newell / len;
        for (auto v : p.v) sum[v] += contribution;
    }
    for (std::size_t i = 0; i < mesh.indices.size(); ++i) {
        if (inPolygon[i]) continue;
        const auto& t = mesh.indices[i];
        const Vec3& a = mesh.positions[t[0]];
        const Vec3& b = mesh.positions[t[1]];
        const Vec3& c = mesh.positions[t[2]];
        const Vec3 unit = FaceNormal(a, b, c);
        if (unit == Vec3(0)) continue;  // degenerate faces take no part
        const Vec3 contribution = areaWeighted ? 0.5 * glm::cross(b - a, c - a) : unit;
        for (auto v : t) sum[v] += contribution;
    }
    for (auto& n : sum) {
        const double len = glm::length(n);
        n = len > 1e-12 ? n / len : Vec3(0);
    }
    return sum;
}

WorldGeometry BuildWorldGeometry(const Scene& scene) {
    WorldGeometry world;
    for (std::size_t objectIndex = 0; objectIndex < scene.objects.size(); ++objectIndex) {
        const Object& object = scene.objects[objectIndex];
        const Mat4& m = object.transform;
        const glm::dmat3 normalMatrix = glm::inverseTranspose(glm::dmat3(m));

        TriangleMesh worldMesh;
        worldMesh.indices = object.mesh.indices;
        worldMesh.polygons = object.mesh.polygons;
        worldMesh.positions.reserve(object.mesh.positions.size());
        for (const auto& p : object.mesh.positions) worldMesh.positions.push_back(Vec3(m * Vec4(p, 1.0)));

        std::vector<Vec3> vertexNormals;
        switch (object.normals) {
            case NormalMode::kFile:
                for (const auto& n : object.mesh.normals) {
                    const Vec3 w = normalMatrix * n;
                    const double len = glm::length(w);
                    vertexNormals.push_back(len > 0 ? w / len : Vec3(0));
                }
                break;
            case NormalMode::kAverage:
            case NormalMode::kArea:
                vertexNormals = AverageVertexNormals(worldMesh, object.normals == NormalMode::kArea);
                break;
            case NormalMode::kFace:
                break;
        }

        const auto base = static_cast<std::uint32_t>(world.positions.size());
        if (object.normals != NormalMode::kFace) {
            world.positions.insert(world.positions.end(), worldMesh.positions.begin(), worldMesh.positions.end());
            world.normals.insert(world.normals.end(), vertexNormals.begin(), vertexNormals.end());
        }
        auto addVertex = [&](const Vec3& p, const Vec3& n) {
            world.positions.push_back(p);
            world.normals.push_back(n);
            return static_cast<std::uint32_t>(world.positions.size() - 1);
        };
        // Scanned polygons: each fan triangle names its polygon, whose vertices are the fan's
        // (split like a triangle's where the normal mode or a degenerate normal asks for it).
        const bool scan = scene.render.polygons == PolygonMode::kScan;
        const std::size_t firstPolygon = world.polygons.size();
        std::vector<std::int32_t> polygonOf(worldMesh.indices.size(), WorldGeometry::kNoPolygon);
        if (scan) {
            for (const MeshPolygon& p : worldMesh.polygons) {
                const auto id = std::int32_t(world.polygons.size());
                std::fill_n(polygonOf.begin() + p.firstTriangle, p.v.size() - 2, id);
                WorldGeometry::Polygon wp;
                wp.object = static_cast<int>(objectIndex);
                const Vec3 newell = NewellNormal(worldMesh.positions, p.v);
                const Vec3 face = glm::length(newell) > 0 ? newell / glm::length(newell) : Vec3(0, 0, 1);
                for (auto mv : p.v) {
                    const bool split = object.normals == NormalMode::kFace || world.normals[base + mv] == Vec3(0);
                    wp.v.push_back(split ? addVertex(worldMesh.positions[mv], face) : base + mv);
                }
                world.polygons.push_back(std::move(wp));
            }
        }
        for (std::size_t ti = 0; ti < worldMesh.indices.size(); ++ti) {
            const auto& t = worldMesh.indices[ti];
            const Vec3 face =
                FaceNormal(worldMesh.positions[t[0]], worldMesh.positions[t[1]], worldMesh.positions[t[2]]);
            if (face == Vec3(0)) {
                ++world.droppedDegenerate;
                continue;
            }
            WorldGeometry::Triangle tri;
            tri.faceNormal = face;
            tri.material = object.material;
            tri.object = static_cast<int>(objectIndex);
            tri.receiver = object.receiver;
            if (polygonOf[ti] != WorldGeometry::kNoPolygon) {
                // The polygon's own vertices at the fan's corners (v0, v_k, v_k+1).
                const WorldGeometry::Polygon& wp = world.polygons[std::size_t(polygonOf[ti])];
                const MeshPolygon& mp = worldMesh.polygons[std::size_t(polygonOf[ti]) - firstPolygon];
                const std::size_t k = ti - mp.firstTriangle + 1;
                tri.v = {wp.v[0], wp.v[k], wp.v[k + 1]};
                tri.polygon = polygonOf[ti];
            } else if (object.normals == NormalMode::kFace) {
                // Split the vertices so that each corner carries its own face's normal.
                for (int k = 0; k < 3; ++k) tri.v[k] = addVertex(worldMesh.positions[t[k]], face);
            } else {
                for (int k = 0; k < 3; ++k) tri.v[k] = base + t[k];
                // A corner whose vertex normal is degenerate falls back to the face normal.
                bool degenerateCorner = false;
                for (int k = 0; k < 3; ++k) degenerateCorner |= world.normals[tri.v[k]] == Vec3(0);
                if (degenerateCorner) {
                    for (int k = 0; k < 3; ++k) {
                        if (world.normals[tri.v[k]] == Vec3(0)) tri.v[k] = addVertex(worldMesh.positions[t[k]], face);
                    }
                }
            }
            world.triangles.push_back(tri);
        }
        world.vertexMaterial.resize(world.positions.size(), object.material);
    }
    return world;
}

std::vector<LightSample> ExpandLights(const std::vector<Light>& lights) {
    std::vector<LightSample> samples;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& light = lights[i];
        LightSample s;
        s.sourceLight = static_cast<int>(i);
        s.attenuation = light.attenuation.value_or(0.0);
        switch (light.type) {
            case LightType::kPoint:
                s.position = light.position;
                s.intensity = light.intensity;
                samples.push_back(s);
                break;
            case LightType::kDirectional:
                s.directional = true;
                s.toLight = -glm::normalize(light.direction);
                s.intensity = light.intensity;
                s.attenuation = 0;
                samples.push_back(s);
                break;
            case LightType::kArea: {
                const int n = light.samplesU, m = light.samplesV;
                s.intensity = light.intensity / double(n * m);
                for (int a = 0; a < n; ++a) {
                    for (int b = 0; b < m; ++b) {
                        s.position = light.center + ((a + 0.5) / n - 0.5) * light.u + ((b + 0.5) / m - 0.5) * light.v;
                        samples.push_back(s);
                    }
                }
                break;
            }
        }
    }
    return samples;
}

}  // namespace slr
