// SPDX-License-Identifier: MIT
// A campaign's summary: the lines printed at its end, summary.json, and FuzzStats as JSON.
#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/fuzz/fuzz.h"
#include "oracle/error_budget.h"
#include "simd/dispatch.h"

namespace slr {

std::vector<std::string> FuzzReport::SummaryLines() const {
    std::vector<std::string> lines;
    std::ostringstream s;
    s << stats.cases << " cases in " << seconds << " s (" << (seconds > 0 ? double(stats.cases) / seconds : 0)
      << " cases/s), " << stats.failures << " failing, " << stats.covered << " covered samples compared";
    lines.push_back(s.str());
    std::ostringstream amb;
    amb << "ambiguous (counted, checked with the widened bound or skipped as ties): " << stats.colourAmbiguous
        << " colour, " << stats.depthAmbiguous << " depth, " << stats.shadowAmbiguous << " shadow, "
        << stats.metamorphicAmbiguous
        << " metamorphic; decisions flipped (within the budget's allowance, apart from max error/bound): "
        << stats.shadowFlips << " shadow samples (at most " << stats.mostShadowFlipsInCase
        << " in one case on one target), " << stats.lightingFlips
        << " lighting samples; translation check not applicable (clipping, coordinates beyond 10, shadow maps): "
        << stats.metamorphicSkipped << " cases";
    lines.push_back(amb.str());
    lines.push_back("two-thread frames identical to one-thread frames (first target, two frames each): " +
                    std::to_string(stats.twoThreadCases) + " cases (the helper thread took part in " +
                    std::to_string(stats.twoThreadHelperCases) + ")");
    std::ostringstream more;
    more << "depth outcomes the exact depths left open, decided by the kernel's own depths: "
         << stats.depthDecidedByKernel << " (" << stats.depthKernelTies
         << " exact float ties); shadow-ambiguous volume samples checked under the stencil's own decisions: "
         << stats.stencilDecided << "; RGBA8 frames checked: " << stats.rgba8Frames
         << "; cases with several tiles: " << stats.multiTileCases << ", with a closed mesh: " << stats.closedMeshCases;
    lines.push_back(more.str());
    std::ostringstream shared;
    shared << "shared stage vs the independent projection: " << stats.sharedStageTriangles << " triangles, "
           << stats.sharedStageVertices << " vertices and " << stats.sharedStageNormals
           << " vertex normals (summed from their faces) checked, " << stats.sharedStageAmbiguous
           << " within rounding of a decision (counted, not checked), dropped-triangle counts equal in "
           << stats.sharedStageExactCounts
           << " cases (bounded below in the others); vectorised front end vs the "
              "shared scalar stage and set-up, bit for bit: "
           << stats.frontEndTriangles << " screen triangles";
    lines.push_back(shared.str());
    if (!stats.polygons.empty()) {
        const auto count = [&](const char* k) { return stats.polygons.count(k) ? stats.polygons.at(k) : 0; };
        std::ostringstream pg;
        pg << "polygons: " << count("cases") << " cases, " << count("scanned")
           << " scanned (rows against the direct evaluation: " << count("rows_checked")
           << ", frames whose coverage is the fan's: " << count("fan_coverage_frames")
           << "); drawn as fans (counted): " << count("fanned_clipped") << " clipped, " << count("fanned_not_convex")
           << " bent by snapping, " << count("fanned_degenerate") << " of no area; " << count("culled") << " culled";
        lines.push_back(pg.str());
    }
    if (!stats.gl.empty()) {
        const auto count = [&](const char* k) { return stats.gl.count(k) ? stats.gl.at(k) : 0; };
        lines.push_back("GL leg (llvmpipe): " + std::to_string(count("cases")) + " cases, " +
                        std::to_string(count("samples")) + " samples compared, " + std::to_string(count("ties")) +
                        " depth ties and " + std::to_string(count("excluded_samples")) +
                        " samples of triangles beyond GL's range counted, not compared");
    }
    if (!stats.shadowCases.empty()) {
        std::ostringstream sh;
        sh << "cases with shadows:";
        for (const auto& [method, n] : stats.shadowCases)
            if (method != kGouraudShadowCases) sh << " " << method << " " << n;
        if (const auto g = stats.shadowCases.find(kGouraudShadowCases); g != stats.shadowCases.end())
            sh << "; of them with Gouraud shading (each light's term shadowed apart) " << g->second;
        lines.push_back(sh.str());
    }
    for (const auto& [target, worst] : stats.maxErrorOverBound) {
        std::ostringstream t;
        t << "  " << target << ": max |simd - reference| / bound = " << worst
          << (worst <= 1 ? " (within)" : " (BEYOND)");
        if (const auto lib = simd::ParseTarget(target); lib && simd::Info(*lib).library)
            t << "; its budget from the declared " << simd::ArithmeticOf(*lib).Description();
        lines.push_back(t.str());
    }
    for (const auto& [sig, b] : buckets) {
        std::ostringstream f;
        f << "failure '" << sig << "': " << b.count << " case(s); first in " << b.firstCaseDir;
        if (!b.reducedScene.empty())
            f << "; reduced to " << b.reducedTriangles << " triangle(s), " << b.reducedLights
              << " light(s): " << b.command;
        lines.push_back(f.str());
    }
    return lines;
}

nlohmann::json FuzzSummaryJson(const FuzzOptions& options, const FuzzReport& report) {
    const FuzzStats& st = report.stats;
    nlohmann::json j;
    j["kind"] = "fuzz";
    j["slr_version"] = SLR_VERSION;
    j["seed"] = options.seed;
    j["max_triangles"] = options.maxTriangles;
    j["jobs"] = options.jobs;
    j["shard"] = options.shard;
    j["shards"] = options.shards;
    j["complete"] = report.complete;
    j["cases"] = st.cases;
    j["failing_cases"] = st.failures;
    j["seconds"] = report.seconds;
    j["cases_per_second"] = report.seconds > 0 ? double(st.cases) / report.seconds : 0.0;
    j["covered_samples"] = st.covered;
    j["ambiguous"] = {{"colour", st.colourAmbiguous},
                      {"depth", st.depthAmbiguous},
                      {"shadow", st.shadowAmbiguous},
                      {"metamorphic", st.metamorphicAmbiguous},
                      {"translation_not_applicable", st.metamorphicSkipped},
                      {"shared_stage", st.sharedStageAmbiguous}};
    j["checked"] = {{"two_thread_cases", st.twoThreadCases},
                    {"two_thread_cases_with_helper", st.twoThreadHelperCases},
                    {"depth_decided_by_kernel", st.depthDecidedByKernel},
                    {"depth_kernel_ties", st.depthKernelTies},
                    {"stencil_decided", st.stencilDecided},
                    {"rgba8_frames", st.rgba8Frames},
                    {"multi_tile_cases", st.multiTileCases},
                    {"closed_mesh_cases", st.closedMeshCases},
                    {"shared_stage_triangles", st.sharedStageTriangles},
                    {"shared_stage_vertices", st.sharedStageVertices},
                    {"shared_stage_normals", st.sharedStageNormals},
                    {"front_end_triangles", st.frontEndTriangles}};
    j["shadow_flips"] = {{"samples", st.shadowFlips}, {"most_in_one_case", st.mostShadowFlipsInCase}};
    j["lighting_flips"] = st.lightingFlips;
    j["shadow_cases"] = st.shadowCases;
    j["polygons"] = st.polygons;
    j["gl"] = st.gl;
    j["max_error_over_bound"] = st.maxErrorOverBound;
    std::vector<std::string> targets;
    for (const auto& t : simd::Targets())
        if (t.available) targets.push_back(t.name);
    j["cpu_targets"] = targets;
    nlohmann::json arithmetic = nlohmann::json::object();  // the kernel libraries' declared budgets
    for (const auto& t : simd::Targets())
        if (t.library) arithmetic[t.name] = simd::ArithmeticOf(t.target).Description();
    if (!arithmetic.empty()) j["library_arithmetic"] = arithmetic;
    nlohmann::json failures = nlohmann::json::object();
    for (const auto& [signature, b] : report.buckets) {
        nlohmann::json f = {{"cases", b.count}, {"first_case", b.firstCase}, {"first_case_dir", b.firstCaseDir}};
        if (!b.reducedScene.empty()) {
            f["reduced_scene"] = b.reducedScene;
            f["reduced_triangles"] = b.reducedTriangles;
            f["reduced_lights"] = b.reducedLights;
            f["repro"] = b.command;
        }
        failures[signature] = f;
    }
    j["failures"] = failures;
    return j;
}

nlohmann::json FuzzStatsJson(const FuzzStats& s) {
    return {{"cases", s.cases},
            {"failures", s.failures},
            {"covered", s.covered},
            {"colour_ambiguous", s.colourAmbiguous},
            {"depth_ambiguous", s.depthAmbiguous},
            {"shadow_ambiguous", s.shadowAmbiguous},
            {"shadow_flips", s.shadowFlips},
            {"most_shadow_flips_in_case", s.mostShadowFlipsInCase},
            {"lighting_flips", s.lightingFlips},
            {"metamorphic_ambiguous", s.metamorphicAmbiguous},
            {"metamorphic_skipped", s.metamorphicSkipped},
            {"two_thread_cases", s.twoThreadCases},
            {"two_thread_helper_cases", s.twoThreadHelperCases},
            {"depth_decided_by_kernel", s.depthDecidedByKernel},
            {"depth_kernel_ties", s.depthKernelTies},
            {"stencil_decided", s.stencilDecided},
            {"rgba8_frames", s.rgba8Frames},
            {"multi_tile_cases", s.multiTileCases},
            {"closed_mesh_cases", s.closedMeshCases},
            {"shared_stage_vertices", s.sharedStageVertices},
            {"shared_stage_triangles", s.sharedStageTriangles},
            {"shared_stage_ambiguous", s.sharedStageAmbiguous},
            {"shared_stage_exact_counts", s.sharedStageExactCounts},
            {"shared_stage_normals", s.sharedStageNormals},
            {"front_end_triangles", s.frontEndTriangles},
            {"shadow_cases", s.shadowCases},
            {"polygons", s.polygons},
            {"gl", s.gl},
            {"max_error_over_bound", s.maxErrorOverBound}};
}

FuzzStats FuzzStatsFromJson(const nlohmann::json& j) {
    FuzzStats s;
    s.cases = j.at("cases"), s.failures = j.at("failures"), s.covered = j.at("covered");
    s.colourAmbiguous = j.at("colour_ambiguous"), s.depthAmbiguous = j.at("depth_ambiguous");
    s.shadowAmbiguous = j.at("shadow_ambiguous"), s.metamorphicAmbiguous = j.at("metamorphic_ambiguous");
    s.metamorphicSkipped = j.at("metamorphic_skipped"), s.twoThreadCases = j.at("two_thread_cases");
    s.twoThreadHelperCases = j.at("two_thread_helper_cases"), s.depthDecidedByKernel = j.at("depth_decided_by_kernel");
    s.depthKernelTies = j.at("depth_kernel_ties"), s.rgba8Frames = j.at("rgba8_frames");
    s.stencilDecided = j.value("stencil_decided", std::size_t{0});  // (absent in older summaries)
    s.multiTileCases = j.at("multi_tile_cases"), s.closedMeshCases = j.at("closed_mesh_cases");
    s.sharedStageVertices = j.at("shared_stage_vertices"), s.sharedStageTriangles = j.at("shared_stage_triangles");
    s.sharedStageAmbiguous = j.at("shared_stage_ambiguous");
    s.sharedStageExactCounts = j.value("shared_stage_exact_counts", std::size_t{0});  // (absent in older summaries)
    s.frontEndTriangles = j.value("front_end_triangles", std::size_t{0});             // (absent in older summaries)
    s.sharedStageNormals = j.value("shared_stage_normals", std::size_t{0});           // (absent in older summaries)
    s.shadowFlips = j.value("shadow_flips", std::size_t{0});                          // (absent in older summaries)
    s.mostShadowFlipsInCase = j.value("most_shadow_flips_in_case", std::size_t{0});
    s.lightingFlips = j.value("lighting_flips", std::size_t{0});
    s.shadowCases = j.at("shadow_cases").get<std::map<std::string, std::size_t>>();
    s.polygons = j.at("polygons").get<std::map<std::string, std::size_t>>();
    if (j.contains("gl")) s.gl = j.at("gl").get<std::map<std::string, std::size_t>>();
    s.maxErrorOverBound = j.at("max_error_over_bound").get<std::map<std::string, double>>();
    return s;
}

}  // namespace slr
