// SPDX-License-Identifier: MIT
// The span kernel body, written once on xsimd batches. Include only from simd/arch/*.cpp.
//
// Everything here is a template on Arch (ODR: an inline non-template function compiled with
// -mavx512f in one TU and without in another would be merged by the linker, TOOLCHAIN.md §2).
// The floating-point error of every step is bounded in simd/error_budget.h; change one, change
// the other.
#pragma once

#include "simd/span_kernel.h"

namespace slr::simd {
namespace detail {

// The lane types and operations of a target. The primary template is xsimd's; the scalar
// build (simd/arch/scalar_lanes.h) specialises it with a one-lane type of the same interface.
template <class Arch>
struct Lanes {
    using F = xsimd::batch<float, Arch>;
    using I = xsimd::batch<std::int32_t, Arch>;
    using M = xsimd::batch_bool<float, Arch>;
    static F Fma(const F& a, const F& b, const F& c) { return xsimd::fma(a, b, c); }
    static F Fms(const F& a, const F& b, const F& c) { return xsimd::fms(a, b, c); }
    static F Sqrt(const F& a) { return xsimd::sqrt(a); }
    static F Exp2(const F& a) { return xsimd::exp2(a); }
    static F Log2(const F& a) { return xsimd::log2(a); }
    static F Select(const M& m, const F& a, const F& b) { return xsimd::select(m, a, b); }
    static I SelectInt(const M& m, const I& a, const I& b) { return xsimd::select(xsimd::bool_cast(m), a, b); }
    static bool None(const M& m) { return xsimd::none(m); }
};

template <class Arch>
struct Vec3B {
    using B = typename Lanes<Arch>::F;
    B x, y, z;
};

template <class Arch>
inline typename Lanes<Arch>::F Dot(const Vec3B<Arch>& a, const Vec3B<Arch>& b) {
    using L = Lanes<Arch>;
    return L::Fma(a.x, b.x, L::Fma(a.y, b.y, a.z * b.z));
}

// 1/sqrt(x) to ~1 ulp: the approximate rsqrt instructions (12 bits on SSE/AVX) would dominate
// the error budget, so this divides a correctly rounded sqrt.
template <class Arch>
inline typename Lanes<Arch>::F InvSqrt(const typename Lanes<Arch>::F& x) {
    using B = typename Lanes<Arch>::F;
    return B(1.0f) / Lanes<Arch>::Sqrt(x);
}

template <class Arch>
inline Vec3B<Arch> Normalize(const Vec3B<Arch>& v) {
    const auto inv = InvSqrt<Arch>(Dot(v, v));
    return {v.x * inv, v.y * inv, v.z * inv};
}

// pow(x, n) for x > 0 as exp2(n * log2(x)); lanes with x <= 0 give 0.
template <class Arch>
inline typename Lanes<Arch>::F PowPositive(const typename Lanes<Arch>::F& x, float n) {
    using L = Lanes<Arch>;
    using B = typename L::F;
    const auto positive = x > B(0.0f);
    const B safe = L::Select(positive, x, B(1.0f));
    return L::Select(positive, L::Exp2(B(n) * L::Log2(safe)), B(0.0f));
}

template <class Arch, KernelShading kShading, bool kPerspectiveInterpolation, bool kPerspectiveCamera,
          bool kBlinn>
void ShadeSpanT(const KernelParams& params, const TriangleConstants& tri, const SpanInput& span,
                const FrameView& frame) {
    using L = Lanes<Arch>;
    using B = typename L::F;
    using BI = typename L::I;
    constexpr int kLanes = int(B::size);
    alignas(64) static constexpr float kIota[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
    static_assert(kLanes <= 16 && kLanes <= kRowPadding);

    const std::ptrdiff_t row = span.y * frame.stride + span.x0;
    float* const outR = frame.r + row;
    float* const outG = frame.g + row;
    float* const outB = frame.b + row;
    float* const outZ = frame.z + row;
    float* const outDepth = frame.depth + row;
    std::uint32_t* const outId = frame.id + row;
    const MaterialConstants& m = params.materials[tri.material];
    const LightTable& lights = params.lights;
    const int count = span.x1 - span.x0;
    const B lane = B::load_unaligned(kIota);

    for (int k = 0; k < count; k += kLanes) {
        const B t = B(float(k)) + lane;
        const auto inSpan = t < B(float(count));
        // Barycentrics of vertices 1 and 2, then every slot as a0 + b1 d1 + b2 d2.
        const B b1 = L::Fma(t, B(span.db1), B(span.b1));
        const B b2 = L::Fma(t, B(span.db2), B(span.b2));
        auto slot = [&](int s) { return L::Fma(b1, B(tri.d1[s]), L::Fma(b2, B(tri.d2[s]), B(tri.a0[s]))); };

        const B z = slot(kSlotZ);
        const B zOld = B::load_unaligned(outZ + k);
        const auto pass = inSpan & (z < zOld);
        if (L::None(pass)) continue;

        B w(1.0f);
        if constexpr (kPerspectiveInterpolation || kPerspectiveCamera) w = B(1.0f) / slot(kSlotQ);
        B depth;
        if constexpr (kPerspectiveCamera) depth = w;
        else depth = slot(kSlotDepth);
        auto varying = [&](int s) {
            if constexpr (kPerspectiveInterpolation) return slot(s) * w;
            else return slot(s);
        };

        B r, g, b;
        if constexpr (kShading == KernelShading::kGouraud) {
            r = varying(kSlotColour);
            g = varying(kSlotColour + 1);
            b = varying(kSlotColour + 2);
        } else {
            const Vec3B<Arch> p{varying(kSlotPosition), varying(kSlotPosition + 1), varying(kSlotPosition + 2)};
            const Vec3B<Arch> face{B(tri.faceNormal[0]), B(tri.faceNormal[1]), B(tri.faceNormal[2])};
            Vec3B<Arch> n = face;
            if constexpr (kShading == KernelShading::kPhong) {
                const Vec3B<Arch> ni{varying(kSlotNormal), varying(kSlotNormal + 1), varying(kSlotNormal + 2)};
                const B len2 = Dot(ni, ni);
                const auto degenerate = len2 == B(0.0f);  // opposite vertex normals: use the face
                const B inv = InvSqrt<Arch>(L::Select(degenerate, B(1.0f), len2));
                n = {L::Select(degenerate, face.x, ni.x * inv), L::Select(degenerate, face.y, ni.y * inv),
                     L::Select(degenerate, face.z, ni.z * inv)};
            }
            Vec3B<Arch> v;
            if constexpr (kPerspectiveCamera) {
                v = Normalize<Arch>({B(params.eye[0]) - p.x, B(params.eye[1]) - p.y, B(params.eye[2]) - p.z});
            } else {
                v = {B(params.viewVector[0]), B(params.viewVector[1]), B(params.viewVector[2])};
            }
            B nDotV = Dot(n, v);
            if (params.twoSided) {  // light the side facing the viewer
                const auto away = nDotV < B(0.0f);
                n = {L::Select(away, -n.x, n.x), L::Select(away, -n.y, n.y), L::Select(away, -n.z, n.z)};
                nDotV = L::Select(away, -nDotV, nDotV);
            }
            r = B(m.ambient[0]);
            g = B(m.ambient[1]);
            b = B(m.ambient[2]);
            const int numLights = lights.numDirectional + lights.numPoint;
            for (int l = 0; l < numLights; ++l) {
                Vec3B<Arch> toLight;
                B attenuation(1.0f);
                if (l < lights.numDirectional) {
                    toLight = {B(lights.x[l]), B(lights.y[l]), B(lights.z[l])};
                } else {
                    const Vec3B<Arch> d{B(lights.x[l]) - p.x, B(lights.y[l]) - p.y, B(lights.z[l]) - p.z};
                    const B r2 = Dot(d, d);
                    const B invR = InvSqrt<Arch>(r2);
                    toLight = {d.x * invR, d.y * invR, d.z * invR};
                    if (lights.attenuation[l] > 0) attenuation = B(1.0f) / (r2 * invR + B(lights.attenuation[l]));
                }
                const B nDotL = Dot(n, toLight);
                const auto lit = nDotL > B(0.0f);
                if (L::None(lit & pass)) continue;
                B base;
                if constexpr (kBlinn) {
                    const Vec3B<Arch> h{toLight.x + v.x, toLight.y + v.y, toLight.z + v.z};
                    const B h2 = Dot(h, h);
                    base = L::Select(h2 > B(0.0f), Dot(n, h) * InvSqrt<Arch>(h2), B(0.0f));
                } else {
                    // R.V with R = 2N(N.L) - L.
                    base = L::Fms(B(2.0f) * nDotL, nDotV, Dot(toLight, v));
                }
                const B spec = PowPositive<Arch>(base, m.n);
                const B scale = L::Select(lit, attenuation, B(0.0f));
                r = L::Fma(scale * B(lights.r[l]), L::Fma(B(m.kd[0]), nDotL, B(m.ks[0]) * spec), r);
                g = L::Fma(scale * B(lights.g[l]), L::Fma(B(m.kd[1]), nDotL, B(m.ks[1]) * spec), g);
                b = L::Fma(scale * B(lights.b[l]), L::Fma(B(m.kd[2]), nDotL, B(m.ks[2]) * spec), b);
            }
        }

        L::Select(pass, r, B::load_unaligned(outR + k)).store_unaligned(outR + k);
        L::Select(pass, g, B::load_unaligned(outG + k)).store_unaligned(outG + k);
        L::Select(pass, b, B::load_unaligned(outB + k)).store_unaligned(outB + k);
        L::Select(pass, z, zOld).store_unaligned(outZ + k);
        L::Select(pass, depth, B::load_unaligned(outDepth + k)).store_unaligned(outDepth + k);
        const BI idOld = BI::load_unaligned(reinterpret_cast<const std::int32_t*>(outId + k));
        L::SelectInt(pass, BI(std::int32_t(tri.id)), idOld).store_unaligned(reinterpret_cast<std::int32_t*>(outId + k));
    }
}

template <class Arch, KernelShading kShading, bool kPerspectiveInterpolation, bool kPerspectiveCamera>
void SelectSpecular(const KernelParams& p, const TriangleConstants& t, const SpanInput& s, const FrameView& f) {
    if (kShading == KernelShading::kGouraud || !p.blinn)
        ShadeSpanT<Arch, kShading, kPerspectiveInterpolation, kPerspectiveCamera, false>(p, t, s, f);
    else
        ShadeSpanT<Arch, kShading, kPerspectiveInterpolation, kPerspectiveCamera, true>(p, t, s, f);
}

template <class Arch, KernelShading kShading>
void SelectInterpolation(const KernelParams& p, const TriangleConstants& t, const SpanInput& s, const FrameView& f) {
    if (p.perspectiveCamera) {
        if (p.perspectiveInterpolation) SelectSpecular<Arch, kShading, true, true>(p, t, s, f);
        else SelectSpecular<Arch, kShading, false, true>(p, t, s, f);
    } else {  // q = 1 everywhere: perspective interpolation is screen interpolation
        SelectSpecular<Arch, kShading, false, false>(p, t, s, f);
    }
}

}  // namespace detail

template <class Arch>
void SpanKernel::operator()(Arch, const KernelParams& params, const TriangleConstants& tri,
                            const SpanInput& span, const FrameView& frame) const {
    switch (params.shading) {
        case KernelShading::kFlat:
            detail::SelectInterpolation<Arch, KernelShading::kFlat>(params, tri, span, frame);
            break;
        case KernelShading::kGouraud:
            detail::SelectInterpolation<Arch, KernelShading::kGouraud>(params, tri, span, frame);
            break;
        case KernelShading::kPhong:
            detail::SelectInterpolation<Arch, KernelShading::kPhong>(params, tri, span, frame);
            break;
    }
}

}  // namespace slr::simd
