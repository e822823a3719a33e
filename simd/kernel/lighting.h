// SPDX-License-Identifier: MIT
// The textbook's lighting model on a batch of surface points: the one float implementation,
// used by the span kernel's flat and Phong samples and by Gouraud's vertex colours.
// Part of the span kernel body (simd/span_kernel_impl.h): templates on Arch only, included
// only from simd/arch/*.cpp (docs/design.md, "one target per object").
#pragma once

#include "simd/kernel/vector_math.h"

namespace slr::simd::detail {

// I = ka Ia + sum over lights where N.L > 0 of att Ip (kd N.L + ks spec), with spec the Phong
// (R.V)^n, R = 2N(N.L) - L, or the Blinn (N.H)^n, H = (L+V)/|L+V|, and att = 1/(r + l) for a
// point light with attenuation l. n and v are unit vectors and nDotV = N.V (after any
// two-sided flip: the caller's). shadowed(l, att) returns the attenuation scaled by light l's
// visibility. Lanes outside `pass` are computed but meaningless; a light that lights none of
// them is skipped. The error of every step: error_budget.h steps 4-8.
template <class A, bool kBlinn, unsigned kFaults, class Shadowed>
[[gnu::always_inline]] inline Vec3B<A> Illuminate(const LightTable& lights, const MaterialConstants& m,
                                                  const Vec3B<A>& p, const Vec3B<A>& n, const Vec3B<A>& v,
                                                  const typename Lanes<A>::F& nDotV, const typename Lanes<A>::M& pass,
                                                  const Shadowed& shadowed) {
    using L = Lanes<A>;
    using B = typename L::F;
    B r = B(m.ambient[0]);
    B g = B(m.ambient[1]);
    B b = B(m.ambient[2]);
    const int numLights = lights.numDirectional + lights.numPoint;
    for (int l = 0; l < numLights; ++l) {
        Vec3B<A> toLight;
        B attenuation(1.0f);
        if (l < lights.numDirectional) {
            toLight = {B(lights.x[l]), B(lights.y[l]), B(lights.z[l])};
        } else {
            const Vec3B<A> d{B(lights.x[l]) - p.x, B(lights.y[l]) - p.y, B(lights.z[l]) - p.z};
            const B r2 = Dot(d, d);
            const B invR = InvSqrt<A>(r2);
            toLight = {d.x * invR, d.y * invR, d.z * invR};
            if (lights.attenuation[l] > 0 && (kFaults & kFaultDropAttenuation) == 0)
                attenuation = L::Div(B(1.0f), r2 * invR + B(lights.attenuation[l]));
        }
        const B nDotL = Dot(n, toLight);
        const auto lit = nDotL > B(0.0f);
        if (L::None(lit & pass)) continue;
        B base;
        if constexpr (kBlinn) {
            const Vec3B<A> h{toLight.x + v.x, toLight.y + v.y, toLight.z + v.z};
            const B h2 = Dot(h, h);
            base = L::Select(h2 > B(0.0f), Dot(n, h) * InvSqrt<A>(h2), B(0.0f));
        } else {
            // R.V with R = 2N(N.L) - L.
            base = L::Fms(B(2.0f) * nDotL, nDotV, Dot(toLight, v));
        }
        const B spec = PowPositive<A>(base, m.n);
        attenuation = shadowed(l, attenuation);
        // Select rather than scale by 0: a light on the surface (r = 0) gives NaN lanes.
        r = L::Select(lit, L::Fma(attenuation * B(lights.r[l]), L::Fma(B(m.kd[0]), nDotL, B(m.ks[0]) * spec), r), r);
        g = L::Select(lit, L::Fma(attenuation * B(lights.g[l]), L::Fma(B(m.kd[1]), nDotL, B(m.ks[1]) * spec), g), g);
        b = L::Select(lit, L::Fma(attenuation * B(lights.b[l]), L::Fma(B(m.kd[2]), nDotL, B(m.ks[2]) * spec), b), b);
    }
    return {r, g, b};
}

}  // namespace slr::simd::detail
