// SPDX-License-Identifier: MIT
// Test-only entry points of the span kernel with planted faults.
#pragma once

#include "simd/dispatch.h"

namespace slr::test {

// The sse2 kernel with one planted fault (a simd::KernelFault), or null for an unknown one.
simd::SpanFunction FaultyKernel(unsigned fault);
// Gouraud's vertex lighting on sse2 with one planted fault (kFaultDropAttenuation or
// kFaultLaneMask), or null for another.
simd::VertexLightingFunction FaultyVertexLighting(unsigned fault);
// The tile resolve with the RGBA8 rounding planted wrong (truncation).
simd::ResolveFunction FaultyResolve();

}  // namespace slr::test
