// SPDX-License-Identifier: MIT
// The shading passes: the depth-only pass and the shading of spans, per mode.
// Part of the span kernel body (simd/span_kernel_impl.h): templates on Arch only, included
// only from simd/arch/*.cpp (docs/design.md section 6, "one target per object").
#pragma once

#include <cstdint>
#include <cstring>

#include "simd/kernel/lighting.h"
#include "simd/kernel/shadow_map_lookup.h"

namespace slr::simd::detail {

// How a shading pass finds each light's visibility, fixed per instantiation so that a frame
// without shadows pays nothing for them.
enum class Visibility : int {
    kAlways,  // no shadows
    kMaps,    // shadow-map lookup per lane
    kPlanes   // precomputed visibility planes (after a depth-only pass for volumes: shade winners)
};

// The depth-only pass (stencil shadow volumes need the scene's depth before shading): z and
// the winning triangle's id, nothing else. z is screen-linear, so no perspective variants.
template <class Arch, unsigned kFaults>
void DepthSpansT(const TriangleConstants& tri, const SpanInput* spans, int numSpans, const FrameView& frame) {
    using L = Lanes<Arch>;
    using B = typename L::F;
    using BI = typename L::I;
    constexpr int kLanes = int(B::size);
    const B lane = B::load_unaligned(LaneNumbers<Arch>::kValues);
    const B a0(tri.a0[kSlotZ]), d1(tri.d1[kSlotZ]), d2(tri.d2[kSlotZ]);
    const BI id(std::int32_t(tri.id));
    for (int si = 0; si < numSpans; ++si) {
        const SpanInput& span = spans[si];
        const std::ptrdiff_t row = span.y * frame.stride + span.x0;
        float* const outZ = frame.z + row;
        auto* const outId = reinterpret_cast<std::int32_t*>(frame.id + row);
        const int count = span.x1 - span.x0;
        const B spanB1(span.b1), spanB2(span.b2), spanDb1(span.db1), spanDb2(span.db2), end = B(float(count));
        for (int k = 0; k < count; k += kLanes) {
            const B t = B(float(k)) + lane;
            const B z = L::Fma(L::Fma(t, spanDb1, spanB1), d1, L::Fma(L::Fma(t, spanDb2, spanB2), d2, a0));
            const B stored = B::load_unaligned(outZ + k);
            const auto pass = (t < end) & ((kFaults & kFaultDepthTie) ? z <= stored : z < stored);
            if (L::None(pass)) continue;
            L::Store(outZ + k, pass, z);
            L::StoreInt(outId + k, pass, id);
        }
    }
}

// Which shadings run twin batches on a target (measured: benchmarks/span_bench.cpp).
template <class Arch>
constexpr bool TwinBatches(KernelShading shading) {
    if constexpr (Lanes<Arch>::F::size == 1) return false;  // the scalar build stays plain
    return shading != KernelShading::kGouraud;
}

template <class Arch, KernelShading kShading, bool kPerspectiveInterpolation, bool kPerspectiveCamera, bool kBlinn,
          Visibility kVisibility, unsigned kFaults>
void ShadeSpansT(const KernelParams& params, const TriangleConstants& tri, const SpanInput* spans, int numSpans,
                 const FrameView& frame) {
    using Batch = typename Lanes<Arch>::F;  // a single batch (the lambda below has its own B)
    constexpr int kBatchLanes = int(Batch::size);
    static_assert(kBatchLanes <= 16 && kBatchLanes <= kRowPadding);
    // Twin batches (two per step) where a batch's chain is long and the registers allow; a
    // span's last batch or two go single unless both halves have live lanes, so short spans
    // do no extra work. The halves read and write at most kLanes past the span (as one batch).
    constexpr bool kTwin = TwinBatches<Arch>(kShading);

    const MaterialConstants& m = params.materials[tri.material];
    const LightTable& lights = params.lights;
    // A local copy: the frame stores cannot alias it, so its fields stay in registers.
    [[maybe_unused]] const ShadowMaps maps = params.maps;
    // Projected shadows fall on receivers only; volume planes apply to every triangle.
    [[maybe_unused]] const bool planesApply = tri.receiver || !params.receiversOnly;
    // Volumes shade after a depth-only pass: where this triangle won, without a second z-test.
    [[maybe_unused]] const bool winnersOnly = params.pass == KernelPass::kShadeWinners;

    // The slots this shading reads, kept in registers across the triangle's spans (the stores
    // through float pointers below could alias them in memory, so the compiler would reload
    // them every batch otherwise).
    constexpr int kFirstVarying = FirstVaryingSlot(kShading), kLastVarying = EndVaryingSlot(kShading);
    // Phong's many other live values leave no registers for this: it broadcasts from memory
    // (measured faster).
    constexpr bool kHold = kShading == KernelShading::kGouraud;
    Batch a0[kNumSlots], d1[kNumSlots], d2[kNumSlots];
    auto hold = [&](int s) { a0[s] = Batch(tri.a0[s]), d1[s] = Batch(tri.d1[s]), d2[s] = Batch(tri.d2[s]); };
    if constexpr (kHold) {
        hold(kSlotZ);
        if constexpr (kPerspectiveInterpolation) hold(kSlotQ);
#pragma GCC unroll 16
        for (int s = kFirstVarying; s < kLastVarying; ++s) hold(s);
    }

    for (int si = 0; si < numSpans; ++si) {
        const SpanInput& span = spans[si];
        const std::ptrdiff_t row = span.y * frame.stride + span.x0;
        float* const outR = frame.r + row;
        float* const outG = frame.g + row;
        float* const outB = frame.b + row;
        float* const outZ = frame.z + row;
        std::uint32_t* const outId = frame.id + row;
        const int count = span.x1 - span.x0 + ((kFaults & kFaultSpanEnd) ? 1 : 0);
        // Locals, which the frame stores cannot alias (span's fields could be reloaded).
        const float b1Start = span.b1, b2Start = span.b2, b1Step = span.db1, b2Step = span.db2;

        // One step of kLanes (Arch) or 2 kLanes (Twin<Arch>) samples from k.
        auto batch = [&](auto laneTag, int k) __attribute__((always_inline)) {
            using A = decltype(laneTag);  // Arch or Twin<Arch>
            using L = Lanes<A>;
            using B = typename L::F;
            using BI = typename L::I;
            constexpr int kLanes = int(B::size);
            const B lane = B::load_unaligned(LaneNumbers<Arch>::kValues);
            const B spanB1(b1Start), spanB2(b2Start), spanDb1(b1Step), spanDb2(b2Step);
            const B end = B(float(count));
            const B t = B(float(k)) + lane;
            auto inSpan = t < end;
            if constexpr ((kFaults & kFaultLaneMask) != 0) inSpan = inSpan & (lane < B(float(kLanes - 1)));
            // Barycentrics of vertices 1 and 2, then every slot as a0 + b1 d1 + b2 d2.
            const B b1 = L::Fma(t, spanDb1, spanB1);
            const B b2 = L::Fma(t, spanDb2, spanB2);
            auto slot = [&](int s) {
                if constexpr (kHold)
                    return L::Fma(b1, B(d1[s]), L::Fma(b2, B(d2[s]), B(a0[s])));
                else
                    return L::Fma(b1, B(tri.d1[s]), L::Fma(b2, B(tri.d2[s]), B(tri.a0[s])));
            };

            const B z = slot(kSlotZ);
            auto pass = inSpan;
            if (kVisibility == Visibility::kPlanes && winnersOnly) {  // the depth-only pass decided
                const BI winner = BI::load_unaligned(reinterpret_cast<const std::int32_t*>(outId + k));
                pass = pass & L::IntEq(winner, BI(std::int32_t(tri.id)));
            } else if constexpr ((kFaults & kFaultDepthTie) != 0) {
                pass = pass & (z <= B::load_unaligned(outZ + k));
            } else {
                pass = pass & (z < B::load_unaligned(outZ + k));
            }
            if (L::None(pass)) return;

            B w(1.0f);
            if constexpr (kPerspectiveInterpolation) w = L::Div(B(1.0f), slot(kSlotQ));
            auto varying = [&](int s) {
                if constexpr (kPerspectiveInterpolation)
                    return slot(s) * w;
                else
                    return slot(s);
            };

            B r, g, b;
            if constexpr (kShading == KernelShading::kGouraud) {
                r = varying(kSlotColour);
                g = varying(kSlotColour + 1);
                b = varying(kSlotColour + 2);
            } else {
                const Vec3B<A> p{varying(kSlotPosition), varying(kSlotPosition + 1), varying(kSlotPosition + 2)};
                const Vec3B<A> face{B(tri.faceNormal[0]), B(tri.faceNormal[1]), B(tri.faceNormal[2])};
                Vec3B<A> n = face;
                if constexpr (kShading == KernelShading::kPhong) {
                    const Vec3B<A> ni{varying(kSlotNormal), varying(kSlotNormal + 1), varying(kSlotNormal + 2)};
                    const B len2 = Dot(ni, ni);
                    const auto degenerate = len2 == B(0.0f);  // opposite vertex normals: use the face
                    B inv = InvSqrt<A>(L::Select(degenerate, B(1.0f), len2));
                    if constexpr ((kFaults & kFaultNoRenormalize) != 0) inv = B(1.0f);
                    n = {L::Select(degenerate, face.x, ni.x * inv), L::Select(degenerate, face.y, ni.y * inv),
                         L::Select(degenerate, face.z, ni.z * inv)};
                }
                Vec3B<A> v;
                if constexpr (kPerspectiveCamera) {
                    v = Normalize<A>({B(params.eye[0]) - p.x, B(params.eye[1]) - p.y, B(params.eye[2]) - p.z});
                } else {
                    v = {B(params.viewVector[0]), B(params.viewVector[1]), B(params.viewVector[2])};
                }
                B nDotV = Dot(n, v);
                if (params.twoSided) {  // light the side facing the viewer
                    const auto away = nDotV < B(0.0f);
                    n = {L::Select(away, -n.x, n.x), L::Select(away, -n.y, n.y), L::Select(away, -n.z, n.z)};
                    nDotV = L::Select(away, -nDotV, nDotV);
                }
                auto shadowed = [&](int l, const B& attenuation) __attribute__((always_inline)) {
                    // Shadows scale the light's diffuse and specular terms by its visibility.
                    if constexpr (kVisibility == Visibility::kMaps) {
                        return attenuation * MapVisibility<A>(maps, l, p);
                    } else if constexpr (kVisibility != Visibility::kAlways) {
                        if (planesApply) return attenuation * B::load_unaligned(params.visibility[l] + row + k);
                    }
                    return attenuation;
                };
                const Vec3B<A> c = Illuminate<A, kBlinn, kFaults>(lights, m, p, n, v, nDotV, pass, shadowed);
                r = c.x, g = c.y, b = c.z;
            }

            L::Store(outR + k, pass, r);
            L::Store(outG + k, pass, g);
            L::Store(outB + k, pass, b);
            if (!(kVisibility == Visibility::kPlanes && winnersOnly)) {
                L::Store(outZ + k, pass, z);
                L::StoreInt(reinterpret_cast<std::int32_t*>(outId + k), pass, BI(std::int32_t(tri.id)));
            }
        };
        int k = 0;
        if constexpr (kTwin)
            for (; k + kBatchLanes < count; k += 2 * kBatchLanes) batch(Twin<Arch>{}, k);
        for (; k < count; k += kBatchLanes) batch(Arch{}, k);
    }
}

template <class Arch, KernelShading kShading, bool kPerspectiveInterpolation, bool kPerspectiveCamera,
          Visibility kVisibility, unsigned kFaults>
void SelectSpecular(const KernelParams& p, const TriangleConstants& t, const SpanInput* s, int n, const FrameView& f) {
    if (kShading == KernelShading::kGouraud || !p.blinn)
        ShadeSpansT<Arch, kShading, kPerspectiveInterpolation, kPerspectiveCamera, false, kVisibility, kFaults>(p, t, s,
                                                                                                                n, f);
    else
        ShadeSpansT<Arch, kShading, kPerspectiveInterpolation, kPerspectiveCamera, true, kVisibility, kFaults>(p, t, s,
                                                                                                               n, f);
}

template <class Arch, KernelShading kShading, Visibility kVisibility, unsigned kFaults>
void SelectInterpolation(const KernelParams& p, const TriangleConstants& t, const SpanInput* s, int n,
                         const FrameView& f) {
    if (p.perspectiveCamera) {
        if (p.perspectiveInterpolation)
            SelectSpecular<Arch, kShading, true, true, kVisibility, kFaults>(p, t, s, n, f);
        else
            SelectSpecular<Arch, kShading, false, true, kVisibility, kFaults>(p, t, s, n, f);
    } else {  // q = 1 everywhere: perspective interpolation is screen interpolation
        SelectSpecular<Arch, kShading, false, false, kVisibility, kFaults>(p, t, s, n, f);
    }
}

template <class Arch, KernelShading kShading, unsigned kFaults>
void SelectVisibility(const KernelParams& p, const TriangleConstants& t, const SpanInput* s, int n,
                      const FrameView& f) {
    switch (p.shadows) {
        case KernelShadows::kNone:
            SelectInterpolation<Arch, kShading, Visibility::kAlways, kFaults>(p, t, s, n, f);
            break;
        case KernelShadows::kMaps:
            SelectInterpolation<Arch, kShading, Visibility::kMaps, kFaults>(p, t, s, n, f);
            break;
        case KernelShadows::kPlanes:
            SelectInterpolation<Arch, kShading, Visibility::kPlanes, kFaults>(p, t, s, n, f);
            break;
    }
}

template <class Arch, unsigned kFaults>
void Shade(const KernelParams& params, const TriangleConstants& tri, const SpanInput* spans, int numSpans,
           const FrameView& frame) {
    if (params.pass == KernelPass::kDepthOnly) return DepthSpansT<Arch, kFaults>(tri, spans, numSpans, frame);
    switch (params.shading) {
        case KernelShading::kFlat:
            SelectVisibility<Arch, KernelShading::kFlat, kFaults>(params, tri, spans, numSpans, frame);
            break;
        case KernelShading::kGouraud:  // Gouraud has no shadows (the loader rejects them:
                                       // docs/design.md section 4)
            SelectInterpolation<Arch, KernelShading::kGouraud, Visibility::kAlways, kFaults>(params, tri, spans,
                                                                                             numSpans, frame);
            break;
        case KernelShading::kPhong:
            SelectVisibility<Arch, KernelShading::kPhong, kFaults>(params, tri, spans, numSpans, frame);
            break;
    }
}

}  // namespace slr::simd::detail
