// SPDX-License-Identifier: MIT
// Fuzzer throughput: small cases (64x64, up to 8 triangles) through every oracle on every
// target this CPU runs, as `slr fuzz` does. Counter: cases per second.
#include <benchmark/benchmark.h>

#include "harness/fuzz/fuzz.h"

namespace slr::bench {
namespace {

void BM_FuzzCase(benchmark::State& state) {
    std::vector<simd::Target> targets;
    for (const auto& t : simd::Targets())
        if (t.available) targets.push_back(t.target);
    std::uint64_t index = 0;
    std::size_t failures = 0;
    for (auto _ : state) {
        const Scene scene = GenerateFuzzCase(99, index);
        failures += CheckCase(scene, targets, {}, Metamorphic(index % 3)).Failed();
        ++index;
    }
    if (failures > 0) state.SkipWithError("a fuzz case failed: run slr fuzz --seed 99 to find it");
    state.counters["cases_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["targets"] = double(targets.size());
}
BENCHMARK(BM_FuzzCase)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace slr::bench

BENCHMARK_MAIN();
