// SPDX-License-Identifier: MIT
// HTML report writer.
#include "harness/report/report.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "harness/errors.h"
#include "harness/report/report_assets.h"  // (generated: kPageCss, kReportScript)
#include "harness/report/report_data.h"

namespace slr {

std::string HtmlEscape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

namespace {

std::string Escape(const std::string& s) { return HtmlEscape(s); }

std::string Fixed(double v, int digits) {
    std::ostringstream s;
    s.precision(digits);
    s << v;
    return s.str();
}

}  // namespace

const char* const kReportCss =
    "body{font-family:sans-serif;margin:1.5em;max-width:1400px}table{border-collapse:collapse}"
    "td,th{border:1px solid #bbb;padding:4px 8px;vertical-align:top}.pass{background:#dfd}.fail{background:#fbb}"
    ".flips{color:#a40;white-space:nowrap}"
    ".skip{background:#eee}figure{display:inline-block;margin:4px}figcaption{font-size:small}"
    "img{image-rendering:pixelated;max-width:420px}small{color:#333}";

bool SceneReport::Passed() const {
    if (!error.empty()) return false;
    for (const auto& t : targets)
        if (t.status == "FAIL") return false;
    return povStatus != "FAIL" && shadowMaskStatus != "FAIL" && glStatus != "FAIL";
}

std::vector<std::string> SceneReport::Files() const {
    std::vector<std::string> files;
    for (const std::string& f : {referenceImage, povImage, povDiffImage, scanVsFanImage})
        if (!f.empty()) files.push_back(f);
    for (const std::string& f : {referenceExr, povScene, glDiffImage})
        if (!f.empty()) files.push_back(f);
    for (const auto& t : targets) {
        if (!t.ratioImage.empty()) files.push_back(t.ratioImage);
        if (!t.image.empty()) files.push_back(t.image);
    }
    if (!pixelScript.empty()) files.push_back(pixelScript);
    return files;
}

bool Report::Passed() const {
    for (const auto& s : scenes)
        if (!s.Passed()) return false;
    for (const auto& s : sections)
        if (!s.passed) return false;
    return true;
}

namespace {

std::string ReadCommit() {
    const std::string command = std::string("git -C '") + SLR_SOURCE_DIR + "' rev-parse --short HEAD 2>/dev/null";
    std::FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return "unknown";
    char buffer[64] = {0};
    const bool ok = std::fgets(buffer, sizeof buffer, pipe) != nullptr;
    pclose(pipe);
    std::string commit = ok ? buffer : "unknown";
    while (!commit.empty() && std::isspace(static_cast<unsigned char>(commit.back()))) commit.pop_back();
    return commit.empty() ? "unknown" : commit;
}

std::string ReadCpu() {
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);)
        if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos)
            return line.substr(line.find(':') + 2);
    return "unknown";
}

std::string Status(const SceneReport& s) {
    if (!s.Passed()) return "fail";
    bool skipped = s.povStatus.rfind("skipped", 0) == 0;
    for (const auto& t : s.targets) skipped |= t.status.rfind("skipped", 0) == 0;
    return skipped ? "skip" : "pass";
}

const char* ClassOf(const std::string& status) {
    return status == "pass" ? "pass" : status.rfind("skipped", 0) == 0 || status.empty() ? "skip" : "fail";
}

}  // namespace

