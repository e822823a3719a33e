// SPDX-License-Identifier: MIT
// Small scenes built in code for tests, and an independent model of the camera's pixel rays.
#pragma once

#include <cmath>

#include "core/camera.h"
#include "core/scene.h"

namespace slr::test {

// An orthographic camera on +z looking down -z, 2 world units high, onto 8 x 8 pixels: world
// (x, y, 0) lands at pixel ((x + 1) 4, (1 - y) 4), so at subpixel (x + 1) 1024, exactly in double
// for these coordinates.
inline CameraTransform OrthoCameraOnto8x8() {
    Camera c;
    c.projection = Projection::kOrthographic;
    c.eye = {0, 0, 5};
    c.height = 2;
    return MakeCameraTransform(c, 8, 8);
}

// A material with the given coefficients (ks grey).
inline Material MakeMaterial(Vec3 ka, Vec3 kd, double ks, double n) {
    Material m;
    m.name = "m";
    m.ka = ka;
    m.kd = kd;
    m.ks = Vec3(ks);
    m.n = n;
    return m;
}

// A scene looking at the origin through a perspective camera; lights, materials and objects
// are the caller's.
inline Scene PerspectiveScene(int width, int height, Vec3 eye, double fovYDeg, Vec3 ambient) {
    Scene s;
    s.width = width;
    s.height = height;
    s.camera.eye = eye;
    s.camera.target = {0, 0, 0};
    s.camera.fovYDeg = fovYDeg;
    s.ambient = ambient;
    return s;
}

inline Object TrianglesObject(std::vector<Vec3> positions, std::vector<std::array<std::uint32_t, 3>> indices,
                              NormalMode normals = NormalMode::kFace, std::vector<Vec3> vertexNormals = {}) {
    Object o;
    o.mesh.positions = std::move(positions);
    o.mesh.indices = std::move(indices);
    o.mesh.normals = std::move(vertexNormals);
    o.normals = normals;
    o.material = 0;
    return o;
}

// The primary ray through screen point (sx, sy) in pixels (y down), built from the camera
// definition the way POV-Ray does (docs/design.md section 5), not from the renderer's matrices.
struct Ray {
    Vec3 origin, direction;
};
inline Ray PixelRay(const Camera& c, int width, int height, double sx, double sy) {
    const Vec3 f = glm::normalize(c.target - c.eye);
    const Vec3 s = glm::normalize(glm::cross(f, c.up));
    const Vec3 u = glm::cross(s, f);
    const double x0 = sx / width - 0.5, y0 = 0.5 - sy / height;
    const double aspect = double(width) / height;
    if (c.projection == Projection::kPerspective) {
        const double t = std::tan(c.fovYDeg * std::acos(-1.0) / 360.0);
        return {c.eye, glm::normalize(f + x0 * s * (2 * t * aspect) + y0 * u * (2 * t))};
    }
    return {c.eye + x0 * s * (c.height * aspect) + y0 * u * c.height, f};
}

// Where the ray meets the plane dot(n, p) = d.
inline Vec3 Intersect(const Ray& r, const Vec3& n, double d) {
    const double t = (d - glm::dot(n, r.origin)) / glm::dot(n, r.direction);
    return r.origin + t * r.direction;
}

}  // namespace slr::test
