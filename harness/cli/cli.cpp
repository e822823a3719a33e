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
#include "harness/cli/commands.h"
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

using namespace cli;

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

// The subcommands' options, each bound to its options struct (and --kernel to `kernels`).
const std::string kKernelHelp =
    "a span kernel library of slr's C ABI (include/slr/kernel_abi.h): its targets join --arch as NAME:TARGET";

CLI::App* AddRenderCommand(CLI::App& app, RenderOptions& render, std::vector<std::string>& kernels) {
    CLI::App* renderCmd = app.add_subcommand("render", "render a scene file to PNG or EXR");
    renderCmd->add_option("scene", render.scene, "scene file (JSON, format v1)")->required();
    renderCmd->add_option("-o,--output", render.output, "output image (.png: 16-bit linear, .exr: float RGBAZ)")
        ->required();
    renderCmd->add_option("--backend", render.backend, "reference | simd");
    renderCmd->add_option("--arch", render.arch, "simd target: " + simd::TargetNames() + " | a --kernel's NAME:TARGET");
    renderCmd->add_option("--kernel", kernels, kKernelHelp);
    renderCmd->add_flag("--srgb", render.srgb, "encode PNG output as sRGB instead of linear");
    renderCmd->add_option("--threads", render.threads, "simd: threads drawing tiles (default 1; same image for any)");
    AddOverrideOptions(renderCmd, render.overrides);
    return renderCmd;
}

CLI::App* AddPovCommand(CLI::App& app, PovOptions& pov) {
    CLI::App* povCmd =
        app.add_subcommand("povray", "export a scene to POV-Ray and render it there (16-bit linear PNG)");
    povCmd->add_option("scene", pov.scene, "scene file (JSON, format v1)")->required();
    povCmd->add_option("-o,--output", pov.output, "output image (.png)")->required();
    povCmd->add_option("--pov", pov.pov, "also write the exported .pov file here");
    povCmd->add_option("--timeout", pov.timeout, "seconds before POV-Ray is killed (default 300)");
    povCmd->add_option("--povray-bin", pov.executable, "the POV-Ray executable (default: povray on PATH)");
    AddOverrideOptions(povCmd, pov.overrides);
    return povCmd;
}

// crosscheck's options, with the flags that become CrosscheckOptions fields after parsing.
struct CrosscheckCli {
    CrosscheckOptions options;
    bool noPov = false, noGl = false;
    std::string shard = "0/1", fault;
};

CLI::App* AddCrosscheckCommand(CLI::App& app, CrosscheckCli& c, std::vector<std::string>& kernels) {
    CLI::App* crossCmd =
        app.add_subcommand("crosscheck", "the main job: every renderer on every scene, compared, with a report");
    crossCmd->add_option(
        "scenes", c.options.scenes,
        "scene files, folders of them, @LIST files naming one per line (default: the bundled scenes/)");
    crossCmd->add_option("--report", c.options.reportDir, "report directory (default: report)");
    crossCmd->add_option("--kernel", kernels, kKernelHelp + " (checked beside slr's own targets)");
    crossCmd->add_flag("--no-povray", c.noPov, "skip the POV-Ray comparisons");
    crossCmd->add_option("--povray-bin", c.options.pov.executable, "the POV-Ray executable (default: povray on PATH)");
    crossCmd->add_option("--pov-timeout", c.options.pov.timeoutSeconds, "seconds before a POV-Ray render is killed");
    crossCmd->add_option("--fuzz-seconds", c.options.fuzzSeconds,
                         "length of the fuzz campaign (default 20, 0 skips it)");
    crossCmd->add_option("--fuzz-seed", c.options.fuzzSeed, "seed of the fuzz campaign (default 1)");
    crossCmd->add_option("--benchmarks", c.options.benchmarks,
                         "benchmarks/run.sh's output folder, linked from the report if it exists (default out/bench)");
    crossCmd->add_option(
        "--plant-fault", c.fault,
        std::string("run the SIMD renderer with a known fault, to see the report show it: ") + kPlantedFaults);
    crossCmd->add_flag("--no-gl", c.noGl, "skip the GL leg (coverage held to Mesa's llvmpipe through EGL)");
    crossCmd->add_flag("--exr", c.options.exr,
                       "also keep each scene's reference as a float EXR in the report (not by default: its size)");
    crossCmd->add_option("--junit", c.options.junit,
                         "also write the verdicts as JUnit XML here: one testcase per scene x target x comparison");
    crossCmd->add_option("--shard", c.shard,
                         "I/N: check the suite's scenes i with i % N == I (and that part of the fuzz campaign); "
                         "auto: from a Slurm job array; auto/N: from a Kubernetes Indexed Job");
    return crossCmd;
}

