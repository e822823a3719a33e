// SPDX-License-Identifier: MIT
// Runtime selection of the span kernel: decided once per renderer, never per span.
#include "simd/dispatch.h"

#include <stdexcept>

namespace slr::simd {
namespace {

template <class Arch>
void CallKernel(const KernelParams& p, const TriangleConstants& t, const SpanInput* s, int n, const FrameView& f) {
    SpanKernel{}(Arch{}, p, t, s, n, f);
}

template <class Arch>
void CallPow(const float* x, float n, float* out, int count) {
    PowKernel{}(Arch{}, x, n, out, count);
}

template <class Arch>
void CallResolve(const ResolveInput& in) {
    ResolveKernel{}(Arch{}, in);
}

}  // namespace

const std::vector<TargetInfo>& Targets() {
    static const std::vector<TargetInfo> targets = [] {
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
    }();
    return targets;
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

SpanFunction GetSpanFunction(Target target) {
    if (!Info(target).available)
        throw std::runtime_error(std::string("this CPU cannot run the ") + Info(target).name + " target");
    switch (target) {
        case Target::kAvx512: return &CallKernel<xsimd::avx512bw>;
        case Target::kAvx2: return &CallKernel<xsimd::fma3<xsimd::avx2>>;
        case Target::kSse42: return &CallKernel<xsimd::sse4_2>;
        case Target::kSse2: return &CallKernel<xsimd::sse2>;
        case Target::kScalar: return &CallKernel<ScalarArch>;
    }
    throw std::logic_error("unknown SIMD target");
}

ResolveFunction GetResolveFunction(Target target) {
    if (!Info(target).available)
        throw std::runtime_error(std::string("this CPU cannot run the ") + Info(target).name + " target");
    switch (target) {
        case Target::kAvx512: return &CallResolve<xsimd::avx512bw>;
        case Target::kAvx2: return &CallResolve<xsimd::fma3<xsimd::avx2>>;
        case Target::kSse42: return &CallResolve<xsimd::sse4_2>;
        case Target::kSse2: return &CallResolve<xsimd::sse2>;
        case Target::kScalar: return &CallResolve<ScalarArch>;
    }
    throw std::logic_error("unknown SIMD target");
}

PowFunction GetPowFunction(Target target) {
    if (!Info(target).available)
        throw std::runtime_error(std::string("this CPU cannot run the ") + Info(target).name + " target");
    switch (target) {
        case Target::kAvx512: return &CallPow<xsimd::avx512bw>;
        case Target::kAvx2: return &CallPow<xsimd::fma3<xsimd::avx2>>;
        case Target::kSse42: return &CallPow<xsimd::sse4_2>;
        case Target::kSse2: return &CallPow<xsimd::sse2>;
        case Target::kScalar: return &CallPow<ScalarArch>;
    }
    throw std::logic_error("unknown SIMD target");
}

}  // namespace slr::simd
