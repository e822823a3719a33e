// SPDX-License-Identifier: MIT
// Tessellation, transforms and vertex normals.
#include "core/geometry.h"

#include <cmath>

#include <glm/gtc/matrix_inverse.hpp>

namespace slr {

TriangleMesh TessellateSphere(const Vec3& center, double radius, int slices, int stacks) {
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
            mesh.indices.push_back({a, c, d});
            mesh.indices.push_back({a, d, b});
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
    for (const auto& t : mesh.indices) {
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
        for (const auto& t : worldMesh.indices) {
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
            if (object.normals == NormalMode::kFace) {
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
