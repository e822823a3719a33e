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

template <unsigned kFaults>
template <class Arch>
void FaultySpanKernel<kFaults>::operator()(Arch, const KernelParams& params, const TriangleConstants& tri,
                                           const SpanInput* spans, int numSpans, const FrameView& frame) const {
    detail::Shade<Arch, kFaults>(params, tri, spans, numSpans, frame);
}

}  // namespace slr::simd
