// SPDX-License-Identifier: MIT
// Test-only: the span kernel with planted faults, for the sse2 target (baseline flags).
#include "simd/span_kernel_impl.h"
#include "tests/fuzz/faulty_kernel.h"

namespace slr::test {

template <unsigned kFaults>
static void Call(const simd::KernelParams& p, const simd::TriangleConstants& t, const simd::SpanInput* s, int n,
                 const simd::FrameView& f) {
    simd::FaultySpanKernel<kFaults>{}(xsimd::sse2{}, p, t, s, n, f);
}

simd::SpanFunction FaultyKernel(unsigned fault) {
    switch (fault) {
        case simd::kFaultDropAttenuation: return &Call<simd::kFaultDropAttenuation>;
        case simd::kFaultSpanEnd: return &Call<simd::kFaultSpanEnd>;
        case simd::kFaultNoRenormalize: return &Call<simd::kFaultNoRenormalize>;
        case simd::kFaultLaneMask: return &Call<simd::kFaultLaneMask>;
        default: return nullptr;
    }
}

}  // namespace slr::test
