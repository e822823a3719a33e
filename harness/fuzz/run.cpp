// SPDX-License-Identifier: MIT
// A campaign in one process: the shard's cases claimed in order by --jobs checking threads, each
// failure written to disk at once, reduced and bucketed by signature; progress once a second.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "harness/errors.h"
#include "harness/fuzz/crash_recorder.h"
#include "harness/fuzz/fuzz.h"
#include "harness/io/scene_io.h"
#include "harness/report/summary_file.h"
#include "simd/renderer.h"
#include <unistd.h>

namespace slr {

namespace {

// " --arch A,B --kernel LIB": the campaign's targets on a command line.
std::string TargetArguments(const std::vector<simd::Target>& targets) {
    std::string targetArgs, libraries;
    for (simd::Target t : targets) {
        targetArgs += (targetArgs.empty() ? " --arch " : ",") + std::string(simd::Info(t).name);
        const std::string library = std::string(" --kernel ") + simd::Info(t).archName;
        if (simd::Info(t).library && libraries.find(library) == std::string::npos) libraries += library;
    }
    return targetArgs + libraries;
}

// OUT/SIGNATURE/case-SEED-INDEX/ with the case's scene.json and failure.txt; its path.
std::string WriteFailingCase(const FuzzOptions& options, std::uint64_t index, const Scene& scene,
                             const FuzzFailure& failure) {
    std::string bucketName = failure.Signature();
    for (char& ch : bucketName)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    const std::string dir =
        options.outDir + "/" + bucketName + "/case-" + std::to_string(options.seed) + "-" + std::to_string(index);
    std::filesystem::create_directories(dir);
    SaveSceneFile(scene, dir + "/scene.json");
    std::ofstream(dir + "/failure.txt") << failure.Signature() << "\n"
                                        << failure.detail << "\nseed " << options.seed << " case " << index << "\n";
    return dir;
}

// The case reduced into dir/reduced.json, and the command that replays it (dir/repro.txt).
std::string ReduceFailingCase(const FuzzOptions& options, const std::vector<simd::Target>& targets,
                              const std::string& dir, const Scene& scene, const FuzzFailure& failure, Scene& reduced) {
    int steps = 0;
    reduced = ReduceCase(scene, failure, targets, options.faults, &steps);
    SaveSceneFile(reduced, dir + "/reduced.json");
    const bool onTarget = failure.target != "reference" && failure.target != "llvmpipe";
    std::string command = "slr fuzz --replay " + dir + "/reduced.json --arch " +
                          (onTarget ? failure.target : std::string("best")) + (GlOracleInUse() ? " --gl" : "");
    // A kernel library's target: the library too.
    if (const auto t = simd::ParseTarget(failure.target); t && simd::Info(*t).library)
        command += std::string(" --kernel ") + simd::Info(*t).archName;
    std::ofstream(dir + "/repro.txt") << command << "\n";
    return command;
}

// The event an isolated campaign's child says when a case is done (FuzzOptions::onEvent): said
// from the destructor, after the case's failure is on disk and reduced.
struct CaseDoneEvent {
    const FuzzOptions& options;
    std::uint64_t index;
    const FuzzStats& stats;
    const FuzzFailure& failure;
    const FuzzReport& report;
    ~CaseDoneEvent() {
        if (!options.onEvent) return;
        nlohmann::json e{{"done", index}, {"stats", FuzzStatsJson(stats)}};
        if (failure.Failed()) {
            const FuzzReport::Bucket& b = report.buckets.at(failure.Signature());
            e["failure"] = {{"signature", failure.Signature()}, {"dir", b.firstCaseDir}};
            if (b.firstCase == index && !b.reducedScene.empty())
                e["failure"]["reduced"] = {{"scene", b.reducedScene},
                                           {"triangles", b.reducedTriangles},
                                           {"lights", b.reducedLights},
                                           {"command", b.command}};
        }
        options.onEvent(e);
    }
};

}  // namespace

FuzzReport RunFuzz(const FuzzOptions& options) {
    if (options.jobs < 1 || options.jobs > 256) throw InputError("fuzz: --jobs must be in 1..256");
    if (options.gl) UseGlOracle(true);
    if (options.isolate) return RunFuzzIsolated(options);
    FuzzReport report;
    std::vector<simd::Target> targets = options.targets;
    if (targets.empty())
        for (const auto& t : simd::Targets())
            if (t.available) targets.push_back(t.target);
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    double lastProgress = 0;
    const bool tty = isatty(2) != 0;  // a terminal gets one updating line, a log file one per second
    CrashRecorder crashes(options.outDir);
    const std::string targetArgs = TargetArguments(targets);

    // The shard's cases are handed out in order from one counter; each checking thread adds its
    // results under the lock. With --cases N the same N cases are checked for any --jobs.
    std::mutex lock;
    std::uint64_t claimed = 0;
    bool stop = false;
    std::string error;  // an InputError in a thread (the output folder unwritable), rethrown here
    auto claim = [&](std::uint64_t& index) {
        std::lock_guard<std::mutex> hold(lock);
        if (stop) return false;
        if ((options.cases && claimed >= *options.cases) || (options.onlyCase && claimed >= 1) ||
            (options.seconds && elapsed() >= *options.seconds) ||
            (options.stopAfterFailures > 0 && report.stats.failures >= options.stopAfterFailures))
            return false;
        index = options.onlyCase
                    ? *options.onlyCase
                    : std::uint64_t(options.shard) + (options.firstClaim + claimed) * std::uint64_t(options.shards);
        ++claimed;
        return true;
    };
    auto tick = [&] {  // under the lock; once a second: summary file, progress line
        if (elapsed() - lastProgress < 1.0) return;
        lastProgress = elapsed();
        report.seconds = lastProgress;
        report.timeline.push_back({lastProgress, report.stats.cases, report.stats.maxErrorOverBound});
        if (options.writeSummary)
            WriteJsonAtomically(options.outDir + "/summary.json", FuzzSummaryJson(options, report));
        if (!options.progress) return;
        std::fprintf(stderr, "%sfuzz: %zu cases (%.0f/s), %zu failing, max err/bound:", tty ? "\r" : "",
                     report.stats.cases, double(report.stats.cases) / lastProgress, report.stats.failures);
        for (const auto& [t, w] : report.stats.maxErrorOverBound) std::fprintf(stderr, " %s %.3f", t.c_str(), w);
        if (!tty) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    };
    auto check = [&] {
        std::uint64_t index = 0;
        while (claim(index)) {
            crashes.Prepare(options.seed, index, options.maxTriangles, options.outDir, targetArgs);
            if (options.onEvent) options.onEvent(nlohmann::json{{"start", index}});
            const Scene scene = GenerateFuzzCase(options.seed, index, options.maxTriangles);
            FuzzStats stats;
            const FuzzFailure failure = CheckCase(scene, targets, options.faults, Metamorphic(index % 3), &stats);
            ++stats.cases;
            std::unique_lock<std::mutex> hold(lock);
            report.stats.Add(stats);
            // Said when the case is done, after its failure is on disk and reduced.
            const CaseDoneEvent done{options, index, stats, failure, report};
            if (failure.Failed()) {
                ++report.stats.failures;
                // Written to disk before anything else happens.
                const std::string dir = WriteFailingCase(options, index, scene, failure);
                FuzzReport::Bucket& b = report.buckets[failure.Signature()];
                if (b.count++ == 0) {
                    b.firstCase = index;
                    b.firstCaseDir = dir;
                    if (options.reduce) {
                        hold.unlock();  // the other threads go on checking meanwhile
                        Scene reduced;
                        const std::string command = ReduceFailingCase(options, targets, dir, scene, failure, reduced);
                        hold.lock();
                        FuzzReport::Bucket& r = report.buckets[failure.Signature()];
                        r.reducedScene = dir + "/reduced.json";
                        for (const auto& o : reduced.objects) r.reducedTriangles += o.mesh.indices.size();
                        r.reducedLights = reduced.lights.size();
                        r.command = command;
                    }
                }
            }
            tick();
        }
    };
    CrashRecorder::SetThreads(options.jobs);
    auto guarded = [&](int slot) {
        CrashRecorder::ThisThreadChecks(slot);
        try {
            check();
        } catch (const InputError& e) {
            std::lock_guard<std::mutex> hold(lock);
            stop = true;
            if (error.empty()) error = e.what();
        }
    };
    report.timeline.push_back({0.0, 0, {}});
    // At once: a shard that dies in its first second still says which shard it was.
    if (options.writeSummary) WriteJsonAtomically(options.outDir + "/summary.json", FuzzSummaryJson(options, report));
    std::vector<std::thread> helpers;
    for (int k = 1; k < options.jobs; ++k) helpers.emplace_back(guarded, k);
    guarded(0);
    CrashRecorder::ThisThreadChecks(-1);
    for (auto& h : helpers) h.join();
    if (!error.empty()) throw InputError(error);
    if (options.progress && tty) std::fprintf(stderr, "\n");
    report.seconds = elapsed();
    report.complete = true;
    report.timeline.push_back({report.seconds, report.stats.cases, report.stats.maxErrorOverBound});
    if (options.writeSummary) WriteJsonAtomically(options.outDir + "/summary.json", FuzzSummaryJson(options, report));
    return report;
}

}  // namespace slr
