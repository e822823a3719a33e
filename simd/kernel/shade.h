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

// Spans shorter than a batch leave most of its lanes idle, and a small triangle's spans are
// all short. On AVX-512 (masked loads and stores that touch nothing outside their lanes) a
// batch is packed with the samples of several consecutive short spans: each lane keeps its
// own span's start barycentrics and its index t within that span, so that it computes what
// it would alone, bit for bit; each span is a segment of lanes, read and written at its own
// place in the planes by a masked access.
template <class Arch, KernelShading kShading>
constexpr bool PackShortSpans() {
    return std::is_base_of<xsimd::avx512f, Arch>::value && kShading != KernelShading::kGouraud;
}

template <class Arch>
struct PackedSpans {
    static constexpr int kLanes = int(Lanes<Arch>::F::size);
    alignas(64) float t[kLanes], b1[kLanes], b2[kLanes];
    float b1Step = 0, b2Step = 0;  // the spans' steps per pixel (packed spans share them)
    // Segment j: lanes [first[j], first[j] + its length), its samples at plane index
    // offset[j] + lane (its row's first sample's index minus its first lane).
    std::ptrdiff_t offset[kLanes];
    std::uint32_t bits[kLanes];  // segment j's lanes as a mask
    int segments = 0, lanes = 0;
    // Packs spans from `first` while they fit; returns how many it took (at least one).
    int Pack(const SpanInput* spans, int first, int numSpans, std::ptrdiff_t stride, int extra) {
        segments = lanes = 0;
        b1Step = spans[first].db1, b2Step = spans[first].db2;
        int si = first;
        for (; si < numSpans; ++si) {
            const SpanInput& span = spans[si];
            const int count = span.x1 - span.x0 + extra;
            if (lanes + count > kLanes || span.db1 != b1Step || span.db2 != b2Step) break;
            for (int i = 0; i < count; ++i) t[lanes + i] = float(i), b1[lanes + i] = span.b1, b2[lanes + i] = span.b2;
            offset[segments] = span.y * stride + span.x0 - lanes;
            bits[segments] = ((1u << count) - 1u) << lanes;
            ++segments;
            lanes += count;
        }
        return si - first;
    }
};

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

    // The planes' addresses as locals (stores through float pointers could alias frame's fields).
    const FrameView planes = frame;
    // Where a batch's lanes are: lanes k, k + 1, ... of one span whose first sample is at plane
    // index `row` (Contiguous), or the segments of PackedSpans.
    struct Contiguous {
        std::ptrdiff_t row;
        int k, count;
        float b1Start, b2Start, b1Step, b2Step;
    };
    constexpr int kExtra = (kFaults & kFaultSpanEnd) ? 1 : 0;

    // One step of kLanes (Arch) or 2 kLanes (Twin<Arch>) samples.
    auto batch = [&](auto laneTag, const auto& where) __attribute__((always_inline)) {
        using A = decltype(laneTag);  // Arch or Twin<Arch>
        using L = Lanes<A>;
        using B = typename L::F;
        using BI = typename L::I;
        using M = typename L::M;
        constexpr int kLanes = int(B::size);
        constexpr bool kPacked = !std::is_same_v<std::decay_t<decltype(where)>, Contiguous>;
        const B lane = B::load_unaligned(LaneNumbers<Arch>::kValues);
        const B spanDb1(where.b1Step), spanDb2(where.b2Step);
        B t, spanB1, spanB2;
        M inSpan;
        if constexpr (kPacked) {
            t = B::load_unaligned(where.t), spanB1 = B::load_unaligned(where.b1), spanB2 = B::load_unaligned(where.b2);
            inSpan = lane < B(float(where.lanes));
        } else {
            t = B(float(where.k)) + lane, spanB1 = B(where.b1Start), spanB2 = B(where.b2Start);
            inSpan = t < B(float(where.count));
        }
        if constexpr ((kFaults & kFaultLaneMask) != 0) inSpan = inSpan & (lane < B(float(kLanes - 1)));
        // The planes' lanes: a batch at the span's samples, or each segment's by a masked access
        // (PackShortSpans: AVX-512 only).
        // (Generic lambdas: the packed branches are instantiated on AVX-512 only.)
        auto load = [&](const auto* plane) __attribute__((always_inline)) {
            if constexpr (kPacked) {
                B v(0.0f);
                for (int j = 0; j < where.segments; ++j) v = L::LoadLanes(v, where.bits[j], plane + where.offset[j]);
                return v;
            } else {
                return B::load_unaligned(plane + where.row + where.k);
            }
        };
        auto loadId = [&](const auto* plane) __attribute__((always_inline)) {
            if constexpr (kPacked) {
                BI v(0);
                for (int j = 0; j < where.segments; ++j) v = L::LoadIntLanes(v, where.bits[j], plane + where.offset[j]);
                return v;
            } else {
                return BI::load_unaligned(reinterpret_cast<const std::int32_t*>(plane + where.row + where.k));
            }
        };
        auto store = [&](auto* plane, const M& mask, const B& v) __attribute__((always_inline)) {
            if constexpr (kPacked) {
                for (int j = 0; j < where.segments; ++j) L::StoreLanes(plane + where.offset[j], mask, where.bits[j], v);
            } else {
                L::Store(plane + where.row + where.k, mask, v);
            }
        };
        auto storeId = [&](auto* plane, const M& mask, const BI& v) __attribute__((always_inline)) {
            if constexpr (kPacked) {
                for (int j = 0; j < where.segments; ++j)
                    L::StoreIntLanes(plane + where.offset[j], mask, where.bits[j], v);
            } else {
                L::StoreInt(reinterpret_cast<std::int32_t*>(plane + where.row + where.k), mask, v);
            }
        };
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
            pass = pass & L::IntEq(loadId(planes.id), BI(std::int32_t(tri.id)));
        } else if constexpr ((kFaults & kFaultDepthTie) != 0) {
            pass = pass & (z <= load(planes.z));
        } else {
            pass = pass & (z < load(planes.z));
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
            if constexpr (kVisibility != Visibility::kAlways) {
                // With shadows the colour slots hold the ambient term; each light sample's term
                // is interpolated apart (as a slot: a0 + b1 d1 + b2 d2) and scaled by its
                // visibility, so a sample in a light's shadow keeps the others and the ambient.
                auto interpolated = [&](const float* c, int k) __attribute__((always_inline)) {
                    const B v = L::Fma(b1, B(c[3 + k]), L::Fma(b2, B(c[6 + k]), B(c[k])));
                    if constexpr (kPerspectiveInterpolation)
                        return v * w;
                    else
                        return v;
                };
                [[maybe_unused]] Vec3B<A> p;
                if constexpr (kVisibility == Visibility::kMaps) {  // (the set-up fills the position slots)
                    auto position = [&](int s) {
                        const B v = L::Fma(b1, B(tri.d1[s]), L::Fma(b2, B(tri.d2[s]), B(tri.a0[s])));
                        if constexpr (kPerspectiveInterpolation)
                            return v * w;
                        else
                            return v;
                    };
                    p = {position(kSlotPosition), position(kSlotPosition + 1), position(kSlotPosition + 2)};
                }
                const int numLights = lights.numDirectional + lights.numPoint;
                for (int l = 0; l < numLights; ++l) {
                    const float* c = tri.lightColours + kLightColourFloats * l;
                    B visible(1.0f);
                    if constexpr (kVisibility == Visibility::kMaps) {
                        visible = MapVisibility<A>(maps, l, p, pass);
                    } else {
                        if (planesApply) visible = load(params.visibility[l]);
                    }
                    r = L::Fma(visible, interpolated(c, 0), r);
                    g = L::Fma(visible, interpolated(c, 1), g);
                    b = L::Fma(visible, interpolated(c, 2), b);
                }
            }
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
                    return attenuation * MapVisibility<A>(maps, l, p, pass);
                } else if constexpr (kVisibility != Visibility::kAlways) {
                    if (planesApply) return attenuation * load(params.visibility[l]);
                }
                return attenuation;
            };
            const Vec3B<A> c = Illuminate<A, kBlinn, kFaults>(lights, m, p, n, v, nDotV, pass, shadowed);
            r = c.x, g = c.y, b = c.z;
        }

        store(planes.r, pass, r);
        store(planes.g, pass, g);
        store(planes.b, pass, b);
        if (!(kVisibility == Visibility::kPlanes && winnersOnly)) {
            store(planes.z, pass, z);
            storeId(planes.id, pass, BI(std::int32_t(tri.id)));
        }
    };

    [[maybe_unused]] PackedSpans<Arch> packed;
    for (int si = 0; si < numSpans;) {
        const SpanInput& span = spans[si];
        const int count = span.x1 - span.x0 + kExtra;
        if constexpr (PackShortSpans<Arch, kShading>()) {
            if (count < kBatchLanes) {  // short: with the spans after it that fit in one batch
                const int taken = packed.Pack(spans, si, numSpans, planes.stride, kExtra);
                if (taken > 1) {
                    batch(Arch{}, packed);
                    si += taken;
                    continue;
                }
            }
        }
        Contiguous where{span.y * planes.stride + span.x0, 0, count, span.b1, span.b2, span.db1, span.db2};
        if constexpr (kTwin)
            for (; where.k + kBatchLanes < count; where.k += 2 * kBatchLanes) batch(Twin<Arch>{}, where);
        for (; where.k < count; where.k += kBatchLanes) batch(Arch{}, where);
        ++si;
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
        case KernelShading::kGouraud:
            SelectVisibility<Arch, KernelShading::kGouraud, kFaults>(params, tri, spans, numSpans, frame);
            break;
        case KernelShading::kPhong:
            SelectVisibility<Arch, KernelShading::kPhong, kFaults>(params, tri, spans, numSpans, frame);
            break;
    }
}

}  // namespace slr::simd::detail
