// SPDX-License-Identifier: MIT
// Test-only: libslr_perturbed*_kernel.so, slr's span kernel (SSE2 lanes) whose divisions and
// inverse square roots are each off by the error the library declares, on the side their
// rounding went: a / b by D u, 1/sqrt(x) by E u (SLR_PERTURBED_DIVISION, _INV_SQRT: 1 and 9 as
// slr's own targets declare, or 6144 for one of them). slr's own kernels never use their
// declared errors to the full, so a budget that dropped a roundoff term of those steps would
// pass every campaign of theirs; against these it must not (docs/fuzzing.md, "A kernel at its
// declared errors"). Its pow goes through those divisions (log2's), so it declares a looser
// pow than slr's: 6 u |n log2 x| + 8 u at D = 1, 2D u |n log2 x| + 2D u beyond (its campaigns
// stay within it).
#include <cmath>
#include <cstdint>

#include "simd/kernel_abi.h"
#include "simd/span_kernel_impl.h"
#include "slr/kernel_abi.h"

#ifndef SLR_PERTURBED_NAME
#define SLR_PERTURBED_NAME "perturbed"
#define SLR_PERTURBED_DIVISION 1
#define SLR_PERTURBED_INV_SQRT 9
#endif

namespace slr::test {
namespace {
// A tag of its own: these lanes, the SSE2 instructions. (Internal, so that the kernel's
// instantiations on it stay this library's when several variants are loaded in one process.)
struct PerturbedSse2 : xsimd::sse2 {};
}  // namespace
}  // namespace slr::test

namespace slr::simd::detail {

template <>
struct Lanes<test::PerturbedSse2> : Lanes<xsimd::sse2> {
    static constexpr double kDivisionError = SLR_PERTURBED_DIVISION, kInvSqrtError = SLR_PERTURBED_INV_SQRT;  // in u
    // The float within `declared` u of `exact`, moved from it by (declared - 1/2 - 1e-3) u on
    // the side the rounding to float went (the last rounding adds at most 1/2 u).
    static float AtDeclaredError(double exact, double declared) {
        if (!std::isfinite(exact) || exact == 0) return float(exact);
        const double side = double(float(exact)) >= exact ? 1.0 : -1.0;
        return float(exact * (1 + side * (declared - 0.5 - 1e-3) * 0x1p-24));
    }
    static F Div(const F& a, const F& b) {
        alignas(16) float x[F::size], y[F::size];
        a.store_aligned(x);
        b.store_aligned(y);
        for (std::size_t i = 0; i < F::size; ++i) x[i] = AtDeclaredError(double(x[i]) / double(y[i]), kDivisionError);
        return F::load_aligned(x);
    }
    static F InvSqrt(const F& v) {
        alignas(16) float x[F::size];
        v.store_aligned(x);
        for (std::size_t i = 0; i < F::size; ++i)
            x[i] = x[i] > 0 ? AtDeclaredError(1 / std::sqrt(double(x[i])), kInvSqrtError) : 1 / std::sqrt(x[i]);
        return F::load_aligned(x);
    }
};

}  // namespace slr::simd::detail

extern "C" SLR_KERNEL_EXPORT void perturbed_shade(const slr_kernel_params* p, const slr_triangle* t, const slr_span* s,
                                                  std::int32_t n, const slr_frame* f) {
    slr::simd::SpanKernel{}(slr::test::PerturbedSse2{}, slr::simd::FromAbi(p), slr::simd::FromAbi(t),
                            slr::simd::FromAbi(s), n, slr::simd::FromAbi(f));
}

extern "C" SLR_KERNEL_EXPORT const slr_kernel_description* slr_kernel_describe(std::uint32_t) {
    constexpr float kDivision = SLR_PERTURBED_DIVISION, kInvSqrt = SLR_PERTURBED_INV_SQRT;
    static const slr_kernel_arithmetic arithmetic{
        kDivision, kInvSqrt, kDivision > 1 ? 2 * kDivision : 6, kDivision > 1 ? 2 * kDivision : 8, true, false};
    static const slr_kernel_target targets[] = {{"sse2", "perturbed_shade", true, arithmetic}};
    static const slr_kernel_description description{SLR_KERNEL_ABI_VERSION, SLR_PERTURBED_NAME, 1, targets};
    return &description;
}