namespace {

struct Totals {
    std::size_t failed = 0, skipped = 0, sectionsFailed = 0;
};

// The page's head and the header: verdict, commit, CPU, targets, date, totals.
void WriteHeader(std::ostringstream& h, const Report& report, const Totals& totals) {
    std::string date = report.date;
    if (date.empty()) {
        const std::time_t now = std::time(nullptr);
        char text[64];
        std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
        date = text;
    }
    const std::size_t failed = totals.failed, skipped = totals.skipped, sectionsFailed = totals.sectionsFailed;
    const bool passed = report.Passed();
    h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" << Escape(report.title)
      << "</title>\n<style>" << kPageCss << "</style>\n<script>" << kReportScript << "</script></head><body>\n";
    h << "<header><h1>" << Escape(report.title) << ": <span class=\"verdict " << (passed ? "pass" : "fail") << "\">"
      << (passed ? "all passed"
                 : std::to_string(failed) + (failed == 1 ? " scene" : " scenes") +
                       (sectionsFailed ? " and " + std::to_string(sectionsFailed) + " campaign" : std::string()) +
                       " FAILED")
      << "</span></h1>\n<dl>"
      << "<dt>commit</dt><dd>" << Escape(report.commit.empty() ? ReadCommit() : report.commit) << "</dd>"
      << "<dt>CPU</dt><dd>" << Escape(report.cpu.empty() ? ReadCpu() : report.cpu) << "</dd><dt>SIMD targets</dt><dd>";
    for (std::size_t i = 0; i < report.targets.size(); ++i) h << (i ? ", " : "") << Escape(report.targets[i]);
    h << "</dd><dt>date</dt><dd>" << Escape(date) << "</dd><dt>totals</dt><dd id=\"totals\">" << report.scenes.size()
      << " scenes: " << report.scenes.size() - failed - skipped << " passed, " << failed << " failed, " << skipped
      << " with a comparison skipped";
    if (!report.sections.empty())
        h << "; " << report.sections.size() - sectionsFailed << " of " << report.sections.size() << " campaigns passed";
    h << "</dd>";
    if (!report.benchmarks.empty())
        h << "<dt>benchmarks</dt><dd><a href=\"" << Escape(report.benchmarks) << "\">the last benchmark run</a></dd>";
    h << "</dl>\n<p><small>SIMD is checked against the reference's derived float32 error budget "
         "(oracle/error_budget.h): the number is the largest |simd - reference| / bound (fails above 1). POV-Ray "
         "against the 16-bit reference: interior pixels within 2/65535, edge pixels by the position-tolerant rule; "
         "the number is the count of failing pixels.</small></p></header>\n";
}

// Each time column's bars to its own slowest scene.
struct TimeColumns {
    double slowestReference = 1e-9, slowestSimd = 1e-9, slowestPov = 1e-9;
    static double FastestTarget(const SceneReport& s) {
        double fastest = 0;
        for (const auto& t : s.targets)
            if (t.ms > 0) fastest = fastest > 0 ? std::min(fastest, t.ms) : t.ms;
        return fastest;
    }
    static std::string Cell(double ms, double slowest) {
        if (ms <= 0) return std::string("<td class=\"num\">-</td>");
        return "<td class=\"num\">" + Fixed(ms, 4) +
               "<div class=\"bar\" style=\"width:" + Fixed(std::max(2.0, 80 * ms / slowest), 3) + "px\"></div></td>";
    }
};

// One scene's row of the summary table.
void WriteSummaryRow(std::ostringstream& h, const SceneReport& s, const TimeColumns& times) {
    h << "<tr class=\"scene-row\" data-status=\"" << Status(s) << "\" data-scene=\"" << Escape(s.name) << "\"><td>";
    if (!s.referenceImage.empty())
        h << "<a href=\"#" << Escape(s.name) << "\"><img class=\"thumb\" src=\"" << Escape(s.referenceImage)
          << "\" alt=\"" << Escape(s.name) << "\"></a>";
    h << "</td><td><a href=\"#" << Escape(s.name) << "\">" << Escape(s.name) << "</a><br><small>" << s.width << "x"
      << s.height << ", " << s.triangles << " triangles</small></td>";
    if (!s.error.empty()) {
        h << "<td class=\"fail\" colspan=\"" << s.targets.size() + 3 << "\"><b>error</b> " << Escape(s.error)
          << "</td><td colspan=\"3\"></td></tr>\n";
        return;
    }
    for (const auto& t : s.targets) {
        const bool skip = t.status.rfind("skipped", 0) == 0;
        h << "<td class=\"" << ClassOf(t.status) << "\" title=\"" << Escape(skip ? t.status : t.summary) << "\"><b>"
          << (skip ? "skipped" : Escape(t.status)) << "</b>"
          << (skip                 ? ""
              : !t.decider.empty() ? " " + Escape(t.decider)
                                   : " " + Fixed(t.maxErrorOverBound, 3))
          << (skip || t.shadowFlips == 0 ? ""
                                         : " <span class=\"flips\">&middot; " + std::to_string(t.shadowFlips) +
                                               (t.shadowFlips == 1 ? " shadow flip" : " shadow flips") + "</span>")
          << "</td>";
    }
    const bool povRan = s.povStatus == "pass" || s.povStatus == "FAIL";
    h << "<td class=\"" << ClassOf(s.povStatus) << "\" title=\"" << Escape(povRan ? s.pov.summary : s.povStatus)
      << "\"><b>" << (povRan ? s.povStatus : "skipped") << "</b>"
      << (povRan ? " " + std::to_string(s.pov.failing) + " failing px" : "") << "</td>";
    if (s.shadowMaskStatus.empty())
        h << "<td>-</td>";
    else
        h << "<td class=\"" << ClassOf(s.shadowMaskStatus) << "\" title=\"" << Escape(s.shadowMasks) << "\"><b>"
          << Escape(s.shadowMaskStatus) << "</b></td>";
    if (s.glStatus.empty()) {
        h << "<td>-</td>";
    } else {
        const bool glRan = s.glStatus == "pass" || s.glStatus == "FAIL";
        h << "<td class=\"" << ClassOf(s.glStatus) << "\" title=\"" << Escape(glRan ? s.glSummary : s.glStatus)
          << "\"><b>" << (glRan ? (s.glDiffering == 0 ? "identical" : "FAIL") : "skipped") << "</b>"
          << (glRan && s.glDiffering > 0 ? " " + std::to_string(s.glDiffering) + " samples differ" : "")
          << (glRan && s.glTies > 0 ? " <small>(" + std::to_string(s.glTies) + " ties)</small>" : "") << "</td>";
    }
    h << TimeColumns::Cell(s.referenceMs, times.slowestReference)
      << TimeColumns::Cell(TimeColumns::FastestTarget(s), times.slowestSimd)
      << TimeColumns::Cell(s.povMs, times.slowestPov) << "</tr>\n";
}

// The filters and the summary table, a row per scene.
void WriteSummaryTable(std::ostringstream& h, const Report& report, const Totals& totals) {
    const std::size_t failed = totals.failed, skipped = totals.skipped;
    h << "<div class=\"filters\">show: <button data-filter=\"all\" class=\"on\">all (" << report.scenes.size()
      << ")</button><button data-filter=\"fail\">failed (" << failed << ")</button><button data-filter=\"skip\">"
      << "skipped (" << skipped << ")</button></div>\n";
    h << "<table id=\"summary\"><tr><th></th><th>scene</th>";
    if (!report.scenes.empty())
        for (const auto& t : report.scenes.front().targets) h << "<th>simd " << Escape(t.target) << "</th>";
    h << "<th>POV-Ray</th><th>shadows vs POV-Ray's</th><th>GL coverage (llvmpipe)</th><th>reference ms</th><th>fastest "
         "simd ms</th><th>POV-Ray ms</th>"
         "</tr>\n";
    TimeColumns times;
    for (const auto& s : report.scenes) {
        times.slowestReference = std::max(times.slowestReference, s.referenceMs);
        times.slowestSimd = std::max(times.slowestSimd, TimeColumns::FastestTarget(s));
        times.slowestPov = std::max(times.slowestPov, s.povMs);
    }
    for (const auto& s : report.scenes) WriteSummaryRow(h, s, times);
    h << "</table>\n";
}

// The campaigns' sections (fuzz, merge): verdict, chart, lines, links.
void WriteCampaignSections(std::ostringstream& h, const Report& report) {
    for (const auto& sec : report.sections) {
        h << "<h2>" << Escape(sec.title) << ": <span class=\"verdict " << (sec.passed ? "pass" : "fail") << "\">"
          << (sec.passed ? "pass" : "FAIL") << "</span></h2>\n"
          << sec.svg << "<pre>";
        for (const auto& l : sec.lines) h << Escape(l) << "\n";
        h << "</pre>\n";
        if (!sec.links.empty()) {
            h << "<ul>";
            for (const auto& [text, href] : sec.links)
                h << "<li><a href=\"" << Escape(href) << "\">" << Escape(text) << "</a></li>";
            h << "</ul>\n";
        }
    }
}

// One scene's section: the image viewer and its layers, the readout, the histogram, the files,
// every comparison's account.
void WriteSceneSection(std::ostringstream& h, const SceneReport& s) {
    const std::string st = Status(s);
    h << "<section class=\"scene\" id=\"" << Escape(s.name) << "\"><h2>" << Escape(s.name) << " <span class=\"verdict "
      << st << "\">"
      << (st == "fail"   ? "FAIL"
          : st == "skip" ? "pass, some skipped"
                         : "pass")
      << "</span></h2>\n"
      << "<p><small>" << Escape(s.path) << ": " << Escape(s.settings) << "</small></p>\n";
    if (!s.error.empty()) {
        h << "<p class=\"fail\">" << Escape(s.error) << "</p></section>\n";
        return;
    }
    // The layers of the viewer: the frames, then the error maps.
    std::vector<std::array<std::string, 3>> layers;  // id, label, image
    layers.push_back({"reference", "reference", s.referenceImage});
    for (const auto& t : s.targets)
        if (!t.image.empty()) layers.push_back({"simd-" + t.target, "simd " + t.target, t.image});
    if (!s.povImage.empty()) layers.push_back({"povray", "POV-Ray", s.povImage});
    for (const auto& t : s.targets)
        if (!t.ratioImage.empty()) layers.push_back({"error-" + t.target, "error " + t.target, t.ratioImage});
    if (!s.povDiffImage.empty()) layers.push_back({"povray-diff", "|reference - POV-Ray|", s.povDiffImage});
    if (!s.scanVsFanImage.empty()) layers.push_back({"scan-vs-fan", "|scan - fan|", s.scanVsFanImage});
    if (!s.glDiffImage.empty()) layers.push_back({"gl-diff", "GL differences", s.glDiffImage});
    h << "<div class=\"viewer\" tabindex=\"0\" data-scene=\"" << Escape(s.name) << "\" data-pixels=\""
      << Escape(s.pixelScript) << "\"><div><div class=\"controls\">";
    for (std::size_t k = 0; k < layers.size(); ++k)
        h << "<button data-layer=\"" << Escape(layers[k][0]) << "\" data-src=\"" << Escape(layers[k][2]) << "\""
          << (k == 0 ? " class=\"on\"" : "") << ">" << Escape(layers[k][1]) << "</button>";
    h << " zoom <select class=\"zoom\"><option value=\"1\">1x</option><option value=\"2\" selected>2x</option>"
         "<option value=\"4\">4x</option><option value=\"8\">8x</option><option value=\"16\">16x</option></select>"
         "<br><small>flip: the buttons, the arrow keys, or a click on the image (back to the layer before)"
         "</small></div><div class=\"frame\"><img class=\"view\" data-layer=\"reference\" src=\""
      << Escape(s.referenceImage) << "\" alt=\"" << Escape(s.name) << "\"></div>" << LogRatioLegendHtml()
      << "</div><table class=\"readout\"><tr><td>pixel</td><td data-field=\"pixel\">(point at the image)</td></tr>"
         "<tr><td>class</td><td data-field=\"class\"></td><td></td></tr><tr><td>reference</td>"
         "<td data-field=\"reference\"></td><td></td></tr><tr><td>POV-Ray</td><td data-field=\"povray\"></td>"
         "<td></td></tr><tr><td>bound</td><td data-field=\"bound\"></td><td>err/bound</td></tr>";
    for (const auto& t : s.targets)
        if (!t.ratioImage.empty())
            h << "<tr><td>" << Escape(t.target) << " \u2212 ref</td><td data-field=\"delta-" << Escape(t.target)
              << "\"></td><td data-field=\"ratio-" << Escape(t.target) << "\"></td></tr>";
    h << "<tr><td colspan=\"3\"><small>linear RGB: the reference to 6 decimals, POV-Ray in 16 bits; bounds and "
         "differences to 2 digits, error/bound to 0.001</small></td></tr></table></div>\n";
    std::map<std::string, std::vector<std::uint64_t>> histograms;
    for (const auto& t : s.targets)
        if (!t.histogram.empty()) histograms[t.target] = t.histogram;
    if (!histograms.empty())
        h << "<p><small>error/bound of the covered pixels, per target:</small><br>" << HistogramSvg(histograms)
          << "</p>\n";
    if (!s.povScene.empty() || !s.referenceExr.empty()) {
        h << "<p><small>files:";
        if (!s.povScene.empty()) h << " <a href=\"" << Escape(s.povScene) << "\">the exported POV-Ray scene</a> (gzip)";
        if (!s.referenceExr.empty())
            h << " <a href=\"" << Escape(s.referenceExr) << "\">the reference as float EXR</a>";
        h << "</small></p>\n";
    }
    h << "<pre>";
    for (const auto& t : s.targets)
        h << "simd " << Escape(t.target) << ": " << Escape(t.status) << ". " << Escape(t.summary) << "\n";
    h << "POV-Ray: " << Escape(s.povStatus);
    if (s.povStatus == "pass" || s.povStatus == "FAIL")
        h << ". Edge pixels: " << Escape(s.povEdgeRule) << ". " << Escape(s.pov.summary);
    if (!s.povPolygonNote.empty()) h << "\n" << Escape(s.povPolygonNote);
    if (!s.shadowMaskStatus.empty())
        h << "\nShadow masks: " << Escape(s.shadowMaskStatus) << ". " << Escape(s.shadowMasks);
    if (!s.glStatus.empty())
        h << "\nGL coverage: " << Escape(s.glStatus) << (s.glSummary.empty() ? "" : ". " + Escape(s.glSummary))
          << (s.glDiffImage.empty() ? "" : " (layer: red differs, yellow a depth tie, blue not compared)");
    h << "</pre></section>\n";
}

}  // namespace

