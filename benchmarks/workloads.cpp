// SPDX-License-Identifier: MIT
// Benchmark scenes.
#include "benchmarks/workloads.h"

#include <cmath>

#include "core/geometry.h"
#include "harness/io/scene_io.h"
#include "reference/raster.h"

namespace slr::bench {
namespace {

const Vec3 kPeerLights[4] = {{2, 2, 3}, {-2, 1, 3}, {0, -2, 3}, {1, 0, 4}};

void AddShadows(Scene& s, Shader shader) {
    if (shader == Shader::kPhong1Shadow) {
        s.render.shadows.method = ShadowMethod::kMap;
        s.render.shadows.mapSize = 1024;
        s.render.shadows.bias = 0.002;
        s.render.shadows.pcf = 0;
    } else if (shader == Shader::kPhong1Volume) {
        s.render.shadows.method = ShadowMethod::kVolume;
    }
}

Scene PeerBase(Shader shader) {
    Scene s;
    s.width = s.height = 1024;
    s.camera.projection = Projection::kOrthographic;
    s.camera.eye = {0, 0, 5};
    s.camera.target = {0, 0, 0};
    s.camera.height = 2;
    s.camera.nearPlane = 1;
    s.camera.farPlane = 10;
    s.ambient = Vec3(1);
    Material m;
    m.name = "peer";
    m.ka = Vec3(0.1);
    m.kd = {0.7, 0.5, 0.3};
    m.ks = Vec3(0.4);
    m.n = 32;
    s.materials = {m};
    const int lights = shader == Shader::kPhong4 ? 4 : 1;
    for (int l = 0; l < lights; ++l) {
        Light light;
        light.position = kPeerLights[l];
        s.lights.push_back(light);
    }
    s.render.shading = shader == Shader::kGouraud ? Shading::kGouraud : Shading::kPhong;
    s.render.specular = SpecularModel::kBlinn;
    s.render.cull = Cull::kBack;
    s.render.twoSided = false;
    AddShadows(s, shader);
    return s;
}

}  // namespace

const char* Name(Shader s) {
    switch (s) {
        case Shader::kGouraud:
            return "gouraud";
        case Shader::kPhong1:
            return "phong1";
        case Shader::kPhong1Shadow:
            return "phong1shadow";
        case Shader::kPhong1Volume:
            return "phong1volume";
        case Shader::kPhong4:
            return "phong4";
    }
    return "?";
}

Scene PeerQuad(Shader shader) {
    Scene s = PeerBase(shader);
    Object o;
    o.mesh.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    o.mesh.normals = {{-0.5, -0.5, 1}, {0.5, -0.5, 1}, {0.5, 0.5, 1}, {-0.5, 0.5, 1}};
    o.mesh.indices = {{0, 1, 2}, {0, 2, 3}};
    o.normals = NormalMode::kFile;
    s.objects = {o};
    return s;
}

Scene PeerQuadPolygon(Shader shader) {
    Scene s = PeerQuad(shader);
    s.objects[0].mesh.indices.clear();
    AddFace(s.objects[0].mesh, {0, 1, 2, 3});
    return s;
}

Scene PeerSphere(int stacks, int slices, Shader shader, bool quads) {
    Scene s = PeerBase(shader);
    s.camera.height = 2 / 0.98;
    Object o;
    const double pi = std::acos(-1.0);
    for (int i = 0; i <= stacks; ++i) {
        const double th = pi * i / stacks;
        for (int j = 0; j <= slices; ++j) {
            const double ph = 2 * pi * j / slices;
            // The seam's and the poles' copies exactly equal, so that the mesh is closed by
            // position (shadow volumes from its silhouette, simd/shadows.h).
            const double r = i == 0 || i == stacks ? 0.0 : std::sin(th);
            const double a = j == slices ? 0.0 : ph;
            const Vec3 p(r * std::cos(a), std::cos(th), r * std::sin(a));
            o.mesh.positions.push_back(p);
            o.mesh.normals.push_back(p);
        }
    }
    for (int i = 0; i < stacks; ++i) {
        for (int j = 0; j < slices; ++j) {
            const auto a = std::uint32_t(i * (slices + 1) + j), b = a + std::uint32_t(slices + 1);
            if (quads && i > 0 && i + 1 < stacks) {  // (the poles' rows stay triangles)
                AddFace(o.mesh, {a, a + 1, b + 1, b});
                continue;
            }
            o.mesh.indices.push_back({a, a + 1, b});
            o.mesh.indices.push_back({b, a + 1, b + 1});
        }
    }
    o.normals = NormalMode::kFile;
    s.objects = {o};
    return s;
}

Scene Cow1080p(Shader shader, const std::string& sourceDir) {
    Scene s =
        LoadSceneFile(sourceDir + (shader == Shader::kGouraud ? "/scenes/cow_gouraud.json" : "/scenes/cow_phong.json"));
    s.width = 1920;
    s.height = 1080;
    if (shader == Shader::kPhong4) {
        s.lights.resize(1);
        for (int l = 1; l < 4; ++l) {
            Light light;
            light.position = kPeerLights[l];
            light.intensity = Vec3(0.3);
            s.lights.push_back(light);
        }
    } else if (shader != Shader::kGouraud) {  // Phong-1, with or without shadows
        s.lights.resize(1);
    }
    AddShadows(s, shader);
    return s;
}

std::size_t ExactCoveredPixels(const Scene& scene) {
    const WorldGeometry world = BuildWorldGeometry(scene);
    const auto triangles =
        RunVertexStage(MakeCameraTransform(scene.camera, scene.width, scene.height), world, scene.render.cull, {});
    std::vector<char> covered(std::size_t(scene.width) * std::size_t(scene.height), 0);
    for (const auto& t : triangles) {
        const auto cov = ref::SetupCoverage(t, scene.height);
        for (int j = cov.rowBegin; j < cov.rowEnd; ++j) {
            const auto span = ref::CoveredSpan(cov, j, scene.width);
            for (int i = span.begin; i < span.end; ++i)
                covered[std::size_t(j) * std::size_t(scene.width) + std::size_t(i)] = 1;
        }
    }
    std::size_t n = 0;
    for (char c : covered) n += std::size_t(c);
    return n;
}

}  // namespace slr::bench
