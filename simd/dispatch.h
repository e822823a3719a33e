// SPDX-License-Identifier: MIT
// The SIMD targets compiled in, which this CPU runs, and the span kernel entry for each.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "simd/span_kernel.h"
#include "slr/kernel_abi.h"

namespace slr::simd {

// slr's own targets; a loaded kernel library's (simd/kernel_library.h) are numbered from
// kFirstLibrary on.
enum class Target { kScalar, kSse2, kSse42, kAvx2, kAvx512, kNeon64, kFirstLibrary = 64 };

struct TargetInfo {
    Target target;
    const char* name;  // as on the command line: scalar, sse2, sse4.2, avx2, avx512, neon64; a library's NAME:TARGET
    const char* archName;  // xsimd's: sse2, sse4.2, fma3+avx2, avx512bw, arm64+neon; a library's: its path
    bool available;        // this CPU (CPUID on x86-64) runs it
    // The arithmetic the error budget depends on, as the target declares it (slr's own:
    // SlrKernelArithmetic).
    slr_kernel_arithmetic arithmetic;
    bool library = false;  // a loaded kernel library's target (only its span kernel is its own)
};

// Every compiled target, best first (scalar, the one-lane build, last): on x86-64 avx512,
// avx2, sse4.2, sse2; on AArch64 neon64 (every AArch64 CPU has it). Then the targets of the
// kernel libraries loaded so far, each library's best first.
const std::vector<TargetInfo>& Targets();
// slr's own kernel's arithmetic on a target (the error budget's derivation: oracle/error_budget.h).
slr_kernel_arithmetic SlrKernelArithmetic(Target target);
// The same targets, scalar first (the order tests list them in).
std::vector<Target> TargetsScalarFirst();
// "best | scalar | ...": the names --arch takes in this build.
std::string TargetNames();
// The best of slr's own targets this CPU runs.
Target BestTarget();
// "best" or a target name; nullopt for an unknown name.
std::optional<Target> ParseTarget(const std::string& name);
const TargetInfo& Info(Target target);

// The span kernel of one target, through the C ABI (slr's own as any library's: call it with
// CallSpanKernel, simd/kernel_abi.h); throws std::runtime_error if this CPU cannot run it.
using SpanFunction = slr_shade_fn;
SpanFunction GetSpanFunction(Target target);

// A tile into the frame on one target (ResolveKernel); throws as GetSpanFunction. A library
// target's: slr's best target's.
using ResolveFunction = void (*)(const ResolveInput&);
ResolveFunction GetResolveFunction(Target target);

// Gouraud's vertex colours on one target (VertexLightingKernel); throws as GetSpanFunction.
// A library target's: slr's best target's (a library provides span kernels only).
using VertexLightingFunction = void (*)(const KernelParams&, const VertexLightingInput&);
VertexLightingFunction GetVertexLightingFunction(Target target);

// A tile's depth and id planes cleared on one target (ClearTileKernel); throws as
// GetSpanFunction. A library target's: slr's best target's.
using ClearTileFunction = void (*)(const ClearTileInput&);
ClearTileFunction GetClearTileFunction(Target target);

// The vertex stage's per-vertex part on one target (VertexProjectionKernel); throws as
// GetSpanFunction. A library target's: slr's best target's.
using VertexProjectionFunction = void (*)(const VertexProjectionInput&);
VertexProjectionFunction GetVertexProjectionFunction(Target target);

// A triangle's spans in a tile on one target (TileSpansKernel); throws as GetSpanFunction. A
// library target's: slr's best target's.
using TileSpansFunction = int (*)(const TileSpansInput&);
TileSpansFunction GetTileSpansFunction(Target target);

// The kernel's pow(x, n) on one target (count a multiple of 16), for tests; slr's own only.
using PowFunction = void (*)(const float* x, float n, float* out, int count);
PowFunction GetPowFunction(Target target);

// The kernel's division, 1/sqrt, floor and truncation on one target (ArithmeticProbeKernel), for
// tests.
using ArithmeticProbeFunction = void (*)(const float* a, const float* b, float* quotient, float* invSqrt,
                                         std::int32_t* floored, std::int32_t* truncated, int count);
ArithmeticProbeFunction GetArithmeticProbeFunction(Target target);
// Every other Lanes operation on one target (LanesProbeKernel), for the tests.
using LanesProbeFunction = void (*)(const LanesProbeInput& in);
LanesProbeFunction GetLanesProbeFunction(Target target);

// For simd/kernel_library.cpp: adds a library's target (name and archName copied) with its
// span kernel, after every target so far; returns its number.
Target AddLibraryTarget(const std::string& name, const std::string& path, bool available,
                        const slr_kernel_arithmetic& arithmetic, SpanFunction shade);

}  // namespace slr::simd
