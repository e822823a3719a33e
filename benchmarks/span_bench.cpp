// SPDX-License-Identifier: MIT
// The span kernel alone, per target and span length: Gouraud and Phong with one light (the
// peer's shader), against the scalar one-lane build of the same kernel. Run with
// --benchmark_enable_random_interleaving=true --benchmark_repetitions=9 so that the targets
// alternate in one process and their ratio is stable (PERFORMANCE.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "simd/dispatch.h"
#include "simd/span_kernel.h"

namespace slr::bench {
namespace {

using simd::KernelShading;

struct SpanFixture {
    simd::KernelParams params;
    simd::MaterialConstants material{{0.1f, 0.1f, 0.1f}, {0.7f, 0.5f, 0.3f}, {0.4f, 0.4f, 0.4f}, 32.0f};
    std::vector<float> light = {2, 2, 3, 1, 1, 1, 0};  // x y z r g b attenuation
    simd::TriangleConstants tri{};
    std::vector<float> r, g, b, z;
    std::vector<std::uint32_t> id;
    simd::FrameView frame;

    SpanFixture(KernelShading shading, int length) {
        params.shading = shading;
        params.perspectiveCamera = true;  // V = normalize(eye - P), as the peer's shader
        params.perspectiveInterpolation = false;
        params.blinn = true;
        params.twoSided = false;
        params.eye[0] = 0, params.eye[1] = 0, params.eye[2] = 5;
        params.lights = {0, 1, &light[0], &light[1], &light[2], &light[3], &light[4], &light[5], &light[6]};
        params.materials = &material;
        // Along the span b1 runs 0..1: the position crosses the unit quad, the normal tilts
        // from (-.5,-.5,1) to (.5,.5,1), the Gouraud colour ramps.
        const float a0[simd::kNumSlots] = {0.5f, 1, -1, -1, 0, -0.5f, -0.5f, 1, 0.2f, 0.1f, 0.05f};
        const float d1[simd::kNumSlots] = {0, 0, 2, 2, 0, 1, 1, 0, 0.6f, 0.5f, 0.4f};
        for (int s = 0; s < simd::kNumSlots; ++s) tri.a0[s] = a0[s], tri.d1[s] = d1[s], tri.d2[s] = 0;
        tri.faceNormal[2] = 1;
        const std::size_t size = std::size_t(length) + simd::kRowPadding + 16;
        r.assign(size, 0), g.assign(size, 0), b.assign(size, 0), z.assign(size, 1);
        id.assign(size, 0);
        frame = {r.data(), g.data(), b.data(), z.data(), id.data(), std::ptrdiff_t(size)};
    }
};

void BM_Span(benchmark::State& state, simd::Target target, KernelShading shading) {
    const int length = int(state.range(0));
    SpanFixture f(shading, length);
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
        kernel(f.params, f.tri, &span, 1, f.frame);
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
    for (const auto& t : simd::Targets()) {
        if (!t.available) continue;
        for (auto [shading, name] : {std::pair{simd::KernelShading::kGouraud, "gouraud"},
                                     std::pair{simd::KernelShading::kPhong, "phong1"}}) {
            benchmark::RegisterBenchmark((std::string("BM_Span/") + name + "/" + t.name).c_str(), bench::BM_Span,
                                         t.target, shading)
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
