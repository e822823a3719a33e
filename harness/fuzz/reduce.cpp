// SPDX-License-Identifier: MIT
// The reducer: a failing case made as small as it stays failing with the same signature.
#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/geometry.h"
#include "harness/fuzz/fuzz.h"
#include "harness/fuzz/random_shapes.h"
#include "harness/io/scene_io.h"

namespace slr {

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
    auto stillFails = [&](const Scene& candidate) { return fuzzgen::IsValidScene(candidate) && fails(candidate); };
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

}  // namespace slr
