// SPDX-License-Identifier: MIT
// Test-only entry points of the span kernel with planted faults.
#pragma once

#include "simd/dispatch.h"

namespace slr::test {

// The target the faulty kernels are built for: the baseline every CPU of the build's
// processor runs (sse2 on x86-64, neon64 on AArch64). A renderer given them runs this target.
simd::Target FaultyKernelTarget();
// That target's kernel with one planted fault (a simd::KernelFault), or null for an unknown one.
simd::SpanFunction FaultyKernel(unsigned fault);
// Gouraud's vertex lighting on that target with one planted fault (kFaultDropAttenuation or
// kFaultLaneMask), or null for another.
simd::VertexLightingFunction FaultyVertexLighting(unsigned fault);
// The tile resolve with the RGBA8 rounding planted wrong (truncation).
simd::ResolveFunction FaultyResolve();

}  // namespace slr::test
