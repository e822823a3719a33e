// SPDX-License-Identifier: MIT
// HTML report writer.
#include "harness/report.h"

#include <ctime>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "harness/errors.h"

namespace slr {

std::string HtmlEscape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

namespace {

std::string Escape(const std::string& s) { return HtmlEscape(s); }

std::string Cell(const std::string& status, const std::string& detail) {
    const char* cls = status == "pass" ? "pass" : status.rfind("skipped", 0) == 0 ? "skip" : "fail";
    return "<td class=\"" + std::string(cls) + "\"><b>" + Escape(status) + "</b><br><small>" + Escape(detail) + "</small></td>";
}

std::string Fixed(double v, int digits) {
    std::ostringstream s;
    s.precision(digits);
    s << v;
    return s.str();
}

std::string Figure(const std::string& src, const std::string& caption) {
    if (src.empty()) return "";
    return "<figure><img src=\"" + Escape(src) + "\" alt=\"" + Escape(caption) + "\"><figcaption>" + Escape(caption) +
           "</figcaption></figure>";
}

}  // namespace

const char* const kReportCss =
    "body{font-family:sans-serif;margin:1.5em;max-width:1400px}table{border-collapse:collapse}"
    "td,th{border:1px solid #bbb;padding:4px 8px;vertical-align:top}.pass{background:#dfd}.fail{background:#fbb}"
    ".skip{background:#eee}figure{display:inline-block;margin:4px}figcaption{font-size:small}"
    "img{image-rendering:pixelated;max-width:420px}small{color:#333}";

bool SceneReport::Passed() const {
    if (!error.empty()) return false;
    for (const auto& t : targets)
        if (t.status == "FAIL") return false;
    return povStatus != "FAIL" && shadowMaskStatus != "FAIL";
}

std::vector<std::string> SceneReport::Files() const {
    std::vector<std::string> files;
    for (const std::string& f : {referenceImage, povImage, povDiffImage})
        if (!f.empty()) files.push_back(f);
    if (!referenceImage.empty()) files.push_back(name + "_reference.exr");
    if (!povImage.empty()) files.push_back(name + ".pov");
    for (const auto& t : targets)
        if (!t.ratioImage.empty()) files.push_back(t.ratioImage);
    return files;
}

bool Report::Passed() const {
    for (const auto& s : scenes)
        if (!s.Passed()) return false;
    for (const auto& s : sections)
        if (!s.passed) return false;
    return true;
}

void WriteReport(const Report& report, const std::string& dir) {
    std::ostringstream h;
    const std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
    h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << Escape(report.title)
      << "</title>\n<style>" << kReportCss << "</style></head><body>\n";
    h << "<h1>" << Escape(report.title) << ": " << (report.Passed() ? "all passed" : "FAILURES") << "</h1>\n";
    h << "<p>" << date << ". SIMD targets: ";
    for (std::size_t i = 0; i < report.targets.size(); ++i) h << (i ? ", " : "") << Escape(report.targets[i]);
    h << ". SIMD is checked against the reference's derived float32 error budget (simd/error_budget.h); "
         "POV-Ray against the 16-bit reference, interior pixels within 2/65535, edge pixels by the "
         "position-tolerant rule (counted).</p>\n";

    h << "<h2>Summary</h2>\n<table><tr><th>scene</th>";
    if (!report.scenes.empty())
        for (const auto& t : report.scenes.front().targets) h << "<th>simd " << Escape(t.target) << "</th>";
    h << "<th>POV-Ray</th><th>shadows vs POV-Ray's</th><th>times (ms)</th></tr>\n";
    for (const auto& s : report.scenes) {
        h << "<tr><td><a href=\"#" << Escape(s.name) << "\">" << Escape(s.name) << "</a><br><small>" << s.width << "x"
          << s.height << ", " << s.triangles << " triangles</small></td>";
        if (!s.error.empty()) {
            h << Cell("FAIL", s.error) << "</tr>\n";
            continue;
        }
        for (const auto& t : s.targets) {
            h << Cell(t.status, t.status.rfind("skipped", 0) == 0
                                    ? ""
                                    : "max err/bound " + Fixed(t.maxErrorOverBound, 3) + ", ambiguous " +
                                          std::to_string(t.ambiguous));
        }
        h << Cell(s.povStatus, s.povStatus == "pass" || s.povStatus == "FAIL"
                                   ? std::to_string(s.pov.failing) + " failing interior; edge pixels " +
                                         std::to_string(s.pov.edgePixels) + ": " + std::to_string(s.pov.edgeMatched) +
                                         " matched either side, " + std::to_string(s.pov.edgeUnmatched) +
                                         " unmatched (" + std::to_string(s.povShadowEdges) +
                                         " for a shadow boundary); max " + Fixed(s.pov.maxError * 65535, 4) + " LSB"
                                   : "");
        h << (s.shadowMaskStatus.empty() ? std::string("<td>-</td>") : Cell(s.shadowMaskStatus, s.shadowMasks));
        h << "<td><small>reference " << Fixed(s.referenceMs, 4);
        for (const auto& t : s.targets)
            if (t.ms > 0) h << "<br>" << Escape(t.target) << " " << Fixed(t.ms, 4);
        if (s.povMs > 0) h << "<br>POV-Ray " << Fixed(s.povMs, 4);
        h << "</small></td></tr>\n";
    }
    h << "</table>\n";

    for (const auto& sec : report.sections) {
        h << "<h2>" << Escape(sec.title) << ": " << (sec.passed ? "pass" : "FAIL") << "</h2>\n<pre>";
        for (const auto& l : sec.lines) h << Escape(l) << "\n";
        h << "</pre>\n";
        if (!sec.links.empty()) {
            h << "<ul>";
            for (const auto& [text, href] : sec.links) h << "<li><a href=\"" << Escape(href) << "\">" << Escape(text) << "</a></li>";
            h << "</ul>\n";
        }
    }

    for (const auto& s : report.scenes) {
        h << "<h2 id=\"" << Escape(s.name) << "\">" << Escape(s.name) << "</h2>\n<p><small>" << Escape(s.path) << ": "
          << Escape(s.settings) << "</small></p>\n";
        if (!s.error.empty()) {
            h << "<p class=\"fail\">" << Escape(s.error) << "</p>\n";
            continue;
        }
        h << Figure(s.referenceImage, "reference") << Figure(s.povImage, "POV-Ray")
          << Figure(s.povDiffImage, "|reference - POV-Ray| (log: dark red 1 LSB ... white 4096 LSB; blue: edge rule)");
        for (const auto& t : s.targets)
            h << Figure(t.ratioImage, "simd " + t.target + ": |simd - reference| / bound (red 0.5, yellow 1, white >= 2)");
        h << "\n<pre>";
        for (const auto& t : s.targets) h << "simd " << Escape(t.target) << ": " << Escape(t.status) << ". " << Escape(t.summary) << "\n";
        h << "POV-Ray: " << Escape(s.povStatus);
        if (s.povStatus == "pass" || s.povStatus == "FAIL") h << ". Edge pixels: " << Escape(s.povEdgeRule) << ". " << Escape(s.pov.summary);
        if (!s.shadowMaskStatus.empty()) h << "\nShadow masks: " << Escape(s.shadowMaskStatus) << ". " << Escape(s.shadowMasks);
        h << "</pre>\n";
    }
    h << "</body></html>\n";
    std::ofstream out(dir + "/index.html");
    out << h.str();
    if (!out) throw InputError(dir + "/index.html: cannot write the report");
}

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
                           {"summary", t.summary},
                           {"ratio_image", t.ratioImage}});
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
            {"targets", targets},
            {"povray",
             {{"status", s.povStatus},
              {"ms", s.povMs},
              {"image", s.povImage},
              {"diff_image", s.povDiffImage},
              {"edge_rule", s.povEdgeRule},
              {"failing", s.pov.failing},
              {"edge_pixels", s.pov.edgePixels},
              {"edge_matched", s.pov.edgeMatched},
              {"edge_unmatched", s.pov.edgeUnmatched},
              {"shadow_edge_pixels", s.povShadowEdges},
              {"max_error", s.pov.maxError},
              {"summary", s.pov.summary}}},
            {"shadow_masks", {{"status", s.shadowMaskStatus}, {"summary", s.shadowMasks}}}};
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
        Read(tj, "summary", t.summary);
        Read(tj, "ratio_image", t.ratioImage);
        s.targets.push_back(t);
    }
    Read(j, "povray", pov);
    Read(pov, "status", s.povStatus);
    Read(pov, "ms", s.povMs);
    Read(pov, "image", s.povImage);
    Read(pov, "diff_image", s.povDiffImage);
    Read(pov, "edge_rule", s.povEdgeRule);
    Read(pov, "failing", s.pov.failing);
    Read(pov, "edge_pixels", s.pov.edgePixels);
    Read(pov, "edge_matched", s.pov.edgeMatched);
    Read(pov, "edge_unmatched", s.pov.edgeUnmatched);
    Read(pov, "shadow_edge_pixels", s.povShadowEdges);
    Read(pov, "max_error", s.pov.maxError);
    Read(pov, "summary", s.pov.summary);
    Read(j, "shadow_masks", masks);
    Read(masks, "status", s.shadowMaskStatus);
    Read(masks, "summary", s.shadowMasks);
    return s;
}

nlohmann::json ToJson(const ReportSection& sec) {
    nlohmann::json links = nlohmann::json::array();
    for (const auto& [text, href] : sec.links) links.push_back({{"text", text}, {"href", href}});
    return {{"title", sec.title}, {"passed", sec.passed}, {"lines", sec.lines}, {"links", links}};
}

ReportSection ReportSectionFromJson(const nlohmann::json& j) {
    if (!j.is_object()) throw InputError("summary: a section record is not an object");
    ReportSection sec;
    Read(j, "title", sec.title);
    Read(j, "passed", sec.passed);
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
