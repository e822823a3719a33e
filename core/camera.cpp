// SPDX-License-Identifier: MIT
// The camera's view and projection matrices.
#include "core/camera.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace slr {

CameraTransform MakeCameraTransform(const Camera& camera, int width, int height) {
    CameraTransform t;
    t.width = width;
    t.height = height;
    t.eye = camera.eye;
    t.forward = glm::normalize(camera.target - camera.eye);
    t.perspective = camera.projection == Projection::kPerspective;
    t.view = glm::lookAt(camera.eye, camera.target, camera.up);
    const double aspect = double(width) / double(height);
    if (t.perspective) {
        t.projection = glm::perspective(glm::radians(camera.fovYDeg), aspect, camera.nearPlane, camera.farPlane);
    } else {
        const double h = camera.height / 2, w = h * aspect;
        t.projection = glm::ortho(-w, w, -h, h, camera.nearPlane, camera.farPlane);
    }
    t.viewProjection = t.projection * t.view;
    return t;
}

Vec3 CameraTransform::PointAtViewDepth(double sx, double sy, double d) const {
    const Mat4 inverse = glm::inverse(viewProjection);
    auto unproject = [&](double zNdc) {
        const Vec4 w = inverse * Vec4(2 * sx / width - 1, 1 - 2 * sy / height, zNdc, 1);
        return Vec3(w) / w.w;
    };
    if (perspective) {
        const Vec3 dir = unproject(0) - eye;
        return eye + dir * (d / glm::dot(dir, forward));
    }
    const Vec3 onNear = unproject(-1);
    return onNear + forward * (d - glm::dot(onNear - eye, forward));
}

}  // namespace slr
