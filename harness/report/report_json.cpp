// SPDX-License-Identifier: MIT
// A scene's report and a campaign's section as the JSON records that crosscheck shards write
// and `slr merge` reads back.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/errors.h"
#include "harness/report/report.h"

namespace slr {

namespace {

// A field of a summary record; a record without it is not one.
template <typename T>
void Read(const nlohmann::json& j, const char* key, T& value) {
    const auto it = j.find(key);
    if (it == j.end()) throw InputError(std::string("summary: a record has no '") + key + "'");
    try {
        value = it->get<T>();
    } catch (const nlohmann::json::exception&) {
        throw InputError(std::string("summary: '") + key + "' has the wrong type");
    }
}

}  // namespace

nlohmann::json ToJson(const SceneReport& s) {
    nlohmann::json targets = nlohmann::json::array();
    for (const auto& t : s.targets)
        targets.push_back({{"target", t.target},
                           {"status", t.status},
                           {"passed", t.passed},
                           {"ms", t.ms},
                           {"max_error_over_bound", t.maxErrorOverBound},
                           {"ambiguous", t.ambiguous},
                           {"shadow_flips", t.shadowFlips},
                           {"lighting_flips", t.lightingFlips},
                           {"summary", t.summary},
                           {"decider", t.decider},
                           {"ratio_image", t.ratioImage},
                           {"image", t.image},
                           {"histogram", t.histogram}});
    return {{"name", s.name},
            {"path", s.path},
            {"suite_index", s.suiteIndex},
            {"passed", s.Passed()},
            {"settings", s.settings},
            {"error", s.error},
            {"width", s.width},
            {"height", s.height},
            {"triangles", s.triangles},
            {"reference_ms", s.referenceMs},
            {"reference_image", s.referenceImage},
            {"reference_exr", s.referenceExr},
            {"pixel_script", s.pixelScript},
            {"targets", targets},
            {"povray",
             {{"status", s.povStatus},
              {"ms", s.povMs},
              {"image", s.povImage},
              {"scene", s.povScene},
              {"diff_image", s.povDiffImage},
              {"edge_rule", s.povEdgeRule},
              {"polygon_note", s.povPolygonNote},
              {"scan_vs_fan_image", s.scanVsFanImage},
              {"failing", s.pov.failing},
              {"edge_pixels", s.pov.edgePixels},
              {"edge_matched", s.pov.edgeMatched},
              {"edge_unmatched", s.pov.edgeUnmatched},
              {"side_rule_samples", s.pov.sideRuleSamples},
              {"shadow_edge_pixels", s.povShadowEdges},
              {"max_error", s.pov.maxError},
              {"summary", s.pov.summary}}},
            {"shadow_masks", {{"status", s.shadowMaskStatus}, {"summary", s.shadowMasks}}},
            {"gl",
             {{"status", s.glStatus},
              {"summary", s.glSummary},
              {"diff_image", s.glDiffImage},
              {"samples_compared", s.glCompared},
              {"ties", s.glTies},
              {"differing", s.glDiffering},
              {"excluded_samples", s.glExcluded}}}};
}

SceneReport SceneReportFromJson(const nlohmann::json& j) {
    if (!j.is_object()) throw InputError("summary: a scene record is not an object");
    SceneReport s;
    Read(j, "name", s.name);
    Read(j, "path", s.path);
    Read(j, "suite_index", s.suiteIndex);
    Read(j, "settings", s.settings);
    Read(j, "error", s.error);
    Read(j, "width", s.width);
    Read(j, "height", s.height);
    Read(j, "triangles", s.triangles);
    Read(j, "reference_ms", s.referenceMs);
    Read(j, "reference_image", s.referenceImage);
    Read(j, "reference_exr", s.referenceExr);
    Read(j, "pixel_script", s.pixelScript);
    nlohmann::json targets, pov, masks;
    Read(j, "targets", targets);
    for (const auto& tj : targets) {
        TargetReport t;
        Read(tj, "target", t.target);
        Read(tj, "status", t.status);
        Read(tj, "passed", t.passed);
        Read(tj, "ms", t.ms);
        Read(tj, "max_error_over_bound", t.maxErrorOverBound);
        Read(tj, "ambiguous", t.ambiguous);
        t.shadowFlips = tj.value("shadow_flips", std::size_t{0});  // (absent in older summaries)
        t.lightingFlips = tj.value("lighting_flips", std::size_t{0});
        Read(tj, "summary", t.summary);
        Read(tj, "decider", t.decider);
        Read(tj, "ratio_image", t.ratioImage);
        Read(tj, "image", t.image);
        Read(tj, "histogram", t.histogram);
        s.targets.push_back(t);
    }
    Read(j, "povray", pov);
    Read(pov, "status", s.povStatus);
    Read(pov, "ms", s.povMs);
    Read(pov, "image", s.povImage);
    Read(pov, "scene", s.povScene);
    Read(pov, "diff_image", s.povDiffImage);
    Read(pov, "edge_rule", s.povEdgeRule);
    Read(pov, "polygon_note", s.povPolygonNote);
    Read(pov, "scan_vs_fan_image", s.scanVsFanImage);
    Read(pov, "failing", s.pov.failing);
    Read(pov, "edge_pixels", s.pov.edgePixels);
    Read(pov, "edge_matched", s.pov.edgeMatched);
    Read(pov, "edge_unmatched", s.pov.edgeUnmatched);
    s.pov.sideRuleSamples = pov.value("side_rule_samples", std::size_t{0});  // (absent in older summaries)
    Read(pov, "shadow_edge_pixels", s.povShadowEdges);
    Read(pov, "max_error", s.pov.maxError);
    Read(pov, "summary", s.pov.summary);
    Read(j, "shadow_masks", masks);
    Read(masks, "status", s.shadowMaskStatus);
    Read(masks, "summary", s.shadowMasks);
    if (const auto gl = j.find("gl"); gl != j.end()) {  // (summaries before the GL leg have none)
        Read(*gl, "status", s.glStatus);
        Read(*gl, "summary", s.glSummary);
        Read(*gl, "diff_image", s.glDiffImage);
        Read(*gl, "samples_compared", s.glCompared);
        Read(*gl, "ties", s.glTies);
        Read(*gl, "differing", s.glDiffering);
        Read(*gl, "excluded_samples", s.glExcluded);
    }
    return s;
}

nlohmann::json ToJson(const ReportSection& sec) {
    nlohmann::json links = nlohmann::json::array();
    for (const auto& [text, href] : sec.links) links.push_back({{"text", text}, {"href", href}});
    return {{"title", sec.title}, {"passed", sec.passed}, {"svg", sec.svg}, {"lines", sec.lines}, {"links", links}};
}

ReportSection ReportSectionFromJson(const nlohmann::json& j) {
    if (!j.is_object()) throw InputError("summary: a section record is not an object");
    ReportSection sec;
    Read(j, "title", sec.title);
    Read(j, "passed", sec.passed);
    Read(j, "svg", sec.svg);
    Read(j, "lines", sec.lines);
    nlohmann::json links;
    Read(j, "links", links);
    for (const auto& l : links) {
        std::string text, href;
        Read(l, "text", text);
        Read(l, "href", href);
        sec.links.push_back({text, href});
    }
    return sec;
}

}  // namespace slr
