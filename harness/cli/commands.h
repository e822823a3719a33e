// SPDX-License-Identifier: MIT
// What each `slr` subcommand does once its options are parsed (cli.cpp parses them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "harness/fuzz/fuzz.h"
#include "harness/fuzz/planted_faults.h"
#include "harness/io/scene_io.h"

namespace slr::cli {

constexpr int kExitPass = 0;
constexpr int kExitFail = 1;
constexpr int kExitBadInput = 2;

struct RenderOptions {
    std::string scene, output, backend = "reference", arch = "best";
    bool srgb = false;
    int threads = 1;
    SceneOverrides overrides;
};

struct PovOptions {
    std::string scene, output, pov, executable = "povray";
    double timeout = 300;
    SceneOverrides overrides;
};

struct CompareCliOptions {
    std::string a, b, metric = "maxabs", diff;
    double threshold = 2.0 / 65535, percent = 0;
    int radius = 1;
};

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

int RunRender(const RenderOptions& opt);
int RunPov(const PovOptions& opt);
int RunCompare(const CompareCliOptions& opt);
int RunFuzzCommand(const FuzzCliOptions& opt);
int RunArchs();
// --kernel LIB.so (any number): each library's targets added to Targets().
void LoadKernels(const std::vector<std::string>& libraries);

}  // namespace slr::cli
