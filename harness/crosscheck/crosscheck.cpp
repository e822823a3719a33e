// SPDX-License-Identifier: MIT
// The main job: the suite's scenes (scene_check.cpp) and a short fuzz campaign, in one report.
#include "harness/crosscheck/crosscheck.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/geometry.h"
#include "harness/crosscheck/scene_check.h"
#include "harness/errors.h"
#include "harness/fuzz/fuzz.h"
#include "harness/gl/gl_raster.h"
#include "harness/io/image_compare.h"
#include "harness/io/scene_io.h"
#include "harness/povray/pov_shadows.h"
#include "harness/report/junit.h"
#include "harness/report/report.h"
#include "harness/report/report_data.h"
#include "harness/report/report_files.h"
#include "harness/report/summary_file.h"
#include "oracle/error_budget.h"
#include "oracle/polygon_check.h"
#include "reference/raster.h"
#include "reference/renderer.h"
#include "reference/scanline.h"
#include "simd/renderer.h"

namespace slr {
namespace {

double Ms(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<std::string> SceneFilesIn(const std::filesystem::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ".json" && e.is_regular_file()) out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

std::vector<std::string> BundledScenes() {
    // An installed slr's suite (PREFIX/bin/slr -> PREFIX/share/slr/scenes), else a checkout's:
    // the working folder's scenes/ or the source tree's.
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    std::filesystem::path dir = exe.parent_path().parent_path() / "share" / "slr" / "scenes";
    if (ec || !std::filesystem::is_directory(dir, ec)) dir = "scenes";
    if (!std::filesystem::is_directory(dir, ec)) dir = std::filesystem::path(SLR_SOURCE_DIR) / "scenes";
    if (!std::filesystem::is_directory(dir, ec))
        throw InputError("crosscheck: no bundled scenes (looked in " + dir.string() + "); name scene files or folders");
    return SceneFilesIn(dir);
}

std::vector<std::string> ExpandSceneSuite(const std::vector<std::string>& paths) {
    std::vector<std::string> suite;
    for (const auto& p : paths) {
        std::error_code ec;
        if (!p.empty() && p[0] == '@') {  // a list: one scene file or folder per line
            const std::filesystem::path list = p.substr(1);
            std::ifstream in(list);
            if (!in) throw InputError(list.string() + ": cannot read the scene list");
            std::vector<std::string> named;
            std::string line;
            while (std::getline(in, line)) {
                while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
                if (line.empty() || line[0] == '#') continue;
                const std::filesystem::path entry(line);
                named.push_back(entry.is_absolute() ? line : (list.parent_path() / entry).string());
            }
            if (named.empty()) throw InputError(list.string() + ": the scene list names no scene");
            for (const auto& n : named)
                if (!n.empty() && n[0] == '@') throw InputError(list.string() + ": a list within a list (" + n + ")");
            const auto files = ExpandSceneSuite(named);
            suite.insert(suite.end(), files.begin(), files.end());
        } else if (std::filesystem::is_directory(p, ec)) {
            const auto files = SceneFilesIn(p);
            if (files.empty()) throw InputError(p + ": a folder without scene files (*.json)");
            suite.insert(suite.end(), files.begin(), files.end());
        } else if (std::filesystem::is_regular_file(p, ec)) {
            suite.push_back(p);
        } else {
            throw InputError(p + ": no such scene file or folder");
        }
    }
    return suite;
}

namespace {

// The run's results so far, for `slr merge` (crosscheck.h).
nlohmann::json CrosscheckSummaryJson(const CrosscheckOptions& options, const Report& report,
                                     const std::vector<std::string>& suite, const std::vector<std::size_t>& assigned,
                                     double seconds, bool complete) {
    nlohmann::json j;
    j["kind"] = "crosscheck";
    j["slr_version"] = SLR_VERSION;
    j["shard"] = options.shard;
    j["shards"] = options.shards;
    j["complete"] = complete;
    j["seconds"] = seconds;
    j["suite_size"] = suite.size();
    std::string kernelOptions;  // what a one-scene repro needs to load the same targets
    for (const auto& k : options.kernels) kernelOptions += " --kernel " + k;
    j["kernel_options"] = kernelOptions;
    nlohmann::json mine = nlohmann::json::array();
    for (std::size_t i : assigned) mine.push_back({{"suite_index", i}, {"path", suite[i]}});
    j["assigned"] = mine;
    j["targets"] = report.targets;
    std::vector<std::string> cpu;
    for (const auto& t : simd::Targets())
        if (t.available) cpu.push_back(t.name);
    j["cpu_targets"] = cpu;
    const ScenesSummary scenes = SummarizeScenes(report.scenes);
    nlohmann::json sections = nlohmann::json::array();
    for (const auto& sec : report.sections) sections.push_back(ToJson(sec));
    j["failing_scenes"] = scenes.failing;
    j["max_error_over_bound"] = scenes.maxErrorOverBound;
    j["passed"] = report.Passed();
    j["scenes"] = scenes.records;
    j["sections"] = sections;
    return j;
}

// The short fuzz campaign of the main job, as the report's section.
ReportSection RunFuzzSection(const CrosscheckOptions& options) {
    std::fprintf(stderr, "fuzz: %.0f s campaign, seed %llu\n", options.fuzzSeconds,
                 static_cast<unsigned long long>(options.fuzzSeed));
    FuzzOptions fo;
    fo.seed = options.fuzzSeed;
    fo.seconds = options.fuzzSeconds;
    fo.outDir = options.reportDir + "/fuzz";
    fo.shard = options.shard;  // a sharded cross-check shards its campaign alike
    fo.shards = options.shards;
    fo.faults = options.faults;
    const FuzzReport fr = RunFuzz(fo);
    ReportSection sec;
    sec.svg = TimelineSvg(fr.timeline);
    sec.title = "Fuzz campaign (slr fuzz --seed " + std::to_string(options.fuzzSeed) + ", " +
                std::to_string(int(options.fuzzSeconds)) + " s)";
    sec.passed = fr.stats.failures == 0;
    sec.lines = fr.SummaryLines();
    for (const auto& [sig, b] : fr.buckets) {
        const std::string rel =
            std::filesystem::relative(b.reducedScene.empty() ? b.firstCaseDir + "/scene.json" : b.reducedScene,
                                      options.reportDir)
                .string();
        sec.links.push_back(
            {sig + ": " + (b.reducedScene.empty() ? "case" : "reduced case") + " (" + b.command + ")", rel});
    }
    for (const auto& l : sec.lines) std::fprintf(stderr, "  %s\n", l.c_str());
    return sec;
}

}  // namespace

int RunCrosscheck(const CrosscheckOptions& options) {
    const std::vector<std::string> suite = options.scenes.empty() ? BundledScenes() : ExpandSceneSuite(options.scenes);
    if (suite.empty()) throw InputError("crosscheck: no scene files");
    if (options.shards < 1 || options.shard < 0 || options.shard >= options.shards)
        throw InputError("crosscheck: shard " + std::to_string(options.shard) + " of " +
                         std::to_string(options.shards));
    std::vector<std::size_t> assigned;
    for (std::size_t i = std::size_t(options.shard); i < suite.size(); i += std::size_t(options.shards))
        assigned.push_back(i);
    std::filesystem::create_directories(options.reportDir);
    const auto start = std::chrono::steady_clock::now();
    Report report;
    report.title = "slr cross-check";
    if (options.shards > 1)
        report.title += " (shard " + std::to_string(options.shard) + " of " + std::to_string(options.shards) + ")";
    for (const auto& t : simd::Targets())
        report.targets.push_back(std::string(t.name) + (t.available ? "" : " (not on this CPU)"));
    // The last benchmark run, copied beside the report (its page and plots), if there is one.
    if (!options.benchmarks.empty() && std::filesystem::exists(options.benchmarks + "/index.html")) {
        const std::filesystem::path to = std::filesystem::path(options.reportDir) / "benchmarks";
        std::filesystem::create_directories(to);
        for (const auto& e : std::filesystem::directory_iterator(options.benchmarks)) {
            const std::string ext = e.path().extension().string();
            if (ext != ".html" && ext != ".svg" && ext != ".md") continue;
            std::error_code ec;
            std::filesystem::copy_file(e.path(), to / e.path().filename(),
                                       std::filesystem::copy_options::overwrite_existing, ec);
        }
        report.benchmarks = "benchmarks/index.html";
    }
    auto writeSummary = [&](bool complete) {
        const nlohmann::json summary =
            CrosscheckSummaryJson(options, report, suite, assigned, Ms(start) / 1000, complete);
        WriteJsonAtomically(options.reportDir + "/summary.json", summary);
        if (complete && !options.junit.empty()) WriteJunitFile(summary, options.reportDir, options.junit);
    };
    writeSummary(false);  // a shard that stops before its first scene still says which it had
    ReportFiles files(options.reportDir);

    for (std::size_t k = 0; k < assigned.size(); ++k) {
        std::fprintf(stderr, "[%zu/%zu] %s\n", k + 1, assigned.size(),
                     std::filesystem::path(suite[assigned[k]]).stem().string().c_str());
        report.scenes.push_back(CheckScene(options, suite[assigned[k]], assigned[k], files));
        WriteReport(report, options.reportDir);  // after every scene: a stopped run keeps its results
        writeSummary(false);
    }
    if (options.fuzzSeconds > 0) report.sections.push_back(RunFuzzSection(options));
    WriteReport(report, options.reportDir);
    writeSummary(true);
    const bool passed = report.Passed();
    std::fprintf(stderr, "crosscheck: %s; report: %s/index.html\n", passed ? "all passed" : "FAILURES",
                 options.reportDir.c_str());
    return passed ? 0 : 1;
}

}  // namespace slr
