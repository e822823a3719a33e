// SPDX-License-Identifier: MIT
// Shadow-map visibility of a batch of surface points.
// Part of the span kernel body (simd/span_kernel_impl.h): templates on Arch only, included
// only from simd/arch/*.cpp (docs/design.md section 6, "one target per object").
#pragma once

#include <cstdint>

#include "simd/kernel/vector_math.h"

namespace slr::simd::detail {

// The fraction of the (2 pcf + 1)^2 shadow-map taps around P that see light sample l: P in
// texel space by its face's matrix (X/W, Y/W; depth D), nearest texel, biased compare. A cube
// map picks each lane's face by the major axis of P - light (as ref::CubeFace). Lanes outside
// `live` (not drawn) get unspecified values.
template <class Arch>
[[gnu::always_inline]] inline typename Lanes<Arch>::F MapVisibility(const ShadowMaps& maps, int l, const Vec3B<Arch>& p,
                                                                    const typename Lanes<Arch>::M& live) {
    using L = Lanes<Arch>;
    using B = typename L::F;
    using BI = typename L::I;
    BI face(maps.firstFace[l]);
    // The face matrix's rows times (P, 1): w, the texel coordinates and the depth.
    B w, sx, sy, depth;
    if (maps.cube[l]) {
        const B dx = p.x - B(maps.lightPosition[3 * l]), dy = p.y - B(maps.lightPosition[3 * l + 1]),
                dz = p.z - B(maps.lightPosition[3 * l + 2]);
        const B ax = L::Abs(dx), ay = L::Abs(dy), az = L::Abs(dz);
        const auto xMajor = (ax >= ay) & (ax >= az), yMajor = (!xMajor) & (ay >= az);
        const B local = L::Select(
            xMajor, L::Select(dx >= B(0.0f), B(0.0f), B(1.0f)),
            L::Select(yMajor, L::Select(dy >= B(0.0f), B(2.0f), B(3.0f)), L::Select(dz >= B(0.0f), B(4.0f), B(5.0f))));
        face = face + L::ToInt(local);
        // Each face the lanes see (usually one or two), its rows broadcast and selected into
        // its lanes: cheaper than gathering 16 entries per lane.
        B x(0.0f), y(0.0f);
        w = depth = B(0.0f);
        for (int f = 0; f < 6; ++f) {
            const auto on = local == B(float(f));
            if (L::None(on)) continue;
            const float* m = maps.faceMatrix + 16 * (maps.firstFace[l] + f);
            x = L::Select(on, L::Fma(B(m[0]), p.x, L::Fma(B(m[1]), p.y, L::Fma(B(m[2]), p.z, B(m[3])))), x);
            y = L::Select(on, L::Fma(B(m[4]), p.x, L::Fma(B(m[5]), p.y, L::Fma(B(m[6]), p.z, B(m[7])))), y);
            w = L::Select(on, L::Fma(B(m[8]), p.x, L::Fma(B(m[9]), p.y, L::Fma(B(m[10]), p.z, B(m[11])))), w);
            depth = L::Select(on, L::Fma(B(m[12]), p.x, L::Fma(B(m[13]), p.y, L::Fma(B(m[14]), p.z, B(m[15])))), depth);
        }
        sx = L::Div(x, w);
        sy = L::Div(y, w);
    } else {
        const float* m = maps.faceMatrix + 16 * maps.firstFace[l];
        w = L::Fma(B(m[8]), p.x, L::Fma(B(m[9]), p.y, L::Fma(B(m[10]), p.z, B(m[11]))));
        sx = L::Div(L::Fma(B(m[0]), p.x, L::Fma(B(m[1]), p.y, L::Fma(B(m[2]), p.z, B(m[3])))), w);
        sy = L::Div(L::Fma(B(m[4]), p.x, L::Fma(B(m[5]), p.y, L::Fma(B(m[6]), p.z, B(m[7])))), w);
        depth = L::Fma(B(m[12]), p.x, L::Fma(B(m[13]), p.y, L::Fma(B(m[14]), p.z, B(m[15]))));
    }
    depth = depth - B(maps.bias);
    const BI ci = L::Floor(sx), cj = L::Floor(sy);
    const BI size(maps.size), last(maps.size - 1), zero(0);
    const BI faceBase = face * BI(maps.size * maps.size);
    auto tapLit = [&](int di, int dj) __attribute__((always_inline)) {
        const BI i = L::Min(L::Max(ci + BI(di), zero), last), j = L::Min(L::Max(cj + BI(dj), zero), last);
        return depth <= L::Gather(maps.depth, faceBase + j * size + i, live);
    };
    // Behind the light's camera (w <= 0): not in this map, lit.
    const auto behind = !(w > B(0.0f));
    if (maps.pcf == 0) return L::Select(behind | tapLit(0, 0), B(1.0f), B(0.0f));  // one tap: 0 or 1
    B lit(0.0f);
    for (int dj = -maps.pcf; dj <= maps.pcf; ++dj)
        for (int di = -maps.pcf; di <= maps.pcf; ++di) lit = lit + L::Select(tapLit(di, dj), B(1.0f), B(0.0f));
    const float taps = float((2 * maps.pcf + 1) * (2 * maps.pcf + 1));
    return L::Select(behind, B(1.0f), lit * B(1.0f / taps));
}

}  // namespace slr::simd::detail
