// SPDX-License-Identifier: MIT
// Runtime selection of the span kernel: decided once per renderer, never per span.
#include "simd/dispatch.h"

#include <stdexcept>
#include <string>

namespace slr::simd {
namespace {

// Each kernel's entry point for one Arch (a class template, so that EntryFor can pick the
// instantiation per target).
template <class Arch>
struct SpanEntry {
    static void Call(const KernelParams& p, const TriangleConstants& t, const SpanInput* s, int n, const FrameView& f) {
        SpanKernel{}(Arch{}, p, t, s, n, f);
    }
};
template <class Arch>
struct PowEntry {
    static void Call(const float* x, float n, float* out, int count) { PowKernel{}(Arch{}, x, n, out, count); }
};
template <class Arch>
struct ArithmeticProbeEntry {
    static void Call(const float* a, const float* b, float* quotient, float* invSqrt, std::int32_t* floored,
                     std::int32_t* truncated, int count) {
        ArithmeticProbeKernel{}(Arch{}, a, b, quotient, invSqrt, floored, truncated, count);
    }
};
template <class Arch>
struct VertexLightingEntry {
    static void Call(const KernelParams& p, const VertexLightingInput& in) { VertexLightingKernel{}(Arch{}, p, in); }
};
template <class Arch>
struct ResolveEntry {
    static void Call(const ResolveInput& in) { ResolveKernel{}(Arch{}, in); }
};

// Entry<Arch>::Call for the target's Arch; throws std::runtime_error if this CPU cannot run it.
template <template <class> class Entry>
auto EntryFor(Target target) -> decltype(&Entry<ScalarArch>::Call) {
    if (!Info(target).available)
        throw std::runtime_error(std::string("this CPU cannot run the ") + Info(target).name + " target");
    switch (target) {
#if defined(__aarch64__)
        case Target::kNeon64:
            return &Entry<xsimd::neon64>::Call;
#else
        case Target::kAvx512:
            return &Entry<xsimd::avx512bw>::Call;
        case Target::kAvx2:
            return &Entry<xsimd::fma3<xsimd::avx2> >::Call;
        case Target::kSse42:
            return &Entry<xsimd::sse4_2>::Call;
        case Target::kSse2:
            return &Entry<xsimd::sse2>::Call;
#endif
        case Target::kScalar:
            return &Entry<ScalarArch>::Call;
        default:
            break;  // not compiled in: Info() has thrown already
    }
    throw std::logic_error("unknown SIMD target");
}

}  // namespace

const std::vector<TargetInfo>& Targets() {
    static const std::vector<TargetInfo> targets = [] {
#if defined(__aarch64__)
        return std::vector<TargetInfo>{
            {Target::kNeon64, "neon64", xsimd::neon64::name(), true},
            {Target::kScalar, "scalar", ScalarArch::name(), true},
        };
#else
        const auto cpu = xsimd::available_architectures();
        // x86-64 always has SSE2 (and xsimd 8.1 reads its CPUID bit from the wrong register).
        return std::vector<TargetInfo>{
            {Target::kAvx512, "avx512", xsimd::avx512bw::name(),
             bool(cpu.avx512bw && cpu.avx512dq && cpu.avx512cd && cpu.avx512f)},
            {Target::kAvx2, "avx2", xsimd::fma3<xsimd::avx2>::name(), bool(cpu.fma3_avx2 && cpu.avx2)},
            {Target::kSse42, "sse4.2", xsimd::sse4_2::name(), bool(cpu.sse4_2)},
            {Target::kSse2, "sse2", xsimd::sse2::name(), true},
            {Target::kScalar, "scalar", ScalarArch::name(), true},
        };
#endif
    }();
    return targets;
}

std::vector<Target> TargetsScalarFirst() {
    std::vector<Target> out;
    for (auto t = Targets().rbegin(); t != Targets().rend(); ++t) out.push_back(t->target);
    return out;
}

std::string TargetNames() {
    std::string names = "best";
    for (Target t : TargetsScalarFirst()) names += std::string(" | ") + Info(t).name;
    return names;
}

const TargetInfo& Info(Target target) {
    for (const auto& t : Targets())
        if (t.target == target) return t;
    throw std::logic_error("unknown SIMD target");
}

Target BestTarget() {
    for (const auto& t : Targets())
        if (t.available) return t.target;
    return Target::kSse2;
}

std::optional<Target> ParseTarget(const std::string& name) {
    if (name == "best") return BestTarget();
    for (const auto& t : Targets())
        if (name == t.name || name == t.archName) return t.target;
    return std::nullopt;
}

SpanFunction GetSpanFunction(Target target) { return EntryFor<SpanEntry>(target); }

ResolveFunction GetResolveFunction(Target target) { return EntryFor<ResolveEntry>(target); }

VertexLightingFunction GetVertexLightingFunction(Target target) { return EntryFor<VertexLightingEntry>(target); }

PowFunction GetPowFunction(Target target) { return EntryFor<PowEntry>(target); }

ArithmeticProbeFunction GetArithmeticProbeFunction(Target target) { return EntryFor<ArithmeticProbeEntry>(target); }

}  // namespace slr::simd
