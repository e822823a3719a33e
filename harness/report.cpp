// SPDX-License-Identifier: MIT
// HTML report writer.
#include "harness/report.h"

#include <ctime>
#include <fstream>
#include <sstream>

#include "harness/errors.h"

namespace slr {
namespace {

std::string Escape(const std::string& s) {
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

bool SceneReport::Passed() const {
    if (!error.empty()) return false;
    for (const auto& t : targets)
        if (t.status == "FAIL") return false;
    return povStatus != "FAIL" && shadowMaskStatus != "FAIL";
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
      << "</title>\n<style>body{font-family:sans-serif;margin:1.5em;max-width:1400px}table{border-collapse:collapse}"
         "td,th{border:1px solid #bbb;padding:4px 8px;vertical-align:top}.pass{background:#dfd}.fail{background:#fbb}"
         ".skip{background:#eee}figure{display:inline-block;margin:4px}figcaption{font-size:small}"
         "img{image-rendering:pixelated;max-width:420px}small{color:#333}</style></head><body>\n";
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
            const auto& a = t.agreement;
            h << Cell(t.status, t.status.rfind("skipped", 0) == 0
                                    ? ""
                                    : "max err/bound " + Fixed(a.maxErrorOverBound, 3) + ", ambiguous " +
                                          std::to_string(a.colourAmbiguous + a.depthAmbiguous));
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
        for (const auto& t : s.targets) h << "simd " << Escape(t.target) << ": " << Escape(t.status) << ". " << Escape(t.agreement.Summary()) << "\n";
        h << "POV-Ray: " << Escape(s.povStatus);
        if (s.povStatus == "pass" || s.povStatus == "FAIL") h << ". Edge pixels: " << Escape(s.povEdgeRule) << ". " << Escape(s.pov.Summary());
        if (!s.shadowMaskStatus.empty()) h << "\nShadow masks: " << Escape(s.shadowMaskStatus) << ". " << Escape(s.shadowMasks);
        h << "</pre>\n";
    }
    h << "</body></html>\n";
    std::ofstream out(dir + "/index.html");
    out << h.str();
    if (!out) throw InputError(dir + "/index.html: cannot write the report");
}

}  // namespace slr
