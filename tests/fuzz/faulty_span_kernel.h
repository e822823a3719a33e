// SPDX-License-Identifier: MIT
// Test-only: the span kernel with one planted fault on the faulty kernels' target, through the
// C ABI. Each fault's instantiation is a translation unit of its own (faulty_span_<fault>.cpp):
// a whole kernel per fault, so the build compiles them side by side.
#pragma once

#include "simd/kernel_abi.h"
#include "slr/kernel_abi.h"

#if defined(__aarch64__)
#define SLR_FAULT_ARCH xsimd::neon64
#else
#define SLR_FAULT_ARCH xsimd::sse2
#endif

namespace slr::test {

template <unsigned kFaults>
void FaultyShade(const slr_kernel_params* p, const slr_triangle* t, const slr_span* s, std::int32_t n,
                 const slr_frame* f);
#define SLR_DECLARE_FAULTY_SHADE(FAULT)                                                                           \
    template <>                                                                                                   \
    void FaultyShade<FAULT>(const slr_kernel_params* p, const slr_triangle* t, const slr_span* s, std::int32_t n, \
                            const slr_frame* f);
SLR_DECLARE_FAULTY_SHADE(simd::kFaultDropAttenuation)
SLR_DECLARE_FAULTY_SHADE(simd::kFaultSpanEnd)
SLR_DECLARE_FAULTY_SHADE(simd::kFaultNoRenormalize)
SLR_DECLARE_FAULTY_SHADE(simd::kFaultLaneMask)
SLR_DECLARE_FAULTY_SHADE(simd::kFaultDepthTie)
#undef SLR_DECLARE_FAULTY_SHADE

// In faulty_span_<fault>.cpp, after including simd/span_kernel_impl.h.
#define SLR_DEFINE_FAULTY_SHADE(FAULT)                                                                             \
    template <>                                                                                                    \
    void FaultyShade<FAULT>(const slr_kernel_params* p, const slr_triangle* t, const slr_span* s, std::int32_t n,  \
                            const slr_frame* f) {                                                                  \
        simd::FaultySpanKernel<FAULT>{}(SLR_FAULT_ARCH{}, simd::FromAbi(p), simd::FromAbi(t), simd::FromAbi(s), n, \
                                        simd::FromAbi(f));                                                         \
    }

}  // namespace slr::test