void WriteReport(const Report& report, const std::string& dir) {
    std::ostringstream h;
    std::size_t failed = 0, skipped = 0;
    for (const auto& s : report.scenes) {
        const std::string st = Status(s);
        failed += st == "fail", skipped += st == "skip";
    }
    std::size_t sectionsFailed = 0;
    for (const auto& sec : report.sections) sectionsFailed += !sec.passed;
    WriteHeader(h, report, {failed, skipped, sectionsFailed});
    WriteSummaryTable(h, report, {failed, skipped, sectionsFailed});
    WriteCampaignSections(h, report);
    for (const auto& s : report.scenes) WriteSceneSection(h, s);
    h << "</body></html>\n";
    std::ofstream out(dir + "/index.html");
    out << h.str();
    if (!out) throw InputError(dir + "/index.html: cannot write the report");
}

ScenesSummary SummarizeScenes(const std::vector<SceneReport>& scenes) {
    ScenesSummary out;
    for (const auto& s : scenes) {
        out.records.push_back(ToJson(s));
        out.failing += !s.Passed();
        for (const auto& t : s.targets)
            if (t.status == "pass" || t.status == "FAIL")
                out.maxErrorOverBound[t.target] = std::max(out.maxErrorOverBound[t.target], t.maxErrorOverBound);
    }
    return out;
}

}  // namespace slr
