// SPDX-License-Identifier: MIT
// Instructions per shaded pixel of the span kernel, for callgrind (see scripts/check-instructions.sh):
// instrumentation is on only around the kernel calls, so callgrind's total is the kernel's.
//   valgrind --tool=callgrind --instr-atstart=no slr_instr_count SHADER
// SHADER: gouraud | phong1 | phong4 | phong1map (+ the peer's shadow-map lookup). The AVX2 target (valgrind hides
// AVX-512); 1024-pixel spans, each nearer than the last so that every sample passes the depth test.
#include <cstdio>
#include <cstring>

#include "benchmarks/span_fixture.h"
#include "simd/dispatch.h"
#include "simd/kernel_abi.h"
#include <valgrind/callgrind.h>

int main(int argc, char** argv) {
    using namespace slr;
    if (argc != 2) {
        std::fprintf(stderr, "usage: slr_instr_count gouraud|phong1|phong4|phong1map\n");
        return 2;
    }
    const bool gouraud = std::strcmp(argv[1], "gouraud") == 0;
    const int lights = std::strcmp(argv[1], "phong4") == 0 ? 4 : 1;
    const bool shadowMap = std::strcmp(argv[1], "phong1map") == 0;
    if (!gouraud && !shadowMap && std::strcmp(argv[1], "phong1") != 0 && lights != 4) {
        std::fprintf(stderr, "slr_instr_count: unknown shader '%s'\n", argv[1]);
        return 2;
    }
    if (!simd::Info(simd::Target::kAvx2).available) {
        std::fprintf(stderr, "slr_instr_count: this CPU has no AVX2\n");
        return 2;
    }
    constexpr int kLength = 1024, kSpans = 200;
    bench::SpanFixture f(gouraud ? simd::KernelShading::kGouraud : simd::KernelShading::kPhong, kLength, lights,
                         shadowMap);
    const simd::SpanFunction kernel = simd::GetSpanFunction(simd::Target::kAvx2);
    const simd::SpanInput span{0, 0, kLength, 0.0f, 0.0f, 1.0f / kLength, 0.0f};
    CALLGRIND_START_INSTRUMENTATION;
    for (int i = 0; i < kSpans; ++i) {
        f.tri.a0[simd::kSlotZ] = 0.5f - 1e-4f * float(i);
        f.tri.id = std::uint32_t(i);
        simd::CallSpanKernel(kernel, f.params, f.tri, &span, 1, f.frame);
    }
    CALLGRIND_STOP_INSTRUMENTATION;
    for (int x = 0; x < kLength; ++x)
        if (f.id[std::size_t(x)] != std::uint32_t(kSpans - 1)) {
            std::fprintf(stderr, "slr_instr_count: a sample failed the depth test\n");
            return 1;
        }
    std::printf("%d\n", kSpans * kLength);  // pixels shaded while instrumented
    return 0;
}
