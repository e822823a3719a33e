// SPDX-License-Identifier: MIT
// Test-only: libslr_faulty_kernel.so, a kernel library of the C ABI whose targets are the span
// kernel with one planted fault each (tests/fuzz/faulty_span_kernel.h), so that a fault in a
// kernel that slr loads, not links, is shown caught and reduced by `slr fuzz --kernel`.
#include "slr/kernel_abi.h"
#include "tests/fuzz/faulty_span_kernel.h"

#define SLR_EXPORT_FAULT(SYMBOL, FAULT)                                                                            \
    extern "C" SLR_KERNEL_EXPORT void SYMBOL(const slr_kernel_params* p, const slr_triangle* t, const slr_span* s, \
                                             std::int32_t n, const slr_frame* f) {                                 \
        slr::test::FaultyShade<FAULT>(p, t, s, n, f);                                                              \
    }
SLR_EXPORT_FAULT(faulty_shade_span_end, slr::simd::kFaultSpanEnd)
SLR_EXPORT_FAULT(faulty_shade_lane_mask, slr::simd::kFaultLaneMask)
SLR_EXPORT_FAULT(faulty_shade_drop_attenuation, slr::simd::kFaultDropAttenuation)

extern "C" SLR_KERNEL_EXPORT const slr_kernel_description* slr_kernel_describe(std::uint32_t) {
    // slr's own arithmetic (the faults are not in it): the budget is slr's.
    static const slr_kernel_arithmetic arithmetic{1, 9, 5, 6, true, false};
    static const slr_kernel_target targets[] = {
        {"span-end", "faulty_shade_span_end", true, arithmetic},
        {"lane-mask", "faulty_shade_lane_mask", true, arithmetic},
        {"drop-attenuation", "faulty_shade_drop_attenuation", true, arithmetic},
    };
    static const slr_kernel_description description{SLR_KERNEL_ABI_VERSION, "faulty", 3, targets};
    return &description;
}
