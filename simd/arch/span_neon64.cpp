// SPDX-License-Identifier: MIT
// The span kernel instantiated for xsimd::neon64 (AArch64 builds only: simd/CMakeLists.txt).
#include "simd/span_kernel_impl.h"

namespace slr::simd {
template struct TargetKernels<xsimd::neon64>;
}  // namespace slr::simd
