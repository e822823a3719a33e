/* SPDX-License-Identifier: MIT */
/* Test-only kernel libraries that are wrong in one way each (SLR_MALFORMED_KIND), written in C
 * against include/slr/kernel_abi.h alone: slr must refuse each with a one-line error naming the
 * library and the fault (tests/simd/kernel_library_test.cpp). Their shade entry draws nothing. */
#include "slr/kernel_abi.h"

#define KIND_VERSION 1    /* built for another ABI version */
#define KIND_NO_ENTRY 2   /* a target's shade entry is not exported */
#define KIND_NO_TARGETS 3 /* the description lists none */
#define KIND_TWICE 4      /* a target name twice */
#define KIND_NONE_RUNS 5  /* no target this CPU runs */

SLR_KERNEL_EXPORT void malformed_shade(const slr_kernel_params* params, const slr_triangle* tri, const slr_span* spans,
                                       int32_t num_spans, const slr_frame* frame) {
    (void)params, (void)tri, (void)spans, (void)num_spans, (void)frame;
}

static const slr_kernel_target kTargets[] = {
    {"one",
     SLR_MALFORMED_KIND == KIND_NO_ENTRY ? "not_exported_shade" : "malformed_shade",
     SLR_MALFORMED_KIND != KIND_NONE_RUNS,
     {1, 9, 5, 6, true, false}},
    {SLR_MALFORMED_KIND == KIND_TWICE ? "one" : "two",
     "malformed_shade",
     SLR_MALFORMED_KIND != KIND_NONE_RUNS,
     {0, 0, 0, 0, false, false}},
};

static const slr_kernel_description kDescription = {
    SLR_MALFORMED_KIND == KIND_VERSION ? SLR_KERNEL_ABI_VERSION + 1 : SLR_KERNEL_ABI_VERSION,
    "malformed",
    SLR_MALFORMED_KIND == KIND_NO_TARGETS ? 0 : 2,
    kTargets,
};

SLR_KERNEL_EXPORT const slr_kernel_description* slr_kernel_describe(uint32_t host_abi_version) {
    (void)host_abi_version;
    return &kDescription;
}
