// SPDX-License-Identifier: MIT
// The camera's view and projection (GLM's lookAt / perspective / ortho conventions).
#pragma once

#include "core/scene.h"

namespace slr {

// Scope: world -> clip space for one image size, and the view vector V (docs/design.md section 2).
struct CameraTransform {
    Mat4 view{1.0}, projection{1.0}, viewProjection{1.0};
    Vec3 eye{0}, forward{0, 0, -1};
    bool perspective = true;
    int width = 1, height = 1;

    // V = normalize(eye - P) for a perspective camera, -forward for an orthographic one.
    Vec3 ViewVector(const Vec3& p) const { return perspective ? glm::normalize(eye - p) : -forward; }
    // The point on the ray through screen position (sx, sy) (pixels, y down) at view depth d.
    Vec3 PointAtViewDepth(double sx, double sy, double d) const;
};

CameraTransform MakeCameraTransform(const Camera& camera, int width, int height);

}  // namespace slr
