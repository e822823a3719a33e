// SPDX-License-Identifier: MIT
// `slr fuzz`: seeded random scenes, the SIMD renderer against the reference (and metamorphic
// checks), failing cases written to disk at once and reduced to the smallest scene that fails.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/image.h"
#include "core/scene.h"
#include "harness/report/report_data.h"
#include "oracle/verdict.h"
#include "simd/dispatch.h"
#include "simd/renderer.h"

namespace slr {

// Case `index` of campaign `seed`: always the same scene. Mostly 64x64, some smaller, some up to
// 160 px a side; the SIMD renderer's tiles 8 to 64 px (render.tile_size), so that most cases
// have many tiles; 1..maxTriangles triangles, biased toward the hard cases (see generate.cpp),
// closed meshes among them; 40% of Flat and Phong cases have shadows (each method alike,
// usually with a receiver quad under the scene).
Scene GenerateFuzzCase(std::uint64_t seed, std::uint64_t index, int maxTriangles = 8);

// The SIMD renderer under test is the real one, with the stage functions of a planted fault
// swapped in (harness/fuzz/planted_faults.h; none by default).
using SimdFaults = simd::Renderer::Stages;

// The GL leg as an oracle of every CheckCase in this process (slr fuzz --gl): the case's
// coverage held to Mesa's llvmpipe (harness/gl/gl_raster.h). Throws InputError, with the reason,
// where llvmpipe cannot be opened.
void UseGlOracle(bool on);
bool GlOracleInUse();

// Runs every oracle on one scene for the given targets; the first failure, or none.
FuzzFailure CheckCase(const Scene& scene, const std::vector<simd::Target>& targets, const SimdFaults& faults,
                      Metamorphic metamorphic, FuzzStats* stats = nullptr);

// Greedy reduction: drops objects, lights, triangles; shrinks the image; rounds coordinates;
// keeps a step only if the scene stays valid and fails with the same signature.
Scene ReduceCase(const Scene& scene, const FuzzFailure& failure, const std::vector<simd::Target>& targets,
                 const SimdFaults& faults, int* steps = nullptr);
// The same steps, kept while fails(candidate) (a crash in a child process, say).
Scene ReduceCaseWhile(const Scene& scene, const std::function<bool(const Scene&)>& fails, int* steps = nullptr);

// Called with a target's name before CheckCase renders on it: an isolated campaign's child
// tells its parent, so that a crash or hang is put down to the kernel it happened in.
extern void (*gOnTarget)(const char* target);
// In an isolated campaign's child: a fatal signal ends the process with that signal (after the
// crash record is written), not with a handler's exit status (AddressSanitizer's, say), so that
// the parent sees which signal killed the kernel.
void DieOfFatalSignals();

struct FuzzOptions {
    std::uint64_t seed = 1;
    std::optional<std::uint64_t> cases;
    std::optional<double> seconds;
    std::vector<simd::Target> targets;      // empty: every target this CPU runs
    int shard = 0, shards = 1;              // case i belongs to shard i % shards
    std::optional<std::uint64_t> onlyCase;  // set: only case i (of any shard)
    std::string outDir = "out/fuzz";
    int maxTriangles = 8;
    bool gl = false;  // the GL leg as an oracle too (UseGlOracle)
    bool reduce = true;
    bool progress = true;
    std::size_t stopAfterFailures = 0;  // > 0: end the campaign after this many failing cases
    int jobs = 1;       // threads checking cases (each draws its two-thread frames on a pool of its own)
    SimdFaults faults;  // planted faults (tests); none: the real SIMD renderer
    // The campaign in child processes, a batch of cases each (RunFuzzIsolated): a kernel that
    // crashes or hangs takes down a child, not the campaign (slr fuzz --kernel: on).
    bool isolate = false;
    double caseTimeout = 60;  // isolate: seconds one target's frame of a case may take before it is a hang
    int batchCases = 500;     // isolate: cases per child
    // For RunFuzzIsolated's children: start at the shard's case firstClaim (0-based), keep
    // summary.json to the parent, say each case's start and end (JSON events) to onEvent.
    std::uint64_t firstClaim = 0;
    bool writeSummary = true;
    std::function<void(const nlohmann::json&)> onEvent;
};

struct FuzzReport {
    FuzzStats stats;
    double seconds = 0;
    struct Bucket {
        std::size_t count = 0;
        std::uint64_t firstCase = 0;  // its case index in the campaign
        std::string firstCaseDir, reducedScene, command;
        std::size_t reducedTriangles = 0, reducedLights = 0;
    };
    std::map<std::string, Bucket> buckets;  // by failure signature
    bool complete = false;                  // the campaign ran to its end
    std::vector<TimelinePoint> timeline;    // once a second: cases so far, max error/bound
    std::vector<std::string> SummaryLines() const;
};

// The campaign's summary as the JSON that RunFuzz keeps in OUT/summary.json (kind "fuzz"; seed, shard, counts
// of every oracle, max error/bound per target, failures by signature with their first case,
// repro and reduced size, throughput, the CPU's targets), rewritten atomically every second and
// at the end, so that a run stopped by a time limit still leaves what it did.
nlohmann::json FuzzSummaryJson(const FuzzOptions& options, const FuzzReport& report);

FuzzReport RunFuzz(const FuzzOptions& options);

// RunFuzz with options.isolate: the same cases and report, checked in child processes
// (harness/fuzz/isolated.cpp). A child that dies of a signal, or whose target frame takes
// longer than caseTimeout (then killed), is a failure of its own kind, "kernel crashed (signal
// N)" or "kernel hung (over T s)" on the target it was drawing; the case is written to disk
// (scene.json, failure.txt) before anything else, reduced in children of its own while it
// still crashes, and the campaign goes on from the next case.
FuzzReport RunFuzzIsolated(const FuzzOptions& options);

// FuzzStats as JSON and back (the isolated campaign's children send them to the parent).
nlohmann::json FuzzStatsJson(const FuzzStats& stats);
FuzzStats FuzzStatsFromJson(const nlohmann::json& j);

}  // namespace slr
