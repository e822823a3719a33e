// SPDX-License-Identifier: MIT
// Whole frames of the PERFORMANCE.md workloads (the llvmpipe peer's, and the 1080p cow) per
// target: vertex lighting, vertex stage, clear, spans, and with shadows their passes (map
// lookups; volumes' depth, stencil and shading passes). Counters: covered pixels and triangles
// per second; the covered pixel count is asserted against the exact coverage. Also the
// per-scene shadow set-up, shared by every target: the shadow-map pass (ref::BuildShadowMap,
// the rule that both renderers look up the same map) and the volumes' silhouette extrusion.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "benchmarks/workloads.h"
#include "reference/geometry.h"
#include "simd/renderer.h"
#include "simd/shadows.h"

namespace slr::bench {
namespace {

void BM_Frame(benchmark::State& state, Scene scene, simd::Target target, simd::FrameFormat format,
              std::size_t expectedPixels, int threads) {
    simd::Renderer renderer(scene, target, format);
    renderer.SetThreads(threads);
    simd::RenderStats stats;
    for (auto _ : state) {
        renderer.RenderFrame(&stats);
        benchmark::ClobberMemory();
    }
    const Image img = renderer.ToImage();
    std::size_t covered = 0;
    for (auto id : img.triangle) covered += id != kNoTriangle;
    if (covered != expectedPixels) {
        state.SkipWithError(("covered " + std::to_string(covered) + " pixels, expected " +
                             std::to_string(expectedPixels)).c_str());
        return;
    }
    state.counters["px_per_s"] = benchmark::Counter(double(covered), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["tri_per_s"] =
        benchmark::Counter(double(stats.screenTriangles), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["pixels"] = double(covered);
    state.counters["triangles"] = double(stats.screenTriangles);
}

// Two threads against one, alternated frame by frame in one process: the machine's drift
// (its speed moves by a third within minutes) then cancels in each pair, where two separate
// benchmarks can fall into different periods. Counters: the median of the per-pair ratios
// (speedup) and the median frame times.
void BM_ThreadScaling(benchmark::State& state, Scene scene, simd::Target target, simd::FrameFormat format) {
    simd::Renderer one(scene, target, format), two(scene, target, format);
    two.SetThreads(2);
    std::vector<double> oneMs, twoMs, ratio;
    using Clock = std::chrono::steady_clock;
    for (auto _ : state) {
        const auto t0 = Clock::now();
        one.RenderFrame();
        const auto t1 = Clock::now();
        two.RenderFrame();
        const auto t2 = Clock::now();
        benchmark::ClobberMemory();
        oneMs.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        twoMs.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
        ratio.push_back(oneMs.back() / twoMs.back());
    }
    if (one.ToImage().rgb != two.ToImage().rgb) {
        state.SkipWithError("two threads rendered another frame than one");
        return;
    }
    auto median = [](std::vector<double> v) {
        std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
        return v[v.size() / 2];
    };
    state.counters["speedup"] = median(ratio);
    state.counters["one_thread_ms"] = median(oneMs);
    state.counters["two_threads_ms"] = median(twoMs);
}

// The shadow set-up a renderer does once per scene: maps rendered from the light, or volumes
// extruded from silhouettes. Counter: occluder triangles per second.
void BM_ShadowSetUp(benchmark::State& state, Scene scene) {
    const WorldGeometry world = BuildWorldGeometry(scene);
    const std::vector<LightSample> lights = ExpandLights(scene.lights);
    std::size_t volumeTriangles = 0;
    for (auto _ : state) {
        const simd::ShadowGeometry shadows(scene, world, lights);
        volumeTriangles = shadows.volumes.empty() ? 0 : shadows.volumes[0].triangles.size();
        benchmark::DoNotOptimize(&shadows);
    }
    state.counters["tri_per_s"] =
        benchmark::Counter(double(world.triangles.size()), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["volume_triangles"] = double(volumeTriangles);
}

}  // namespace
}  // namespace slr::bench

int main(int argc, char** argv) {
    using namespace slr;
    using bench::Shader;
    struct Workload {
        std::string name;
        std::function<Scene(Shader)> make;
    };
    const std::vector<Workload> workloads = {
        {"quad", [](Shader s) { return bench::PeerQuad(s); }},
        {"sphere2k", [](Shader s) { return bench::PeerSphere(32, 32, s); }},
        {"sphere20k", [](Shader s) { return bench::PeerSphere(100, 100, s); }},
        {"sphere100k", [](Shader s) { return bench::PeerSphere(224, 224, s); }},
        {"cow1080p", [](Shader s) { return bench::Cow1080p(s, SLR_SOURCE_DIR); }},
    };
    for (const auto& w : workloads) {
        const std::size_t expected = bench::ExactCoveredPixels(w.make(Shader::kGouraud));
        for (Shader shader : {Shader::kPhong1Shadow, Shader::kPhong1Volume}) {
            const std::string name = "BM_ShadowSetUp/" + w.name + "/" + bench::Name(shader);
            benchmark::RegisterBenchmark(name.c_str(), bench::BM_ShadowSetUp, w.make(shader))
                ->Unit(benchmark::kMillisecond);
        }
        for (Shader shader : {Shader::kGouraud, Shader::kPhong1, Shader::kPhong1Shadow, Shader::kPhong1Volume,
                              Shader::kPhong4}) {
            // RGBA8 + depth, the peer's output, on every target; the float frame the cross-check
            // reads (20 bytes per pixel) on the best one.
            for (const auto& t : simd::Targets()) {
                if (!t.available) continue;
                const std::string name = "BM_Frame/" + w.name + "/" + bench::Name(shader) + "/" + t.name + "/rgba8";
                benchmark::RegisterBenchmark(name.c_str(), bench::BM_Frame, w.make(shader), t.target,
                                             simd::FrameFormat::kRgba8, expected, 1)
                    ->Unit(benchmark::kMillisecond);
            }
            const std::string name = "BM_Frame/" + w.name + "/" + bench::Name(shader) + "/" +
                                     simd::Info(simd::BestTarget()).name + "/float";
            benchmark::RegisterBenchmark(name.c_str(), bench::BM_Frame, w.make(shader), simd::BestTarget(),
                                         simd::FrameFormat::kFloat, expected, 1)
                ->Unit(benchmark::kMillisecond);
            if (w.name == "cow1080p" && shader != Shader::kPhong1Shadow && shader != Shader::kPhong1Volume) {
                // multi-core: the same frame on two threads (UseRealTime)
                benchmark::RegisterBenchmark((name + "/threads:2").c_str(), bench::BM_Frame, w.make(shader),
                                             simd::BestTarget(), simd::FrameFormat::kFloat, expected, 2)
                    ->Unit(benchmark::kMillisecond)
                    ->UseRealTime();
                benchmark::RegisterBenchmark((name + "/threads:1").c_str(), bench::BM_Frame, w.make(shader),
                                             simd::BestTarget(), simd::FrameFormat::kFloat, expected, 1)
                    ->Unit(benchmark::kMillisecond)
                    ->UseRealTime();
                for (auto format : {simd::FrameFormat::kFloat, simd::FrameFormat::kRgba8}) {
                    const std::string scaling = "BM_ThreadScaling/" + w.name + "/" + bench::Name(shader) + "/" +
                                                simd::Info(simd::BestTarget()).name +
                                                (format == simd::FrameFormat::kFloat ? "/float" : "/rgba8");
                    benchmark::RegisterBenchmark(scaling.c_str(), bench::BM_ThreadScaling, w.make(shader),
                                                 simd::BestTarget(), format)
                        ->Unit(benchmark::kMillisecond)
                        ->UseRealTime();
                }
            }
        }
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