CLI::App* AddMergeCommand(CLI::App& app, MergeOptions& merge) {
    CLI::App* mergeCmd = app.add_subcommand(
        "merge",
        "combine the shards of a fuzz or cross-check campaign (their output folders) into one summary and report");
    mergeCmd
        ->add_option("dirs", merge.dirs, "the shards' output folders (--out of slr fuzz, --report of slr crosscheck)")
        ->required();
    mergeCmd->add_option("-o,--out", merge.out, "folder of the merged summary.json and index.html (default merged)");
    mergeCmd->add_option("--shards", merge.shards, "shards expected (default: as the summaries say)");
    mergeCmd->add_option("--junit", merge.junit, "also write the merged verdicts as JUnit XML here");
    return mergeCmd;
}

CLI::App* AddCompareCommand(CLI::App& app, CompareCliOptions& cmp) {
    CLI::App* compareCmd = app.add_subcommand("compare", "compare two images with a named metric");
    compareCmd->add_option("a", cmp.a, "reference image")->required();
    compareCmd->add_option("b", cmp.b, "image under test")->required();
    compareCmd->add_option("--metric", cmp.metric, "exact | maxabs | percent | edge (default maxabs)");
    compareCmd->add_option("--threshold", cmp.threshold, "per-channel threshold in linear units (default 2/65535)");
    compareCmd->add_option("--percent", cmp.percent, "percent metric: allowed percentage of pixels over the threshold");
    compareCmd->add_option("--radius", cmp.radius, "edge metric: neighbourhood radius in pixels (default 1)");
    compareCmd->add_option("--diff", cmp.diff, "write the error heat map here (.png), always on failure if given");
    return compareCmd;
}

CLI::App* AddFuzzCommand(CLI::App& app, FuzzCliOptions& fuzz, std::vector<std::string>& kernels) {
    CLI::App* fuzzCmd = app.add_subcommand("fuzz", "differential fuzzing of the SIMD renderer against the reference");
    fuzzCmd->add_option("--seed", fuzz.seed, "campaign seed (case i of seed S is always the same scene)");
    fuzzCmd->add_option("--cases", fuzz.cases, "number of cases (of this shard)");
    fuzzCmd->add_option("--seconds", fuzz.seconds, "time budget");
    fuzzCmd->add_option("--arch", fuzz.arch,
                        "SIMD targets, A[,B...] (default: every target this CPU runs, a --kernel's first)");
    fuzzCmd->add_option("--kernel", kernels,
                        kKernelHelp + " (fuzzed beside slr's own targets, in child processes: see --isolate)");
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
    return fuzzCmd;
}

}  // namespace

int RunCommandLine(int argc, char** argv) {
    CLI::App app{"slr: a cross-checked SIMD reference test harness for the textbook illumination models", "slr"};
    app.require_subcommand(1);
    const std::string versionLine =
        std::string("slr ") + SLR_VERSION + " (span-kernel ABI " + std::to_string(SLR_KERNEL_ABI_VERSION) + ")";
    app.set_version_flag("--version", versionLine, "print slr's version and its span-kernel ABI version");

    std::vector<std::string> kernels;  // --kernel, on any command that renders
    RenderOptions render;
    CLI::App* renderCmd = AddRenderCommand(app, render, kernels);
    PovOptions pov;
    CLI::App* povCmd = AddPovCommand(app, pov);
    CrosscheckCli crossCli;
    CrosscheckOptions& cross = crossCli.options;
    CLI::App* crossCmd = AddCrosscheckCommand(app, crossCli, kernels);
    MergeOptions merge;
    CLI::App* mergeCmd = AddMergeCommand(app, merge);
    CompareCliOptions cmp;
    CLI::App* compareCmd = AddCompareCommand(app, cmp);
    FuzzCliOptions fuzz;
    CLI::App* fuzzCmd = AddFuzzCommand(app, fuzz, kernels);

    CLI::App* archsCmd = app.add_subcommand("archs", "list the SIMD targets compiled in and which this CPU runs");
    archsCmd->add_option("--kernel", kernels, kKernelHelp);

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
            cross.povray = !crossCli.noPov;
            cross.gl = !crossCli.noGl;
            cross.faults = PlantedFault(crossCli.fault);
            const Shard shard = ParseShard(crossCli.shard);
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
