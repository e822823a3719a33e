// SPDX-License-Identifier: MIT
// The textbook's local illumination model, per RGB channel.
#pragma once

#include <vector>

#include "core/scene.h"

namespace slr::ref {

// Scope: I = Ia*ka + sum over light samples of vis * att * Ip * (kd (N.L) + ks spec), with
//   spec = (R.V)^n, R = 2N(N.L) - L     (Phong; only where R.V > 0)
//   spec = (N.H)^n, H = (L+V)/|L+V|     (Blinn; only where N.H > 0)
//   att  = 1/(r + l) for a point light with attenuation l (r = distance to the light), else 1.
// A light sample contributes nothing where N.L <= 0 (self-shadow). Does not: flip N (the caller
// applies two-sided lighting), decide visibility (the caller passes it, 1 = unshadowed).
struct LightingModel {
    Vec3 ambient{0};
    const std::vector<LightSample>* lights = nullptr;
    SpecularModel specular = SpecularModel::kPhong;
};

// N and V are unit vectors. visibility: one value in [0, 1] per light sample, or null for all 1.
Vec3 Illuminate(const LightingModel& model, const Material& material, const Vec3& position, const Vec3& normal,
                const Vec3& view, const double* visibility = nullptr);

}  // namespace slr::ref
