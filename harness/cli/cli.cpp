// SPDX-License-Identifier: MIT
// Sub-commands of `slr`, parsed with CLI11.
#include "harness/cli/cli.h"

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

namespace slr {
namespace {

constexpr int kExitPass = 0;
constexpr int kExitFail = 1;
constexpr int kExitBadInput = 2;

void AddOverrideOptions(CLI::App* cmd, SceneOverrides& o) {
    cmd->add_option("--shading", o.shading, "override render.shading: flat | gouraud | phong");
    cmd->add_option("--specular", o.specular, "override render.specular: phong | blinn");
    cmd->add_option("--interpolation", o.interpolation, "override render.interpolation: screen | perspective");
    cmd->add_option("--cull", o.cull, "override render.cull: none | back");
    cmd->add_option("--shadows", o.shadows, "override render.shadows.method: none | projected | map | volume");
    cmd->add_option("--two-sided", o.twoSided, "override render.two_sided: facing | normal | false");
    cmd->add_option("--polygons", o.polygons, "override render.polygons: scan | triangulate");
    cmd->add_option("--width", o.width, "override image.width");
    cmd->add_option("--height", o.height, "override image.height");
    cmd->add_option("--tile-size", o.tileSize, "override render.tile_size (the SIMD renderer's tiles, 8..1024 px)");
}

struct RenderOptions {
    std::string scene, output, backend = "reference", arch = "best";
    bool srgb = false;
    int threads = 1;
    SceneOverrides overrides;
};

simd::Target ParseTargetOption(const std::string& name) {
    const auto target = simd::ParseTarget(name);
    if (!target) throw InputError("--arch: '" + name + "' is not one of " + simd::TargetNames());
    if (!simd::Info(*target).available)
        throw InputError(std::string("--arch: this CPU cannot run the ") + simd::Info(*target).name + " target");
    return *target;
}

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

struct PovOptions {
    std::string scene, output, pov, executable = "povray";
    double timeout = 300;
    SceneOverrides overrides;
};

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

struct CompareCliOptions {
    std::string a, b, metric = "maxabs", diff;
    double threshold = 2.0 / 65535, percent = 0;
    int radius = 1;
};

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

struct FuzzCliOptions {
    std::uint64_t seed = 1;
    std::optional<std::uint64_t> cases;
    std::optional<double> seconds;
    std::string arch, shard = "0/1", out = "out/fuzz", replay;
    int maxTriangles = 8;
    bool noReduce = false;
    std::size_t stopAfter = 0;
    std::optional<std::uint64_t> onlyCase;
    std::string save, plantFault, junit;
    std::optional<int> jobs;
    bool isolate = false, noIsolate = false, kernelLoaded = false, gl = false;
    double caseTimeout = 60;
};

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

// The faults the SIMD renderer can be run with to see the fuzzer catch them (the tests plant
// more, in the kernel's code; these are switches of the real renderer).
constexpr const char* kPlantedFaults =
    "tie-break | tile-span-end | polygon-half-pixel | snap-truncate | snap-lane-swap";

SimdFaults ParsePlantedFault(const std::string& name) {
    SimdFaults faults;
    if (name.empty()) return faults;
    if (name == "tie-break")
        faults.invertedTieBreak = true;
    else if (name == "tile-span-end")
        faults.tileSpanEnd = true;
    else if (name == "polygon-half-pixel")
        faults.polygonHalfPixel = true;
    else if (name == "snap-truncate")
        faults.vertexProjection = simd::kVertexProjectionFaultTruncate;
    else if (name == "snap-lane-swap")
        faults.vertexProjection = simd::kVertexProjectionFaultLaneSwap;
    else
        throw InputError("--plant-fault: '" + name + "' is not one of " + std::string(kPlantedFaults));
    return faults;
}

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

// Every target this CPU runs, a loaded kernel library's first (the oracles that take one target,
// the two-thread frame's, take the first: the kernel under test).
std::vector<simd::Target> DefaultTargets() {
    std::vector<simd::Target> out = simd::LibraryTargets();
    for (const auto& t : simd::Targets())
        if (t.available && !t.library) out.push_back(t.target);
    return out;
}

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
        const FuzzFailure f = CheckCase(scene, all, ParsePlantedFault(opt.plantFault), Metamorphic::kAll, &stats);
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
    o.faults = ParsePlantedFault(opt.plantFault);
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
int RunHelp(const CLI::App& app, const std::string& topic, bool man, const std::string& versionLine) {
    if (man) {
        std::fputs(ManPage(app, versionLine).c_str(), stdout);
        return kExitPass;
    }
    const auto commands = app.get_subcommands([](const CLI::App*) { return true; });
    if (!topic.empty()) {
        for (const CLI::App* cmd : commands)
            if (cmd->get_name() == topic) {
                std::fputs(cmd->help(app.get_name()).c_str(), stdout);
                return kExitPass;
            }
        throw InputError("help: '" + topic + "' is not a subcommand (slr help lists them)");
    }
    std::printf("%s\n%s", versionLine.c_str(), app.help().c_str());
    for (const CLI::App* cmd : commands) std::printf("\n%s", cmd->help(app.get_name()).c_str());
    return kExitPass;
}

}  // namespace

int RunCommandLine(int argc, char** argv) {
    CLI::App app{"slr: a cross-checked SIMD reference test harness for the textbook illumination models", "slr"};
    app.require_subcommand(1);
    const std::string versionLine =
        std::string("slr ") + SLR_VERSION + " (span-kernel ABI " + std::to_string(SLR_KERNEL_ABI_VERSION) + ")";
    app.set_version_flag("--version", versionLine, "print slr's version and its span-kernel ABI version");

    RenderOptions render;
    CLI::App* renderCmd = app.add_subcommand("render", "render a scene file to PNG or EXR");
    renderCmd->add_option("scene", render.scene, "scene file (JSON, format v1)")->required();
    renderCmd->add_option("-o,--output", render.output, "output image (.png: 16-bit linear, .exr: float RGBAZ)")
        ->required();
    renderCmd->add_option("--backend", render.backend, "reference | simd");
    renderCmd->add_option("--arch", render.arch, "simd target: " + simd::TargetNames() + " | a --kernel's NAME:TARGET");
    std::vector<std::string> kernels;  // --kernel, on any command that renders
    const std::string kernelHelp =
        "a span kernel library of slr's C ABI (include/slr/kernel_abi.h): its targets join --arch as NAME:TARGET";
    renderCmd->add_option("--kernel", kernels, kernelHelp);
    renderCmd->add_flag("--srgb", render.srgb, "encode PNG output as sRGB instead of linear");
    renderCmd->add_option("--threads", render.threads, "simd: threads drawing tiles (default 1; same image for any)");
    AddOverrideOptions(renderCmd, render.overrides);

    PovOptions pov;
    CLI::App* povCmd =
        app.add_subcommand("povray", "export a scene to POV-Ray and render it there (16-bit linear PNG)");
    povCmd->add_option("scene", pov.scene, "scene file (JSON, format v1)")->required();
    povCmd->add_option("-o,--output", pov.output, "output image (.png)")->required();
    povCmd->add_option("--pov", pov.pov, "also write the exported .pov file here");
    povCmd->add_option("--timeout", pov.timeout, "seconds before POV-Ray is killed (default 300)");
    povCmd->add_option("--povray-bin", pov.executable, "the POV-Ray executable (default: povray on PATH)");
    AddOverrideOptions(povCmd, pov.overrides);

    CrosscheckOptions cross;
    CLI::App* crossCmd =
        app.add_subcommand("crosscheck", "the main job: every renderer on every scene, compared, with a report");
    crossCmd->add_option(
        "scenes", cross.scenes,
        "scene files, folders of them, @LIST files naming one per line (default: the bundled scenes/)");
    crossCmd->add_option("--report", cross.reportDir, "report directory (default: report)");
    crossCmd->add_option("--kernel", kernels, kernelHelp + " (checked beside slr's own targets)");
    bool noPov = false;
    crossCmd->add_flag("--no-povray", noPov, "skip the POV-Ray comparisons");
    crossCmd->add_option("--povray-bin", cross.pov.executable, "the POV-Ray executable (default: povray on PATH)");
    crossCmd->add_option("--pov-timeout", cross.pov.timeoutSeconds, "seconds before a POV-Ray render is killed");
    crossCmd->add_option("--fuzz-seconds", cross.fuzzSeconds, "length of the fuzz campaign (default 20, 0 skips it)");
    crossCmd->add_option("--fuzz-seed", cross.fuzzSeed, "seed of the fuzz campaign (default 1)");
    std::string crossShard = "0/1", crossFault;
    crossCmd->add_option("--benchmarks", cross.benchmarks,
                         "benchmarks/run.sh's output folder, linked from the report if it exists (default out/bench)");
    crossCmd->add_option(
        "--plant-fault", crossFault,
        std::string("run the SIMD renderer with a known fault, to see the report show it: ") + kPlantedFaults);
    bool noGl = false;
    crossCmd->add_flag("--no-gl", noGl, "skip the GL leg (coverage held to Mesa's llvmpipe through EGL)");
    crossCmd->add_flag("--exr", cross.exr,
                       "also keep each scene's reference as a float EXR in the report (not by default: its size)");
    crossCmd->add_option("--junit", cross.junit,
                         "also write the verdicts as JUnit XML here: one testcase per scene x target x comparison");
    crossCmd->add_option("--shard", crossShard,
                         "I/N: check the suite's scenes i with i % N == I (and that part of the fuzz campaign); "
                         "auto: from a Slurm job array; auto/N: from a Kubernetes Indexed Job");

    MergeOptions merge;
    CLI::App* mergeCmd = app.add_subcommand(
        "merge",
        "combine the shards of a fuzz or cross-check campaign (their output folders) into one summary and report");
    mergeCmd
        ->add_option("dirs", merge.dirs, "the shards' output folders (--out of slr fuzz, --report of slr crosscheck)")
        ->required();
    mergeCmd->add_option("-o,--out", merge.out, "folder of the merged summary.json and index.html (default merged)");
    mergeCmd->add_option("--shards", merge.shards, "shards expected (default: as the summaries say)");
    mergeCmd->add_option("--junit", merge.junit, "also write the merged verdicts as JUnit XML here");

    CompareCliOptions cmp;
    CLI::App* compareCmd = app.add_subcommand("compare", "compare two images with a named metric");
    compareCmd->add_option("a", cmp.a, "reference image")->required();
    compareCmd->add_option("b", cmp.b, "image under test")->required();
    compareCmd->add_option("--metric", cmp.metric, "exact | maxabs | percent | edge (default maxabs)");
    compareCmd->add_option("--threshold", cmp.threshold, "per-channel threshold in linear units (default 2/65535)");
    compareCmd->add_option("--percent", cmp.percent, "percent metric: allowed percentage of pixels over the threshold");
    compareCmd->add_option("--radius", cmp.radius, "edge metric: neighbourhood radius in pixels (default 1)");
    compareCmd->add_option("--diff", cmp.diff, "write the error heat map here (.png), always on failure if given");

    FuzzCliOptions fuzz;
    CLI::App* fuzzCmd = app.add_subcommand("fuzz", "differential fuzzing of the SIMD renderer against the reference");
    fuzzCmd->add_option("--seed", fuzz.seed, "campaign seed (case i of seed S is always the same scene)");
    fuzzCmd->add_option("--cases", fuzz.cases, "number of cases (of this shard)");
    fuzzCmd->add_option("--seconds", fuzz.seconds, "time budget");
    fuzzCmd->add_option("--arch", fuzz.arch,
                        "SIMD targets, A[,B...] (default: every target this CPU runs, a --kernel's first)");
    fuzzCmd->add_option("--kernel", kernels,
                        kernelHelp + " (fuzzed beside slr's own targets, in child processes: see --isolate)");
    fuzzCmd->add_flag("--isolate", fuzz.isolate,
                      "check the cases in child processes, a batch each: a kernel's crash or hang is a failing case, "
                      "not the end of the campaign (default with --kernel)");
    fuzzCmd->add_flag("--no-isolate", fuzz.noIsolate, "with --kernel: check in this process (e.g. under gdb)");
    fuzzCmd->add_option("--case-timeout", fuzz.caseTimeout,
                        "isolated: seconds a target's frame may take before the kernel counts as hung (default 60)");
    fuzzCmd->add_option("--shard", fuzz.shard,
                        "I/N: run cases i with i % N == I (split a campaign across machines); auto: from a Slurm "
                        "job array; auto/N: from a Kubernetes Indexed Job of N completions");
    fuzzCmd->add_option("--out", fuzz.out, "directory for failing cases (default out/fuzz)");
    fuzzCmd->add_option("--max-triangles", fuzz.maxTriangles, "triangles per case, at most (default 8)");
    fuzzCmd->add_flag("--no-reduce", fuzz.noReduce, "keep failing cases as generated");
    fuzzCmd->add_option("--stop-after", fuzz.stopAfter,
                        "stop after this many failing cases (written and reduced); 0: never");
    fuzzCmd->add_option("--case", fuzz.onlyCase, "only case I of the seed (e.g. one that crashed)");
    fuzzCmd->add_option("--save", fuzz.save, "with --case: write the case's scene to this file instead of checking it");
    fuzzCmd->add_option("--replay", fuzz.replay, "run every oracle on this scene file and stop");
    fuzzCmd->add_option("--jobs", fuzz.jobs,
                        "threads checking cases (default: SLURM_CPUS_PER_TASK in a Slurm task, else 1); the same "
                        "cases for any number");
    fuzzCmd->add_flag("--gl", fuzz.gl,
                      "also hold every case's coverage to Mesa's llvmpipe through EGL (one context per process)");
    fuzzCmd->add_option("--junit", fuzz.junit,
                        "also write the verdicts as JUnit XML here: one testcase per failure signature, with its "
                        "repro, and one for the campaign");
    fuzzCmd->add_option("--plant-fault", fuzz.plantFault,
                        std::string("run the SIMD renderer with a known fault, to see it caught: ") + kPlantedFaults);

    CLI::App* archsCmd = app.add_subcommand("archs", "list the SIMD targets compiled in and which this CPU runs");
    archsCmd->add_option("--kernel", kernels, kernelHelp);

    std::string helpTopic;
    bool manPage = false;
    CLI::App* helpCmd = app.add_subcommand("help", "print the help of every subcommand, or of one");
    helpCmd->add_option("subcommand", helpTopic, "the subcommand (default: all of them)");
    helpCmd->add_flag("--man", manPage, "print the manual page (roff) instead, as installed in share/man/man1");

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "slr: %s (see slr --help)\n", e.what());
        return kExitBadInput;
    }
    try {
        if (helpCmd->parsed()) return RunHelp(app, helpTopic, manPage, versionLine);
        LoadKernels(kernels);
        fuzz.kernelLoaded = !kernels.empty();
        cross.kernels = kernels;
        if (renderCmd->parsed()) return RunRender(render);
        if (archsCmd->parsed()) return RunArchs();
        if (povCmd->parsed()) return RunPov(pov);
        if (crossCmd->parsed()) {
            cross.povray = !noPov;
            cross.gl = !noGl;
            cross.faults = ParsePlantedFault(crossFault);
            const Shard shard = ParseShard(crossShard);
            cross.shard = shard.index;
            cross.shards = shard.count;
            if (shard.source != "command line")
                std::fprintf(stderr, "crosscheck: shard %d/%d (%s)\n", shard.index, shard.count, shard.source.c_str());
            return RunCrosscheck(cross);
        }
        if (mergeCmd->parsed()) return RunMerge(merge);
        if (compareCmd->parsed()) return RunCompare(cmp);
        if (fuzzCmd->parsed()) return RunFuzzCommand(fuzz);
    } catch (const InputError& e) {
        std::fprintf(stderr, "slr: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "slr: out of memory\n");
        return kExitBadInput;
    }
    return kExitBadInput;
}

}  // namespace slr
