// SPDX-License-Identifier: MIT
#include "harness/cli/commands.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "harness/campaign/merge.h"
#include "harness/campaign/shards.h"
#include "harness/cli/man_page.h"
#include "harness/crosscheck/crosscheck.h"
#include "harness/errors.h"
#include "harness/fuzz/fuzz.h"
#include "harness/fuzz/planted_faults.h"
#include "harness/io/image_compare.h"
#include "harness/io/image_io.h"
#include "harness/io/scene_io.h"
#include "harness/povray/povray.h"
#include "harness/report/junit.h"
#include "harness/report/summary_file.h"
#include "oracle/error_budget.h"
#include "reference/renderer.h"
#include "simd/dispatch.h"
#include "simd/kernel_library.h"
#include "simd/renderer.h"
#include "slr/kernel_abi.h"

namespace slr::cli {

namespace {

simd::Target ParseTargetOption(const std::string& name) {
    const auto target = simd::ParseTarget(name);
    if (!target) throw InputError("--arch: '" + name + "' is not one of " + simd::TargetNames());
    if (!simd::Info(*target).available)
        throw InputError(std::string("--arch: this CPU cannot run the ") + simd::Info(*target).name + " target");
    return *target;
}

}  // namespace

int RunArchs() {
    std::printf("%-8s %-10s %-10s %s\n", "target", "xsimd", "this CPU", "");
    const simd::Target best = simd::BestTarget();
    for (const auto& t : simd::Targets())
        if (!t.library)
            std::printf("%-8s %-10s %-10s %s\n", t.name, t.archName, t.available ? "runs" : "cannot run",
                        t.target == best ? "(best: used by --arch best)" : "");
    for (const auto& t : simd::Targets())
        if (t.library) {
            std::printf("%-16s %-10s %s (%s)\n", t.name, t.available ? "runs" : "cannot run", t.archName,
                        simd::ArithmeticOf(t.target).Description().c_str());
        }
    return kExitPass;
}

int RunPov(const PovOptions& opt) {
    Scene scene = LoadSceneFile(opt.scene);
    ApplyOverrides(scene, opt.overrides);
    for (const auto& why : PovIncompatibilities(scene))
        std::fprintf(stderr, "slr: warning: %s (the images will differ there)\n", why.c_str());
    std::string pov;
    const auto t0 = std::chrono::steady_clock::now();
    // Export first, so that --pov is written even if POV-Ray then fails.
    if (!opt.pov.empty()) {
        const std::string text = ExportPov(scene, NeedsPerChannelRenders(scene) ? 0 : -1);
        std::FILE* f = std::fopen(opt.pov.c_str(), "w");
        if (!f) throw InputError(opt.pov + ": cannot write the file");
        std::fwrite(text.data(), 1, text.size(), f);
        std::fclose(f);
    }
    PovRunOptions run;
    run.executable = opt.executable;
    run.timeoutSeconds = opt.timeout;
    const RgbImage img = RenderWithPovRay(scene, run, &pov);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    WriteRgbImage(img, opt.output, PngEncoding::kLinear);
    std::fprintf(stderr, "slr: POV-Ray rendered %s (%dx%d) in %.0f ms -> %s\n", opt.scene.c_str(), scene.width,
                 scene.height, ms, opt.output.c_str());
    return kExitPass;
}

int RunCompare(const CompareCliOptions& opt) {
    CompareSpec spec;
    if (!ParseMetric(opt.metric, &spec.metric))
        throw InputError("--metric: '" + opt.metric + "' is not one of exact | maxabs | percent | edge");
    if (!(opt.threshold >= 0)) throw InputError("--threshold: must be >= 0");
    if (!(opt.percent >= 0 && opt.percent <= 100)) throw InputError("--percent: must be in 0..100");
    if (opt.radius < 0 || opt.radius > 16) throw InputError("--radius: must be in 0..16");
    spec.threshold = opt.threshold;
    spec.percent = opt.percent;
    spec.radius = opt.radius;
    const RgbImage a = ReadRgbImage(opt.a), b = ReadRgbImage(opt.b);
    if (a.width != b.width || a.height != b.height)
        throw InputError(opt.b + ": " + std::to_string(b.width) + "x" + std::to_string(b.height) + " differs from " +
                         opt.a + "'s " + std::to_string(a.width) + "x" + std::to_string(a.height));
    RgbImage diff;
    const CompareResult r = CompareImages(a, b, spec, nullptr, &diff);
    if (!opt.diff.empty()) WritePreviewPng(diff, opt.diff, false);
    std::printf("%s\n", r.Summary().c_str());
    return r.passed ? kExitPass : kExitFail;
}

namespace {

// The checking threads: --jobs, else the CPUs Slurm gave the task (--cpus-per-task), else 1.
int FuzzJobs(const std::optional<int>& jobs) {
    if (jobs) {
        if (*jobs < 1 || *jobs > 256) throw InputError("--jobs: must be in 1..256");
        return *jobs;
    }
    if (const char* cpus = std::getenv("SLURM_CPUS_PER_TASK")) {
        char* end = nullptr;
        const long n = std::strtol(cpus, &end, 10);
        if (*end != '\0' || n < 1 || n > 256)
            throw InputError(std::string("SLURM_CPUS_PER_TASK='") + cpus + "' is not a CPU count in 1..256");
        return int(n);
    }
    return 1;
}

}  // namespace

namespace {

// --arch A[,B...]: the targets named; none: the default of the command.
std::vector<simd::Target> TargetsOption(const std::string& arch) {
    std::vector<simd::Target> out;
    std::size_t start = 0;
    while (start < arch.size()) {
        const std::size_t end = std::min(arch.find(',', start), arch.size());
        out.push_back(ParseTargetOption(arch.substr(start, end - start)));
        start = end + 1;
    }
    return out;
}

}  // namespace

namespace {

// Every target this CPU runs, a loaded kernel library's first (the oracles that take one target,
// the two-thread frame's, take the first: the kernel under test).
std::vector<simd::Target> DefaultTargets() {
    std::vector<simd::Target> out = simd::LibraryTargets();
    for (const auto& t : simd::Targets())
        if (t.available && !t.library) out.push_back(t.target);
    return out;
}

}  // namespace

// --kernel LIB.so (any number): each library's targets added to Targets().
void LoadKernels(const std::vector<std::string>& libraries) {
    for (const std::string& lib : libraries) {
        try {
            const std::vector<simd::Target> added = simd::LoadKernelLibrary(lib);
            bool anyRuns = false;
            for (simd::Target t : added) anyRuns |= simd::Info(t).available;
            if (!anyRuns) throw InputError("--kernel " + lib + ": this CPU runs none of its targets");
        } catch (const std::runtime_error& e) {
            throw InputError(e.what());
        }
    }
}

int RunFuzzCommand(const FuzzCliOptions& opt) {
    const std::vector<simd::Target> targets = TargetsOption(opt.arch);
    if (opt.gl) UseGlOracle(true);
    if (!opt.replay.empty()) {
        const Scene scene = LoadSceneFile(opt.replay);
        const std::vector<simd::Target> all = targets.empty() ? DefaultTargets() : targets;
        FuzzStats stats;
        const FuzzFailure f = CheckCase(scene, all, PlantedFault(opt.plantFault), Metamorphic::kAll, &stats);
        if (!f.Failed()) {
            std::printf("%s: passes every oracle\n", opt.replay.c_str());
            return kExitPass;
        }
        std::printf("%s: %s: %s\n", opt.replay.c_str(), f.Signature().c_str(), f.detail.c_str());
        return kExitFail;
    }
    if (opt.maxTriangles < 1 || opt.maxTriangles > 1000) throw InputError("--max-triangles: must be in 1..1000");
    if (!opt.save.empty()) {
        if (!opt.onlyCase) throw InputError("--save: give the case to write with --case I");
        SaveSceneFile(GenerateFuzzCase(opt.seed, *opt.onlyCase, opt.maxTriangles), opt.save);
        std::printf("case %llu of seed %llu written to %s\n", static_cast<unsigned long long>(*opt.onlyCase),
                    static_cast<unsigned long long>(opt.seed), opt.save.c_str());
        return kExitPass;
    }
    FuzzOptions o;
    o.seed = opt.seed;
    o.cases = opt.cases;
    o.seconds = opt.seconds;
    o.onlyCase = opt.onlyCase;
    if (!o.cases && !o.seconds && !o.onlyCase)
        throw InputError("fuzz: give --cases N, --seconds T or --case I (or --replay FILE)");
    o.targets = targets.empty() ? DefaultTargets() : targets;
    const Shard shard = ParseShard(opt.shard);
    o.shard = shard.index;
    o.shards = shard.count;
    if (shard.source != "command line")
        std::fprintf(stderr, "fuzz: shard %d/%d (%s)\n", shard.index, shard.count, shard.source.c_str());
    o.outDir = opt.out;
    o.gl = opt.gl;
    o.maxTriangles = opt.maxTriangles;
    o.reduce = !opt.noReduce;
    o.stopAfterFailures = opt.stopAfter;
    o.jobs = FuzzJobs(opt.jobs);
    // A kernel slr did not write is checked in child processes unless told otherwise: its crash
    // or hang must not take the campaign down.
    o.isolate = opt.isolate || (opt.kernelLoaded && !opt.noIsolate);
    if (o.isolate && o.jobs > 1) {
        std::fprintf(stderr, "fuzz: isolated in child processes, one case at a time (for more cores: --shard)\n");
        o.jobs = 1;
    }
    if (!(opt.caseTimeout > 0)) throw InputError("--case-timeout: must be > 0 seconds");
    o.caseTimeout = opt.caseTimeout;
    o.faults = PlantedFault(opt.plantFault);
    if (!opt.plantFault.empty())
        std::fprintf(stderr, "fuzz: planted fault %s in the SIMD renderer\n", opt.plantFault.c_str());
    const FuzzReport r = RunFuzz(o);
    if (!opt.junit.empty()) WriteJunitFile(FuzzSummaryJson(o, r), o.outDir, opt.junit);
    for (const auto& line : r.SummaryLines()) std::printf("%s\n", line.c_str());
    return r.stats.failures == 0 ? kExitPass : kExitFail;
}

int RunRender(const RenderOptions& opt) {
    Scene scene = LoadSceneFile(opt.scene);
    for (const auto& note : SceneNotes(scene)) std::fprintf(stderr, "slr: note: %s\n", note.c_str());
    ApplyOverrides(scene, opt.overrides);
    const auto t0 = std::chrono::steady_clock::now();
    Image image;
    std::string what = opt.backend;
    // --arch names a SIMD target; a wrong one is refused even where the backend would not use it.
    ParseTargetOption(opt.arch);
    if (opt.backend == "reference") {
        image = ref::Render(scene);
    } else if (opt.backend == "simd") {
        const simd::Target target = ParseTargetOption(opt.arch);
        what += std::string(" ") + simd::Info(target).name;
        if (opt.threads < 1 || opt.threads > 256) throw InputError("--threads: must be in 1..256");
        simd::Renderer renderer(scene, target);
        renderer.SetThreads(opt.threads);
        renderer.RenderFrame();
        image = renderer.ToImage();
    } else {
        throw InputError("--backend: '" + opt.backend + "' is not one of reference | simd");
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    WriteImage(image, opt.output, opt.srgb ? PngEncoding::kSrgb : PngEncoding::kLinear);
    std::fprintf(stderr, "slr: rendered %s (%dx%d, %s) in %.1f ms -> %s\n", opt.scene.c_str(), scene.width,
                 scene.height, what.c_str(), ms, opt.output.c_str());
    return kExitPass;
}

// `slr help [SUBCOMMAND] [--man]`.

}  // namespace slr::cli
