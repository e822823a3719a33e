// SPDX-License-Identifier: MIT
// The span kernel instantiated for xsimd::sse4_2 (compile flags: simd/CMakeLists.txt).
#include "simd/span_kernel_impl.h"

namespace slr::simd {
template struct TargetKernels<xsimd::sse4_2>;
}  // namespace slr::simd
