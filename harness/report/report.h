// SPDX-License-Identifier: MIT
// The static HTML report of a cross-check: a summary table and the evidence images; and the
// same results as JSON (OUT/summary.json), from which `slr merge` rebuilds one report of many
// shards.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace slr {

struct TargetReport {
    std::string target, status;  // "pass", "FAIL", "skipped: ..."
    bool passed = false;
    double ms = 0;
    // From simd::Agreement: the worst |simd - reference| / bound, the ambiguous samples (colour
    // and depth), its one-line summary.
    double maxErrorOverBound = 0;
    std::size_t ambiguous = 0;
    // Samples whose shadow or lighting decision differs (simd::Agreement::shadowFlips, ...).
    std::size_t shadowFlips = 0, lightingFlips = 0;
    std::string summary;
    std::string decider;                   // on failure, what failed ("90 coverage px"); else empty
    std::string ratioImage;                // |simd - reference| / bound heat map (log scale)
    std::string image;                     // the target's frame
    std::vector<std::uint64_t> histogram;  // of error/bound (report_data.h's bins)
};

// The POV-Ray comparison's figures (from CompareResult).
struct PovFigures {
    std::size_t failing = 0, edgePixels = 0, edgeMatched = 0, edgeUnmatched = 0;
    // two_sided "facing" scenes: samples the per-sample rule (POV-Ray's) lights on the other
    // side; POV-Ray is compared with the reference under its rule, these are counted.
    std::size_t sideRuleSamples = 0;
    double maxError = 0;
    std::string summary;
};

struct SceneReport {
    std::string name, path, settings, error;
    int width = 0, height = 0;
    std::size_t triangles = 0;
    double referenceMs = 0, povMs = 0;
    std::string referenceImage, povImage, povDiffImage, povStatus, povEdgeRule;
    std::string referenceExr, povScene;
    // The GL leg (harness/gl/gl_raster.h): "pass", "FAIL" or "skipped: why"; its figures and layer.
    std::string glStatus, glSummary, glDiffImage;
    std::size_t glCompared = 0, glTies = 0, glDiffering = 0,
                glExcluded = 0;  // the float reference (with --exr) and the exported .pov.gz, or empty
    PovFigures pov;
    std::size_t povShadowEdges = 0;  // POV-Ray edge pixels for a shadow boundary alone
    // Scenes with scanned Gouraud or Phong polygons: POV-Ray is compared with their fans, and
    // this says so, with the scanned frame's difference from the fan's (and its picture).
    std::string povPolygonNote, scanVsFanImage;
    // Shadowed scenes: the scene's method against POV-Ray's shadow rule (ShadowMaskAgreement).
    std::string shadowMaskStatus, shadowMasks;  // status: "", "pass" or "FAIL"
    std::vector<TargetReport> targets;

    std::size_t suiteIndex = 0;  // its place in the whole suite (before sharding)
    std::string pixelScript;     // the readout's data (report_data.h)

    bool Passed() const;
    // The files of the report folder it refers to (images, the exported .pov, the EXR).
    std::vector<std::string> Files() const;
};

// A section of extra results (e.g. the fuzz campaign), as pre-formatted lines.
struct ReportSection {
    std::string title;
    bool passed = true;
    std::string svg;  // a plot above the lines (inline SVG), or empty
    std::vector<std::string> lines;
    std::vector<std::pair<std::string, std::string>> links;  // text, relative href
};

struct Report {
    std::string title;
    std::vector<std::string> targets;
    // The header: where and when (filled by WriteReport when empty).
    std::string commit, cpu, date;
    std::string benchmarks;  // relative link to the benchmarks' page, if the report has one
    std::vector<SceneReport> scenes;
    std::vector<ReportSection> sections;
    bool Passed() const;
};

// For the other pages of a report folder (the fuzz campaign page of `slr merge`).
std::string HtmlEscape(const std::string& text);
extern const char* const kReportCss;

// Writes dir/index.html (self-contained: inline CSS, relative image links).
void WriteReport(const Report& report, const std::string& dir);

// A scene's or a section's results as JSON and back (what summary.json holds per scene); a
// document that is not such a record throws InputError naming the missing field.
nlohmann::json ToJson(const SceneReport& scene);
nlohmann::json ToJson(const ReportSection& section);
SceneReport SceneReportFromJson(const nlohmann::json& j);
// The scenes' records (ToJson), how many failed, and the largest error/bound of each target
// that ran (what a cross-check's summary and a merged one hold).
struct ScenesSummary {
    std::vector<nlohmann::json> records;
    std::size_t failing = 0;
    std::map<std::string, double> maxErrorOverBound;
};
ScenesSummary SummarizeScenes(const std::vector<SceneReport>& scenes);
ReportSection ReportSectionFromJson(const nlohmann::json& j);

}  // namespace slr
