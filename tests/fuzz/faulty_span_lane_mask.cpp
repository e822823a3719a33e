// SPDX-License-Identifier: MIT
// Test-only: the span kernel with kFaultLaneMask planted (tests/fuzz/faulty_span_kernel.h).
#include "simd/span_kernel_impl.h"
#include "tests/fuzz/faulty_span_kernel.h"

namespace slr::test {
SLR_DEFINE_FAULTY_SHADE(simd::kFaultLaneMask)
}  // namespace slr::test
