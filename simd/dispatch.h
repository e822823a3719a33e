// SPDX-License-Identifier: MIT
// The SIMD targets compiled in, which this CPU runs, and the span kernel entry for each.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "simd/span_kernel.h"

namespace slr::simd {

enum class Target { kScalar, kSse2, kSse42, kAvx2, kAvx512, kNeon64 };

struct TargetInfo {
    Target target;
    const char* name;      // as on the command line: scalar, sse2, sse4.2, avx2, avx512, neon64
    const char* archName;  // xsimd's: sse2, sse4.2, fma3+avx2, avx512bw, arm64+neon
    bool available;        // this CPU (CPUID on x86-64) runs it
};

// Every compiled target, best first (scalar, the one-lane build, last): on x86-64 avx512,
// avx2, sse4.2, sse2; on AArch64 neon64 (every AArch64 CPU has it).
const std::vector<TargetInfo>& Targets();
// The same targets, scalar first (the order tests list them in).
std::vector<Target> TargetsScalarFirst();
// "best | scalar | ...": the names --arch takes in this build.
std::string TargetNames();
// The best target this CPU runs.
Target BestTarget();
// "best" or a target name; nullopt for an unknown name.
std::optional<Target> ParseTarget(const std::string& name);
const TargetInfo& Info(Target target);

using SpanFunction = void (*)(const KernelParams&, const TriangleConstants&, const SpanInput*, int numSpans,
                              const FrameView&);
// The kernel of one target; throws std::runtime_error if this CPU cannot run it.
SpanFunction GetSpanFunction(Target target);

// A tile into the frame on one target (ResolveKernel); throws as GetSpanFunction.
using ResolveFunction = void (*)(const ResolveInput&);
ResolveFunction GetResolveFunction(Target target);

// Gouraud's vertex colours on one target (VertexLightingKernel); throws as GetSpanFunction.
using VertexLightingFunction = void (*)(const KernelParams&, const VertexLightingInput&);
VertexLightingFunction GetVertexLightingFunction(Target target);

// The kernel's pow(x, n) on one target (count a multiple of 16), for tests.
using PowFunction = void (*)(const float* x, float n, float* out, int count);
PowFunction GetPowFunction(Target target);

// The kernel's division, 1/sqrt, floor and truncation on one target (ArithmeticProbeKernel), for
// tests.
using ArithmeticProbeFunction = void (*)(const float* a, const float* b, float* quotient, float* invSqrt,
                                         std::int32_t* floored, std::int32_t* truncated, int count);
ArithmeticProbeFunction GetArithmeticProbeFunction(Target target);

}  // namespace slr::simd
