// SPDX-License-Identifier: MIT
// Whole frames of the workloads (benchmarks/README.md) (the llvmpipe peer's, and the 1080p cow) per
// target: vertex lighting, vertex stage, clear, spans, and with shadows their passes (map
// lookups; volumes' depth, stencil and shading passes). Counters: covered pixels and triangles
// per second; the covered pixel count is asserted against the exact coverage. Also the
// per-scene shadow set-up, shared by every target: the shadow-map pass (ref::BuildShadowMap,
// the rule that both renderers look up the same map) and the volumes' silhouette extrusion.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>

#include "benchmarks/kernel_option.h"
#include "benchmarks/workloads.h"
#include "core/geometry.h"
#include "simd/dispatch.h"
#include "simd/renderer.h"
#include "simd/shadows.h"
#include "simd/span_kernel.h"
#include "simd/worker_pool.h"
#include <pthread.h>
#include <sched.h>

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
        state.SkipWithError(
            ("covered " + std::to_string(covered) + " pixels, expected " + std::to_string(expectedPixels)).c_str());
        return;
    }
    state.counters["px_per_s"] = benchmark::Counter(double(covered), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["tri_per_s"] =
        benchmark::Counter(double(stats.screenTriangles), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["pixels"] = double(covered);
    state.counters["triangles"] = double(stats.screenTriangles);
}

// The front end alone (Renderer::RunFrontEnd: vertex lighting, the vertex stage, set-up and
// binning), in ns per world triangle, to set beside the frame's time.
void BM_FrontEnd(benchmark::State& state, Scene scene, simd::Target target) {
    simd::Renderer renderer(scene, target, simd::FrameFormat::kRgba8);
    simd::RenderStats stats;
    for (auto _ : state) {
        renderer.RunFrontEnd(&stats);
        benchmark::ClobberMemory();
    }
    std::size_t worldTriangles = 0;
    for (const Object& o : scene.objects) worldTriangles += o.mesh.indices.size();
    state.counters["triangles"] = double(stats.screenTriangles);
    state.counters["ns_per_triangle"] = benchmark::Counter(
        double(worldTriangles) * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The CPUs this process may run on.
std::vector<int> AllowedCpus() {
    cpu_set_t all;
    CPU_ZERO(&all);
    std::vector<int> cpus;
    if (sched_getaffinity(0, sizeof(all), &all) == 0)
        for (int c = 0; c < CPU_SETSIZE; ++c)
            if (CPU_ISSET(c, &all)) cpus.push_back(c);
    return cpus;
}

void PinThisThread(int cpu) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    pthread_setaffinity_np(pthread_self(), sizeof(one), &one);
}

// f() on a thread of its own pinned to the CPU (the caller waits).
template <class F>
void RunOnCpu(int cpu, const F& f) {
    std::thread pinned([&] {
        PinThisThread(cpu);
        f();
    });
    pinned.join();
}

// What two cores of this machine deliver at the moment: the same job on one thread, on each of
// two CPUs in turn, and split across two threads at once, one on each; every thread pinned, so
// that this measures the cores and not where the scheduler wakes a thread. On this shared host
// the answer moves from hour to hour (docs/performance.md), so the frame's speedup is reported
// beside it. Arithmetic: independent multiply-add chains, no memory; streaming: a
// memset far larger than the caches (glibc's non-temporal stores), the float frame's resolve
// pattern. Speedup: the two CPUs' mean one-thread time / the two threads'.
struct MachineScaling {
    static constexpr std::size_t kBytes = std::size_t(64) << 20, kSteps = 1u << 21;
    std::vector<int> cpus;  // the two to use
    std::vector<unsigned char> buffer = std::vector<unsigned char>(kBytes);

    static float Arithmetic(std::size_t steps) {
        float acc[8] = {1, 2, 3, 4, 5, 6, 7, 8};
        for (std::size_t i = 0; i < steps; ++i)
            for (float& a : acc) a = a * 0.999999f + 0.5f;
        benchmark::DoNotOptimize(acc);
        return acc[0];
    }
    template <class Part>
    double Speedup(const Part& part) {
        using Clock = std::chrono::steady_clock;
        auto seconds = [](Clock::time_point a, Clock::time_point b) {
            return std::chrono::duration<double>(b - a).count();
        };
        double alone = 0;
        for (int c : cpus)
            RunOnCpu(c, [&] {
                const auto t0 = Clock::now();
                part(0, 1);
                alone += seconds(t0, Clock::now()) / double(cpus.size());
            });
        std::atomic<int> ready{0};
        Clock::time_point start[2], end[2];
        auto half = [&](int w) {
            PinThisThread(cpus[std::size_t(w)]);
            for (++ready; ready.load() < 2;) {
            }  // start together
            start[w] = Clock::now();
            part(w, 2);
            end[w] = Clock::now();
        };
        std::thread first(half, 0), second(half, 1);  // (the caller stays unpinned)
        first.join();
        second.join();
        return alone / seconds(std::min(start[0], start[1]), std::max(end[0], end[1]));
    }
    double ArithmeticSpeedup() {
        return Speedup([](int, int n) { Arithmetic(kSteps / std::size_t(n)); });
    }
    double StreamingSpeedup() {
        return Speedup([&](int w, int n) {
            const std::size_t part = kBytes / std::size_t(n);
            std::memset(buffer.data() + part * std::size_t(w), w + 1, part);
            benchmark::ClobberMemory();
        });
    }
};

double Median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// Two threads against one, alternated in one process (A A B B ...): the machine's drift (its
// speed moves by a third within minutes) then cancels in each pair, where two separate
// benchmarks can fall into different periods. This VM's two cores are not equally fast (one
// took up to 1.35x the other's time for the same frame, one or the other, from one minute to
// the next), so the one-thread frame is drawn on each of the first two CPUs in turn, on a
// thread pinned there; the two-thread frame by the benchmark's thread on the first and the
// pool's helper on the second. Each renderer is timed on its second frame, after a frame of
// its own, as in an animation. Counters, medians of per-iteration ratios:
// - speedup: the two cores' mean one-thread time / two threads' (what an unpinned one-thread
//   frame, on either core, takes on average);
// - speedup_vs_faster_core: the faster core's one-thread time / two threads';
// - two_core_efficiency: 1 / (1/t0 + 1/t1), the time both cores together would take at their
//   one-thread speeds with nothing lost, / two threads' time;
// - core_speed_ratio: the slower core's one-thread time / the faster's;
// - speedup_first_frame: the same as speedup for each renderer's first frame, after the other's
//   (the pool's helper slept through the other frame and pays its wake-up);
// - arithmetic_speedup, streaming_speedup: the machine's own two-core speedups in the same
//   iterations (MachineScaling).
void BM_ThreadScaling(benchmark::State& state, Scene scene, simd::Target target, simd::FrameFormat format) {
    simd::Renderer one(scene, target, format), two(scene, target, format);
    two.SetThreads(2);
    std::vector<int> cpus = AllowedCpus();
    if (cpus.size() < 2) {
        state.SkipWithError("needs two CPUs (run with taskset -c A,B)");
        return;
    }
    cpus.resize(2);
    MachineScaling machine{cpus};
    // The two-thread frame on the two CPUs, one thread each: unpinned, after a pinned thread had
    // run, the pool's helper was now and then woken beside the caller and the frame drew at
    // one-thread speed (0.59 efficiency in one run).
    cpu_set_t allowed;
    sched_getaffinity(0, sizeof(allowed), &allowed);
    PinThisThread(cpus[0]);
    if (!two.PinHelpers(cpus)) {
        pthread_setaffinity_np(pthread_self(), sizeof(allowed), &allowed);
        state.SkipWithError("could not pin the pool's helper");
        return;
    }
    std::vector<double> oneMs[2], twoMs, ratio, fasterRatio, efficiency, coreRatio, firstRatio, arithmetic, streaming;
    using Clock = std::chrono::steady_clock;
    auto ms = [](Clock::time_point a, Clock::time_point b) {
        return std::chrono::duration<double, std::milli>(b - a).count();
    };
    for (auto _ : state) {
        double first[2], steady[2];
        for (int c = 0; c < 2; ++c)
            RunOnCpu(cpus[std::size_t(c)], [&] {
                const auto t0 = Clock::now();
                one.RenderFrame();
                const auto t1 = Clock::now();
                one.RenderFrame();
                const auto t2 = Clock::now();
                first[c] = ms(t0, t1), steady[c] = ms(t1, t2);
                oneMs[c].push_back(steady[c]);
            });
        const auto t3 = Clock::now();
        two.RenderFrame();
        const auto t4 = Clock::now();
        two.RenderFrame();
        const auto t5 = Clock::now();
        benchmark::ClobberMemory();
        const double twoFrame = ms(t4, t5);
        twoMs.push_back(twoFrame);
        ratio.push_back((steady[0] + steady[1]) / 2 / twoFrame);
        fasterRatio.push_back(std::min(steady[0], steady[1]) / twoFrame);
        efficiency.push_back(1 / (1 / steady[0] + 1 / steady[1]) / twoFrame);
        coreRatio.push_back(std::max(steady[0], steady[1]) / std::min(steady[0], steady[1]));
        firstRatio.push_back((first[0] + first[1]) / 2 / ms(t3, t4));
        state.PauseTiming();
        arithmetic.push_back(machine.ArithmeticSpeedup());
        streaming.push_back(machine.StreamingSpeedup());
        state.ResumeTiming();
    }
    pthread_setaffinity_np(pthread_self(), sizeof(allowed), &allowed);
    if (one.ToImage().rgb != two.ToImage().rgb) {
        state.SkipWithError("two threads rendered another frame than one");
        return;
    }
    state.counters["speedup"] = Median(ratio);
    state.counters["speedup_vs_faster_core"] = Median(fasterRatio);
    state.counters["two_core_efficiency"] = Median(efficiency);
    state.counters["core_speed_ratio"] = Median(coreRatio);
    state.counters["speedup_first_frame"] = Median(firstRatio);
    state.counters["one_thread_ms_cpu" + std::to_string(cpus[0])] = Median(oneMs[0]);
    state.counters["one_thread_ms_cpu" + std::to_string(cpus[1])] = Median(oneMs[1]);
    state.counters["two_threads_ms"] = Median(twoMs);
    state.counters["arithmetic_speedup"] = Median(arithmetic);
    state.counters["streaming_speedup"] = Median(streaming);
}

// The shadow set-up a renderer does once per scene: maps rendered from the light, or volumes
// extruded from silhouettes. Counter: occluder triangles per second.
// The RGBA8 resolve alone (the best target's ResolveKernel): a 1024² frame (rows as the
// renderer pads them) written tile by tile from one covered tile's planes, for tiles `side` px
// a side. Its streaming stores reach the memory's full write rate only in rows of about 512
// bytes or more, which is why tiles are 128 px by default (simd/renderer.h). Counter: bytes of
// frame (RGBA8 + depth) per second.
void BM_Resolve(benchmark::State& state, int side) {
    constexpr int kSize = 1024;
    const std::ptrdiff_t frameStride = (kSize + 15) / 16 * 16, tileStride = side + 2 * simd::kRowPadding;
    struct Plane {  // 64-byte aligned
        std::vector<std::uint32_t> storage;
        std::uint32_t* data;
        Plane(std::size_t n, std::uint32_t fill) : storage(n + 16, fill) {
            const auto at = reinterpret_cast<std::uintptr_t>(storage.data());
            data = storage.data() + ((64 - at % 64) % 64) / sizeof(std::uint32_t);
        }
        float* AsFloat() { return reinterpret_cast<float*>(data); }
    };
    const std::size_t tilePixels = std::size_t(tileStride) * std::size_t(side) + simd::kRowPadding;
    const std::uint32_t half = 0x3F000000u;  // 0.5f
    Plane r(tilePixels, half), g(tilePixels, half), b(tilePixels, half), z(tilePixels, half), id(tilePixels, 0);
    Plane frameRgba(std::size_t(frameStride) * kSize, 0), frameZ(std::size_t(frameStride) * kSize, 0);
    const simd::ResolveFunction resolve = simd::GetResolveFunction(simd::BestTarget());
    for (auto _ : state) {
        for (int y0 = 0; y0 < kSize; y0 += side)
            for (int x0 = 0; x0 < kSize; x0 += side) {
                simd::ResolveInput in;
                in.tile = {r.AsFloat(), g.AsFloat(), b.AsFloat(), z.AsFloat(), id.data, tileStride};
                in.cols = std::min(side, kSize - x0);
                in.rows = std::min(side, kSize - y0);
                const std::ptrdiff_t at = std::ptrdiff_t(y0) * frameStride + x0;
                in.z = frameZ.AsFloat() + at;
                in.rgba = frameRgba.data + at;
                in.frameStride = frameStride;
                resolve(in);
            }
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(std::int64_t(state.iterations()) * kSize * kSize * 8);
}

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
    bench::LoadKernelOptions(argc, argv);  // before the targets are listed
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
        // The scanned polygons' path beside the triangles' (not the peer's workloads).
        {"quadpolygon", [](Shader s) { return bench::PeerQuadPolygon(s); }},
        {"sphere20kquads", [](Shader s) { return bench::PeerSphere(100, 100, s, true); }},
        {"cow1080p", [](Shader s) { return bench::Cow1080p(s, SLR_SOURCE_DIR); }},
    };
    for (int side : {32, 64, 128, 256})
        benchmark::RegisterBenchmark(("BM_Resolve/rgba8/tile:" + std::to_string(side)).c_str(), bench::BM_Resolve, side)
            ->Unit(benchmark::kMillisecond);
    for (const auto& w : workloads) {
        const std::size_t expected = bench::ExactCoveredPixels(w.make(Shader::kGouraud));
        if (w.name == "sphere20k" || w.name == "sphere100k" || w.name == "cow1080p")
            for (Shader shader : {Shader::kGouraud, Shader::kPhong1}) {
                const std::string name =
                    "BM_FrontEnd/" + w.name + "/" + bench::Name(shader) + "/" + simd::Info(simd::BestTarget()).name;
                benchmark::RegisterBenchmark(name.c_str(), bench::BM_FrontEnd, w.make(shader), simd::BestTarget())
                    ->Unit(benchmark::kMillisecond);
            }
        for (Shader shader : {Shader::kPhong1Shadow, Shader::kPhong1Volume}) {
            const std::string name = "BM_ShadowSetUp/" + w.name + "/" + bench::Name(shader);
            benchmark::RegisterBenchmark(name.c_str(), bench::BM_ShadowSetUp, w.make(shader))
                ->Unit(benchmark::kMillisecond);
        }
        for (Shader shader :
             {Shader::kGouraud, Shader::kPhong1, Shader::kPhong1Shadow, Shader::kPhong1Volume, Shader::kPhong4}) {
            // RGBA8 + depth, the peer's output, on every target; the float frame the cross-check
            // reads (20 bytes per pixel) on the best one.
            for (const auto& t : simd::Targets()) {
                if (!t.available) continue;
                const std::string name = "BM_Frame/" + w.name + "/" + bench::Name(shader) + "/" + t.name + "/rgba8";
                benchmark::RegisterBenchmark(name.c_str(), bench::BM_Frame, w.make(shader), t.target,
                                             simd::FrameFormat::kRgba8, expected, 1)
                    ->Unit(benchmark::kMillisecond);
            }
            const std::string name =
                "BM_Frame/" + w.name + "/" + bench::Name(shader) + "/" + simd::Info(simd::BestTarget()).name + "/float";
            benchmark::RegisterBenchmark(name.c_str(), bench::BM_Frame, w.make(shader), simd::BestTarget(),
                                         simd::FrameFormat::kFloat, expected, 1)
                ->Unit(benchmark::kMillisecond);
            // The peer's workloads on two threads (real time), beside llvmpipe's LP_NUM_THREADS=2
            // run (benchmarks/run.sh: peer2.txt).
            const bool peerWorkload = w.name == "quad" || w.name.rfind("sphere", 0) == 0;
            if (peerWorkload && w.name.find("quads") == std::string::npos && shader != Shader::kPhong1Volume) {
                const std::string two = "BM_Frame/" + w.name + "/" + bench::Name(shader) + "/" +
                                        simd::Info(simd::BestTarget()).name + "/rgba8/threads:2";
                benchmark::RegisterBenchmark(two.c_str(), bench::BM_Frame, w.make(shader), simd::BestTarget(),
                                             simd::FrameFormat::kRgba8, expected, 2)
                    ->Unit(benchmark::kMillisecond)
                    ->UseRealTime();
            }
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
