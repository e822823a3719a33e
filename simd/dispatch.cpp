// SPDX-License-Identifier: MIT
// Runtime selection of the span kernel: decided once per renderer, never per span.
#include "simd/dispatch.h"

#include <deque>
#include <stdexcept>
#include <string>

#include "simd/kernel_abi.h"

namespace slr::simd {
namespace {

// The span kernel's entry for one Arch is the C ABI's, as a library's would be.
template <class Arch>
void SpanEntry(const slr_kernel_params* p, const slr_triangle* t, const slr_span* s, std::int32_t n,
               const slr_frame* f) {
    TargetKernels<Arch>::Span(FromAbi(p), FromAbi(t), FromAbi(s), n, FromAbi(f));
}

// pick(Arch{}) for the target's Arch (an entry point of TargetKernels<Arch>); throws
// std::runtime_error if this CPU cannot run it.
template <class Pick>
auto EntryFor(Target target, Pick pick) -> decltype(pick(ScalarArch{})) {
    if (!Info(target).available)
        throw std::runtime_error(std::string("this CPU cannot run the ") + Info(target).name + " target");
    if (Info(target).library) throw std::logic_error(std::string(Info(target).name) + ": a library's target");
    switch (target) {
#if defined(__aarch64__)
        case Target::kNeon64:
            return pick(xsimd::neon64{});
#else
        case Target::kAvx512:
            return pick(xsimd::avx512bw{});
        case Target::kAvx2:
            return pick(xsimd::fma3<xsimd::avx2>{});
        case Target::kSse42:
            return pick(xsimd::sse4_2{});
        case Target::kSse2:
            return pick(xsimd::sse2{});
#endif
        case Target::kScalar:
            return pick(ScalarArch{});
        default:
            break;  // not compiled in: Info() has thrown already
    }
    throw std::logic_error("unknown SIMD target");
}

}  // namespace

// slr's own kernel's arithmetic where the error budget depends on it (oracle/error_budget.h):
// division correctly rounded (x86's divps, AArch64's fdiv, the scalar build's /), 1/sqrt by
// the estimate and Newton steps within 9u (step 4; simd/kernel/lanes.h), pow by binary
// exponentiation for integer exponents, else exp2(n log2 x) within (5 |n log2 x| + 6) u
// (step 6); a fused multiply-add where the target has one.
slr_kernel_arithmetic SlrKernelArithmetic(Target target) {
    slr_kernel_arithmetic a{};
    a.division_error = 1;
    a.inv_sqrt_error = 9;
    a.pow_log_slope = 5;
    a.pow_constant = 6;
    a.pow_integer_products = true;
    a.fused_multiply_add = target == Target::kAvx512 || target == Target::kAvx2 || target == Target::kNeon64;
    return a;
}

namespace {

struct Registry {
    std::vector<TargetInfo> targets;
    std::vector<SpanFunction> libraryShade;  // per library target, in order from kFirstLibrary
    std::deque<std::string> names;           // backing store of the library targets' names (stable)
};

Registry& TheRegistry() {
    static Registry registry = [] {
        auto own = [](Target t, const char* name, const char* archName, bool available) {
            return TargetInfo{t, name, archName, available, SlrKernelArithmetic(t), false};
        };
        Registry r;
#if defined(__aarch64__)
        r.targets = {
            own(Target::kNeon64, "neon64", xsimd::neon64::name(), true),
            own(Target::kScalar, "scalar", ScalarArch::name(), true),
        };
#else
        const auto cpu = xsimd::available_architectures();
        // x86-64 always has SSE2 (and xsimd 8.1 reads its CPUID bit from the wrong register).
        r.targets = {
            own(Target::kAvx512, "avx512", xsimd::avx512bw::name(),
                bool(cpu.avx512bw && cpu.avx512dq && cpu.avx512cd && cpu.avx512f)),
            own(Target::kAvx2, "avx2", xsimd::fma3<xsimd::avx2>::name(), bool(cpu.fma3_avx2 && cpu.avx2)),
            own(Target::kSse42, "sse4.2", xsimd::sse4_2::name(), bool(cpu.sse4_2)),
            own(Target::kSse2, "sse2", xsimd::sse2::name(), true),
            own(Target::kScalar, "scalar", ScalarArch::name(), true),
        };
#endif
        return r;
    }();
    return registry;
}

}  // namespace

const std::vector<TargetInfo>& Targets() { return TheRegistry().targets; }

Target AddLibraryTarget(const std::string& name, const std::string& path, bool available,
                        const slr_kernel_arithmetic& arithmetic, SpanFunction shade) {
    Registry& r = TheRegistry();
    const Target t = Target(int(Target::kFirstLibrary) + int(r.libraryShade.size()));
    r.names.push_back(name);
    const char* stableName = r.names.back().c_str();
    r.names.push_back(path);
    r.targets.push_back({t, stableName, r.names.back().c_str(), available, arithmetic, true});
    r.libraryShade.push_back(shade);
    return t;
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
        if (t.available && !t.library) return t.target;
    return Target::kScalar;
}

std::optional<Target> ParseTarget(const std::string& name) {
    if (name == "best") return BestTarget();
    for (const auto& t : Targets())
        if (name == t.name || name == t.archName) return t.target;
    return std::nullopt;
}

SpanFunction GetSpanFunction(Target target) {
    if (Info(target).library) {
        if (!Info(target).available)
            throw std::runtime_error(std::string("this CPU cannot run the ") + Info(target).name + " target");
        return TheRegistry().libraryShade[std::size_t(int(target) - int(Target::kFirstLibrary))];
    }
    return EntryFor(target, [](auto a) { return &SpanEntry<decltype(a)>; });
}

// A library provides the span kernel; the stages around it are slr's best target's.
ResolveFunction GetResolveFunction(Target target) {
    return EntryFor(Info(target).library ? BestTarget() : target,
                    [](auto a) { return &TargetKernels<decltype(a)>::Resolve; });
}

ClearTileFunction GetClearTileFunction(Target target) {
    return EntryFor(Info(target).library ? BestTarget() : target,
                    [](auto a) { return &TargetKernels<decltype(a)>::ClearTile; });
}

VertexProjectionFunction GetVertexProjectionFunction(Target target) {
    return EntryFor(Info(target).library ? BestTarget() : target,
                    [](auto a) { return &TargetKernels<decltype(a)>::VertexProjection; });
}

TileSpansFunction GetTileSpansFunction(Target target) {
    return EntryFor(Info(target).library ? BestTarget() : target,
                    [](auto a) { return &TargetKernels<decltype(a)>::TileSpans; });
}

VertexLightingFunction GetVertexLightingFunction(Target target) {
    return EntryFor(Info(target).library ? BestTarget() : target,
                    [](auto a) { return &TargetKernels<decltype(a)>::VertexLighting; });
}

PowFunction GetPowFunction(Target target) {
    return EntryFor(target, [](auto a) { return &TargetKernels<decltype(a)>::Pow; });
}

ArithmeticProbeFunction GetArithmeticProbeFunction(Target target) {
    return EntryFor(target, [](auto a) { return &TargetKernels<decltype(a)>::ArithmeticProbe; });
}
LanesProbeFunction GetLanesProbeFunction(Target target) {
    return EntryFor(target, [](auto a) { return &TargetKernels<decltype(a)>::LanesProbe; });
}

}  // namespace slr::simd
