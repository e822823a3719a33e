// SPDX-License-Identifier: MIT
// The span kernel alone, per target and span length: Gouraud, Phong with one light (the
// peer's shader) and Phong with one light and a shadow-map lookup, against the scalar one-lane
// build of the same kernel. Run with
// --benchmark_enable_random_interleaving=true --benchmark_repetitions=9 so that the targets
// alternate in one process and their ratio is stable (benchmarks/README.md).
#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "benchmarks/kernel_option.h"
#include "benchmarks/span_fixture.h"
#include "simd/dispatch.h"
#include "simd/kernel_abi.h"
#include "simd/span_kernel.h"

namespace slr::bench {
namespace {

using simd::KernelShading;

void BM_Span(benchmark::State& state, simd::Target target, KernelShading shading, bool shadowMap) {
    const int length = int(state.range(0));
    SpanFixture f(shading, length, 1, shadowMap);
    const simd::SpanFunction kernel = simd::GetSpanFunction(target);
    const simd::SpanInput span{0, 0, length, 0.0f, 0.0f, 1.0f / float(length), 0.0f};
    int step = 0;
    for (auto _ : state) {
        // Each span is nearer than the last, so every sample passes the depth test; the depth
        // row is reset every 1024 spans (0.5 - 1023e-4 stays far above float resolution).
        if (step == 1024) {
            step = 0;
            std::fill(f.z.begin(), f.z.end(), 1.0f);
        }
        f.tri.a0[simd::kSlotZ] = 0.5f - 1e-4f * float(step++);
        f.tri.id = std::uint32_t(step);
        simd::CallSpanKernel(kernel, f.params, f.tri, &span, 1, f.frame);
        benchmark::DoNotOptimize(f.r.data());
        benchmark::ClobberMemory();
    }
    // Assert that the last span shaded every one of its samples.
    for (int x = 0; x < length; ++x) {
        if (f.id[std::size_t(x)] != std::uint32_t(step)) {
            state.SkipWithError("a sample failed the depth test: the benchmark measured nothing");
            return;
        }
    }
    state.counters["px_per_s"] = benchmark::Counter(double(length), benchmark::Counter::kIsIterationInvariantRate);
    state.SetLabel(simd::Info(target).name);
}

}  // namespace
}  // namespace slr::bench

int main(int argc, char** argv) {
    using namespace slr;
    bench::LoadKernelOptions(argc, argv);  // before the targets are listed
    for (const auto& t : simd::Targets()) {
        if (!t.available) continue;
        struct Variant {
            simd::KernelShading shading;
            const char* name;
            bool shadowMap;
        };
        for (const Variant& v : {Variant{simd::KernelShading::kGouraud, "gouraud", false},
                                 Variant{simd::KernelShading::kPhong, "phong1", false},
                                 Variant{simd::KernelShading::kPhong, "phong1map", true}}) {
            benchmark::RegisterBenchmark((std::string("BM_Span/") + v.name + "/" + t.name).c_str(), bench::BM_Span,
                                         t.target, v.shading, v.shadowMap)
                ->RangeMultiplier(4)
                ->Range(1, 4096);
        }
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
