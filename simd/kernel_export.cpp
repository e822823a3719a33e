// SPDX-License-Identifier: MIT
// libslr_kernel.so: slr's own span kernel as a kernel library of the C ABI
// (include/slr/kernel_abi.h), every target of this build, so that `--kernel libslr_kernel.so`
// checks the ABI's loading, description and calls against the built-in targets, which must
// give the same frames bit for bit (tests/simd/kernel_library_test.cpp).
#include <array>
#include <string>

#include "simd/dispatch.h"
#include "simd/kernel_abi.h"

namespace {

using slr::simd::FromAbi;

template <class Arch>
void Shade(const slr_kernel_params* p, const slr_triangle* t, const slr_span* s, std::int32_t n, const slr_frame* f) {
    slr::simd::TargetKernels<Arch>::Span(FromAbi(p), FromAbi(t), FromAbi(s), n, FromAbi(f));
}

}  // namespace

#define SLR_EXPORT_SHADE(SYMBOL, ARCH)                                                                             \
    extern "C" SLR_KERNEL_EXPORT void SYMBOL(const slr_kernel_params* p, const slr_triangle* t, const slr_span* s, \
                                             std::int32_t n, const slr_frame* f) {                                 \
        Shade<ARCH>(p, t, s, n, f);                                                                                \
    }
#if defined(__aarch64__)
SLR_EXPORT_SHADE(slr_shade_neon64, xsimd::neon64)
#else
SLR_EXPORT_SHADE(slr_shade_avx512, xsimd::avx512bw)
SLR_EXPORT_SHADE(slr_shade_avx2, xsimd::fma3<xsimd::avx2>)
SLR_EXPORT_SHADE(slr_shade_sse4_2, xsimd::sse4_2)
SLR_EXPORT_SHADE(slr_shade_sse2, xsimd::sse2)
#endif
SLR_EXPORT_SHADE(slr_shade_scalar, slr::simd::ScalarArch)

extern "C" SLR_KERNEL_EXPORT const slr_kernel_description* slr_kernel_describe(std::uint32_t /*host_abi_version*/) {
    // slr's own targets in its order (best first), each with the entry named after it.
    static const struct Description {
        std::array<std::string, 8> symbols;
        std::array<slr_kernel_target, 8> targets{};
        slr_kernel_description description{};
        Description() {
            int n = 0;
            for (const auto& info : slr::simd::Targets()) {
                if (info.library) continue;
                std::string symbol = std::string("slr_shade_") + info.name;
                for (char& c : symbol)
                    if (c == '.') c = '_';
                symbols[std::size_t(n)] = symbol;
                targets[std::size_t(n)] = {info.name, symbols[std::size_t(n)].c_str(), info.available, info.arithmetic};
                ++n;
            }
            description = {SLR_KERNEL_ABI_VERSION, "slr", n, targets.data()};
        }
    } d;
    return &d.description;
}
