/* SPDX-License-Identifier: MIT */
/* Test-only: a kernel library whose targets misbehave as kernels under test can: "crash"
 * dereferences a null pointer on the first span it is given, "hang" never returns from it,
 * "padding" writes the red plane two samples past each span's end (outside the tile when the
 * span ends at its last pixel).
 * An isolated campaign must report each as a failure of its own kind, with the case on disk,
 * and go on (tests/kernel_abi/kernel_library_test.cpp). */
#include "slr/kernel_abi.h"

SLR_KERNEL_EXPORT void misbehaving_crash(const slr_kernel_params* params, const slr_triangle* tri,
                                         const slr_span* spans, int32_t num_spans, const slr_frame* frame) {
    (void)params, (void)tri, (void)spans, (void)frame;
    if (num_spans > 0) *(volatile int*)0 = 1;
}

SLR_KERNEL_EXPORT void misbehaving_hang(const slr_kernel_params* params, const slr_triangle* tri, const slr_span* spans,
                                        int32_t num_spans, const slr_frame* frame) {
    (void)params, (void)tri, (void)spans, (void)frame;
    volatile int forever = num_spans > 0;
    while (forever) {
    }
}

SLR_KERNEL_EXPORT void misbehaving_padding(const slr_kernel_params* params, const slr_triangle* tri,
                                           const slr_span* spans, int32_t num_spans, const slr_frame* frame) {
    (void)params, (void)tri;
    if (frame->r == 0) return;
    for (int32_t s = 0; s < num_spans; ++s) frame->r[spans[s].y * frame->stride + spans[s].x1 + 1] = 1e9f;
}

static const slr_kernel_target kTargets[] = {
    {"crash", "misbehaving_crash", true, {1, 9, 5, 6, true, false}},
    {"hang", "misbehaving_hang", true, {1, 9, 5, 6, true, false}},
    {"padding", "misbehaving_padding", true, {1, 9, 5, 6, true, false}},
};
static const slr_kernel_description kDescription = {SLR_KERNEL_ABI_VERSION, "misbehaving", 3, kTargets};

SLR_KERNEL_EXPORT const slr_kernel_description* slr_kernel_describe(uint32_t host_abi_version) {
    (void)host_abi_version;
    return &kDescription;
}
