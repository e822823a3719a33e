// SPDX-License-Identifier: MIT
// The span kernel body, written once on xsimd batches. Include only from simd/arch/*.cpp.
//
// Everything here is a template on Arch (ODR: an inline non-template function compiled with
// -mavx512f in one TU and without in another would be merged by the linker, docs/design.md section 6, "one target per
// object"). The floating-point error of every step is bounded in oracle/error_budget.h; change one, change the other.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

#include "simd/kernel/lanes.h"
#include "simd/kernel/resolve.h"
#include "simd/kernel/shade.h"
#include "simd/kernel/tile_spans.h"
#include "simd/kernel/vector_math.h"
#include "simd/kernel/vertex_lighting.h"
#include "simd/kernel/vertex_projection.h"
#include "simd/span_kernel.h"

namespace slr::simd {

template <class Arch>
void PowKernel::operator()(Arch, const float* x, float n, float* out, int count) const {
    using B = typename detail::Lanes<Arch>::F;
    constexpr int kLanes = int(B::size);
    for (int i = 0; i + kLanes <= count; i += kLanes)
        detail::PowPositive<Arch>(B::load_unaligned(x + i), n).store_unaligned(out + i);
}

template <class Arch>
void ArithmeticProbeKernel::operator()(Arch, const float* a, const float* b, float* quotient, float* invSqrt,
                                       std::int32_t* floored, std::int32_t* truncated, int count) const {
    using L = detail::Lanes<Arch>;
    using B = typename L::F;
    constexpr int kLanes = int(B::size);
    for (int i = 0; i + kLanes <= count; i += kLanes) {
        const B x = B::load_unaligned(a + i), y = B::load_unaligned(b + i);
        L::Div(x, y).store_unaligned(quotient + i);
        L::InvSqrt(x).store_unaligned(invSqrt + i);
        L::Floor(x).store_unaligned(floored + i);
        L::ToInt(x).store_unaligned(truncated + i);
    }
}

template <class Arch>
void LanesProbeKernel::operator()(Arch, const LanesProbeInput& in) const {
    using L = detail::Lanes<Arch>;
    using F = typename L::F;
    using I = typename L::I;
    constexpr int kLanes = int(F::size);
    *in.batchLanes = kLanes;
    for (int i = 0, batch = 0; i < in.count; i += kLanes, ++batch) {
        const F a = F::load_unaligned(in.a + i), b = F::load_unaligned(in.b + i), c = F::load_unaligned(in.c + i);
        const I ia = I::load_unaligned(in.ia + i), ib = I::load_unaligned(in.ib + i);
        const auto m = !L::IntEq(I::load_unaligned(in.mask + i), I(0));
        L::Fma(a, b, c).store_unaligned(in.fma + i);
        L::Fms(a, b, c).store_unaligned(in.fms + i);
        L::Fnma(a, b, c).store_unaligned(in.fnma + i);
        L::Gather(in.table, I::load_unaligned(in.index + i), m).store_unaligned(in.gathered + i);
        L::Abs(a).store_unaligned(in.abs + i);
        L::Min(ia, ib).store_unaligned(in.min + i);
        L::Max(ia, ib).store_unaligned(in.max + i);
        L::Select(L::IntEq(ia, ib), F(1.0f), F(0.0f)).store_unaligned(in.intEq + i);
        L::AsInt(a).store_unaligned(in.asInt + i);
        L::AsFloat(L::AsInt(a)).store_unaligned(in.bitsRoundTrip + i);
        L::ToFloat(ia).store_unaligned(in.toFloat + i);
        L::Select(m, a, b).store_unaligned(in.select + i);
        in.none[batch] = L::None(m) ? 1 : 0;
        L::Store(in.stored + i, m, a);
        L::StoreInt(in.storedInt + i, m, ia);
        L::Stream(in.streamed + i, a);
#if defined(__AVX512F__)
        if constexpr (L::kAvx512) {
            L::LoadLanes(F(-1.0f), in.bits, in.a + i).store_unaligned(in.loadedLanes + i);
            L::StoreLanes(in.storedLanes + i, m, in.bits, a);
        }
#endif
    }
    L::StreamFence();
}

template <class Arch>
void SpanKernel::operator()(Arch, const KernelParams& params, const TriangleConstants& tri, const SpanInput* spans,
                            int numSpans, const FrameView& frame) const {
    detail::Shade<Arch, kFaultNone>(params, tri, spans, numSpans, frame);
}

template <class Arch>
void TargetKernels<Arch>::Span(const KernelParams& params, const TriangleConstants& tri, const SpanInput* spans,
                               int numSpans, const FrameView& frame) {
    SpanKernel{}(Arch{}, params, tri, spans, numSpans, frame);
}
template <class Arch>
void TargetKernels<Arch>::Pow(const float* x, float n, float* out, int count) {
    PowKernel{}(Arch{}, x, n, out, count);
}
template <class Arch>
void TargetKernels<Arch>::ArithmeticProbe(const float* a, const float* b, float* quotient, float* invSqrt,
                                          std::int32_t* floored, std::int32_t* truncated, int count) {
    ArithmeticProbeKernel{}(Arch{}, a, b, quotient, invSqrt, floored, truncated, count);
}
template <class Arch>
void TargetKernels<Arch>::Resolve(const ResolveInput& in) {
    ResolveKernel{}(Arch{}, in);
}
template <class Arch>
void TargetKernels<Arch>::ClearTile(const ClearTileInput& in) {
    ClearTileKernel{}(Arch{}, in);
}
template <class Arch>
void TargetKernels<Arch>::VertexLighting(const KernelParams& params, const VertexLightingInput& in) {
    VertexLightingKernel{}(Arch{}, params, in);
}
template <class Arch>
void TargetKernels<Arch>::VertexProjection(const VertexProjectionInput& in) {
    VertexProjectionKernel{}(Arch{}, in);
}
template <class Arch>
int TargetKernels<Arch>::TileSpans(const TileSpansInput& in) {
    return TileSpansKernel{}(Arch{}, in);
}
template <class Arch>
void TargetKernels<Arch>::LanesProbe(const LanesProbeInput& in) {
    LanesProbeKernel{}(Arch{}, in);
}

template <unsigned kFaults>
template <class Arch>
void FaultySpanKernel<kFaults>::operator()(Arch, const KernelParams& params, const TriangleConstants& tri,
                                           const SpanInput* spans, int numSpans, const FrameView& frame) const {
    detail::Shade<Arch, kFaults>(params, tri, spans, numSpans, frame);
}

}  // namespace slr::simd
