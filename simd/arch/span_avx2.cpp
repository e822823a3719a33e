// SPDX-License-Identifier: MIT
// The span kernel instantiated for xsimd::fma3<xsimd::avx2> (compile flags: simd/CMakeLists.txt).
#include "simd/span_kernel_impl.h"

namespace slr::simd {
template struct TargetKernels<xsimd::fma3<xsimd::avx2>>;
}  // namespace slr::simd
