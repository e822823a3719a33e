// SPDX-License-Identifier: MIT
// The span kernel instantiated for xsimd::avx512bw (compile flags: simd/CMakeLists.txt).
#include "simd/span_kernel_impl.h"

namespace slr::simd {
template struct TargetKernels<xsimd::avx512bw>;
}  // namespace slr::simd
