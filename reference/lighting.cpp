// SPDX-License-Identifier: MIT
// Ambient + Lambert + Phong/Blinn with attenuation.
#include "reference/lighting.h"

#include <cmath>

namespace slr::ref {

Vec3 Illuminate(const LightingModel& model, const Material& material, const Vec3& position, const Vec3& normal,
                const Vec3& view, const double* visibility) {
    Vec3 intensity = model.ambient * material.ka;
    const auto& lights = *model.lights;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const LightSample& light = lights[i];
        const double vis = visibility ? visibility[i] : 1.0;
        if (vis <= 0) continue;
        Vec3 toLight = light.toLight;
        double attenuation = 1;
        if (!light.directional) {
            const Vec3 d = light.position - position;
            const double r = glm::length(d);
            if (r == 0) continue;  // the light sits on the surface: no direction
            toLight = d / r;
            if (light.attenuation > 0) attenuation = 1 / (r + light.attenuation);
        }
        const double nDotL = glm::dot(normal, toLight);
        if (nDotL <= 0) continue;
        double specular = 0;
        if (model.specular == SpecularModel::kPhong) {
            const Vec3 reflected = 2 * nDotL * normal - toLight;
            const double rDotV = glm::dot(reflected, view);
            if (rDotV > 0) specular = std::pow(rDotV, material.n);
        } else {
            const Vec3 sum = toLight + view;
            const double len = glm::length(sum);
            if (len > 0) {
                const double nDotH = glm::dot(normal, sum / len);
                if (nDotH > 0) specular = std::pow(nDotH, material.n);
            }
        }
        intensity += vis * attenuation * light.intensity * (material.kd * nDotL + material.ks * specular);
    }
    return intensity;
}

}  // namespace slr::ref
