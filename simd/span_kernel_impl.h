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

template <class Arch>
struct Vec3B {
    using B = xsimd::batch<float, Arch>;
    B x, y, z;
};

template <class Arch>
inline xsimd::batch<float, Arch> Dot(const Vec3B<Arch>& a, const Vec3B<Arch>& b) {
    return xsimd::fma(a.x, b.x, xsimd::fma(a.y, b.y, a.z * b.z));
}

// 1/sqrt(x) to ~1 ulp: the approximate rsqrt instructions (12 bits on SSE/AVX) would dominate
// the error budget, so this divides a correctly rounded sqrt.
template <class Arch>
inline xsimd::batch<float, Arch> InvSqrt(const xsimd::batch<float, Arch>& x) {
    return xsimd::batch<float, Arch>(1.0f) / xsimd::sqrt(x);
}

template <class Arch>
inline Vec3B<Arch> Normalize(const Vec3B<Arch>& v) {
    const auto inv = InvSqrt<Arch>(Dot(v, v));
    return {v.x * inv, v.y * inv, v.z * inv};
}

// pow(x, n) for x > 0 as exp2(n * log2(x)); lanes with x <= 0 give 0.
template <class Arch>
inline xsimd::batch<float, Arch> PowPositive(const xsimd::batch<float, Arch>& x, float n) {
    using B = xsimd::batch<float, Arch>;
    const auto positive = x > B(0.0f);
    const B safe = xsimd::select(positive, x, B(1.0f));
    return xsimd::select(positive, xsimd::exp2(B(n) * xsimd::log2(safe)), B(0.0f));
}

template <class Arch, KernelShading kShading, bool kPerspectiveInterpolation, bool kPerspectiveCamera,
          bool kBlinn>
void ShadeSpanT(const KernelParams& params, const TriangleConstants& tri, const SpanInput& span,
                const FrameView& frame) {
    using B = xsimd::batch<float, Arch>;
    using BI = xsimd::batch<std::int32_t, Arch>;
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
    const B lane = B::load_aligned(kIota);

    for (int k = 0; k < count; k += kLanes) {
        const B t = B(float(k)) + lane;
        const auto inSpan = t < B(float(count));
        // Barycentrics of vertices 1 and 2, then every slot as a0 + b1 d1 + b2 d2.
        const B b1 = xsimd::fma(t, B(span.db1), B(span.b1));
        const B b2 = xsimd::fma(t, B(span.db2), B(span.b2));
        auto slot = [&](int s) { return xsimd::fma(b1, B(tri.d1[s]), xsimd::fma(b2, B(tri.d2[s]), B(tri.a0[s]))); };

        const B z = slot(kSlotZ);
        const B zOld = B::load_unaligned(outZ + k);
        const auto pass = inSpan & (z < zOld);
        if (xsimd::none(pass)) continue;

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
                const B inv = InvSqrt<Arch>(xsimd::select(degenerate, B(1.0f), len2));
                n = {xsimd::select(degenerate, face.x, ni.x * inv), xsimd::select(degenerate, face.y, ni.y * inv),
                     xsimd::select(degenerate, face.z, ni.z * inv)};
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
                n = {xsimd::select(away, -n.x, n.x), xsimd::select(away, -n.y, n.y), xsimd::select(away, -n.z, n.z)};
                nDotV = xsimd::select(away, -nDotV, nDotV);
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
                if (xsimd::none(lit & pass)) continue;
                B base;
                if constexpr (kBlinn) {
                    const Vec3B<Arch> h{toLight.x + v.x, toLight.y + v.y, toLight.z + v.z};
                    const B h2 = Dot(h, h);
                    base = xsimd::select(h2 > B(0.0f), Dot(n, h) * InvSqrt<Arch>(h2), B(0.0f));
                } else {
                    // R.V with R = 2N(N.L) - L.
                    base = xsimd::fms(B(2.0f) * nDotL, nDotV, Dot(toLight, v));
                }
                const B spec = PowPositive<Arch>(base, m.n);
                const B scale = xsimd::select(lit, attenuation, B(0.0f));
                r = xsimd::fma(scale * B(lights.r[l]), xsimd::fma(B(m.kd[0]), nDotL, B(m.ks[0]) * spec), r);
                g = xsimd::fma(scale * B(lights.g[l]), xsimd::fma(B(m.kd[1]), nDotL, B(m.ks[1]) * spec), g);
                b = xsimd::fma(scale * B(lights.b[l]), xsimd::fma(B(m.kd[2]), nDotL, B(m.ks[2]) * spec), b);
            }
        }

        xsimd::select(pass, r, B::load_unaligned(outR + k)).store_unaligned(outR + k);
        xsimd::select(pass, g, B::load_unaligned(outG + k)).store_unaligned(outG + k);
        xsimd::select(pass, b, B::load_unaligned(outB + k)).store_unaligned(outB + k);
        xsimd::select(pass, z, zOld).store_unaligned(outZ + k);
        xsimd::select(pass, depth, B::load_unaligned(outDepth + k)).store_unaligned(outDepth + k);
        const BI idOld = BI::load_unaligned(reinterpret_cast<const std::int32_t*>(outId + k));
        const auto passI = xsimd::bool_cast(pass);
        xsimd::select(passI, BI(std::int32_t(tri.id)), idOld).store_unaligned(reinterpret_cast<std::int32_t*>(outId + k));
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
