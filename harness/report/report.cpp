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

// The page's script: the summary's filters, and per scene the image viewer (layers flipped by
// button, arrow keys or a click; zoom with nearest-neighbour scaling) and the readout of the
// pixel under the pointer, from the scene's NAME_pixels.js (loaded when first needed).
const char* const kReportScript = R"JS(
"use strict";
var slrPixels = {};
(function () {
  // NAME_pixels.js (harness/report/report_data.h): one zlib stream, inflated by the browser, then each
  // array un-filtered (its byte planes joined, the sign taken back from the lowest bit, the
  // channel before's residual and the left + up - up-left prediction added back).
  function inflate(b64) {
    var bin = atob(b64), bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    var stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("deflate"));
    return new Response(stream).arrayBuffer().then(function (b) { return new Uint8Array(b); });
  }
  function unfilter(data, offset, w, h, bytes, predict) {
    var n = w * h, spatial = new Float64Array(3 * n), out = new Uint32Array(3 * n), plane = new Float64Array(n);
    var mask = bytes === 4 ? 4294967295 : (1 << (8 * bytes)) - 1;
    var wrap = function (v) { return bytes === 4 ? v >>> 0 : v & mask; };
    for (var k = 0; k < 3 * n; ++k) {
      var z = 0;
      for (var b = 0; b < bytes; ++b) z += data[offset + b * 3 * n + k] * Math.pow(256, b);
      var r = z % 2 ? mask - (z - 1) / 2 : z / 2;  // the sign back from the lowest bit
      spatial[k] = predict && k >= n ? wrap(r + spatial[k - n]) : r;
    }
    for (var c = 0; c < 3; ++c) {
      for (var j = 0; j < h; ++j)
        for (var i = 0; i < w; ++i) {
          var p = 0, q = j * w + i;
          if (predict) {
            if (i > 0 && j > 0) p = plane[q - 1] + plane[q - w] - plane[q - w - 1];
            else if (i > 0) p = plane[q - 1];
            else if (j > 0) p = plane[q - w];
          }
          plane[q] = wrap(spatial[c * n + q] + p);
        }
      for (var m = 0; m < n; ++m) out[3 * m + c] = plane[m];
    }
    return out;
  }
  var bits = new Uint32Array(1), asFloat = new Float32Array(bits.buffer);
  function floatOfBits(u) { bits[0] = u >>> 0; return asFloat[0]; }
  function decodePixels(p, data) {
    var w = p.width, h = p.height, n = w * h, off = n;
    var d = {width: w, height: h, classes: data.subarray(0, n), reference: new Float64Array(3 * n), povray: null,
             bounds: new Float64Array(3 * n), delta: {}, ratio: {}};
    var ref = unfilter(data, off, w, h, 4, true);
    off += 12 * n;
    for (var k = 0; k < 3 * n; ++k) d.reference[k] = (ref[k] | 0) === -2147483648 ? NaN : (ref[k] | 0) / p.millionths;
    if (p.povray) {
      var pov = unfilter(data, off, w, h, 2, true);
      off += 6 * n;
      d.povray = new Float64Array(3 * n);
      for (k = 0; k < 3 * n; ++k) d.povray[k] = pov[k] / 65535;
    }
    var codes = unfilter(data, off, w, h, 2, true);
    off += 6 * n;
    for (k = 0; k < 3 * n; ++k) d.bounds[k] = floatOfBits(codes[k] << (7 - p.boundMantissaBits) << 16) / p.scale;
    var stored = [], previous = new Uint32Array(3 * n);
    p.targets.forEach(function (t) {
      var s = unfilter(data, off, w, h, 2, false), code = new Int32Array(3 * n);
      off += 6 * n;
      for (var k = 0; k < 3 * n; ++k) {
        previous[k] = (s[k] + previous[k]) & 65535;
        code[k] = previous[k] >= 32768 ? previous[k] - 65536 : previous[k];
      }
      stored.push(code);
    });
    var escapes = new DataView(data.buffer, data.byteOffset + off);
    var e = 0;
    p.targets.forEach(function (t, i) {
      var delta = new Float64Array(3 * n), ratio = new Float64Array(3 * n), code = stored[i];
      for (var k = 0; k < 3 * n; ++k) {
        var b = d.bounds[k];
        if (code[k] === -32768) {
          delta[k] = escapes.getFloat32(4 * e++, true);
          ratio[k] = b > 0 ? delta[k] / b : delta[k] === 0 ? 0 : Infinity;
        } else {
          ratio[k] = code[k] / p.ratioScale;
          delta[k] = ratio[k] * b;
        }
      }
      d.delta[t] = delta;
      d.ratio[t] = ratio;
    });
    return d;
  }
  var decoded = {}, decoding = {};
  // The scene's decoded pixels, or null (then decoding starts, and onReady follows).
  function pixels(name, onReady) {
    if (decoded[name]) return decoded[name];
    var p = slrPixels[name];
    if (!p || decoding[name]) return null;
    decoding[name] = true;
    inflate(p.deflated).then(function (data) {
      decoded[name] = decodePixels(p, data);
      if (onReady) onReady();
    }).catch(function (err) { console.error("slr: the pixel data of " + name + ": " + err); });
    return null;
  }
  var classNames = ["background", "interior", "edge", "ambiguous depth"];
  function three(f) { return [0, 1, 2].map(f).join(" "); }
  function signed(v) { return (v > 0 ? "+" : v < 0 ? "\u2212" : "") + (v === 0 ? "0" : Math.abs(v).toPrecision(2)); }
  function setupFilters() {
    var buttons = document.querySelectorAll("button[data-filter]");
    buttons.forEach(function (b) {
      b.addEventListener("click", function () {
        var f = b.getAttribute("data-filter");
        buttons.forEach(function (o) { o.classList.toggle("on", o === b); });
        document.querySelectorAll("tr.scene-row").forEach(function (row) {
          var st = row.getAttribute("data-status");
          row.style.display = f === "all" || st === f ? "" : "none";
        });
      });
    });
  }
  function setupViewer(v) {
    var name = v.getAttribute("data-scene");
    var img = v.querySelector("img.view"), layers = v.querySelectorAll("button[data-src]");
    var readout = v.querySelector(".readout"), zoom = v.querySelector("select.zoom");
    var current = 0, previous = 1 < layers.length ? 1 : 0, loading = false;
    function show(k) {
      if (k !== current) previous = current;
      current = (k + layers.length) % layers.length;
      img.src = layers[current].getAttribute("data-src");
      img.setAttribute("data-layer", layers[current].getAttribute("data-layer"));
      layers.forEach(function (b, i) { b.classList.toggle("on", i === current); });
    }
    layers.forEach(function (b, i) { b.addEventListener("click", function () { show(i); }); });
    img.addEventListener("click", function () { show(previous); });
    v.addEventListener("keydown", function (e) {
      if (e.key === "ArrowRight") { show(current + 1); e.preventDefault(); }
      if (e.key === "ArrowLeft") { show(current - 1); e.preventDefault(); }
    });
    function applyZoom() {
      var z = Number(zoom.value);
      img.style.width = (img.naturalWidth * z) + "px";
    }
    zoom.addEventListener("change", applyZoom);
    img.addEventListener("load", applyZoom);
    function ready() { readout.setAttribute("data-ready", "1"); }
    function load() {
      if (slrPixels[name]) { pixels(name, ready); return; }
      if (loading) return;
      loading = true;
      var s = document.createElement("script");
      s.src = v.getAttribute("data-pixels");
      s.onload = function () { pixels(name, ready); };
      document.body.appendChild(s);
    }
    v.addEventListener("mouseenter", load);
    v.addEventListener("focusin", load);
    img.addEventListener("mousemove", function (e) {
      var d = decoded[name];
      var x = Math.floor(e.offsetX * img.naturalWidth / img.clientWidth);
      var y = Math.floor(e.offsetY * img.naturalHeight / img.clientHeight);
      if (!d) { load(); readout.querySelector("[data-field=pixel]").textContent = "(" + x + ", " + y + ") loading"; return; }
      if (x < 0 || y < 0 || x >= d.width || y >= d.height) return;
      var k = y * d.width + x;
      var f = function (n, text) { var el = readout.querySelector("[data-field='" + n + "']"); if (el) el.textContent = text; };
      f("pixel", "(" + x + ", " + y + ")");
      f("class", classNames[d.classes[k]] || "?");
      f("reference", three(function (c) { return d.reference[3 * k + c].toFixed(6); }));
      f("povray", d.povray ? three(function (c) { return d.povray[3 * k + c].toFixed(5); }) : "not rendered");
      var bound = [0, 1, 2].map(function (c) { return d.bounds[3 * k + c]; });
      f("bound", three(function (c) { return bound[c] ? bound[c].toExponential(1) : "-"; }));
      for (var t in d.delta) {
        var worst = 0;
        for (var c = 0; c < 3; ++c) if (bound[c] > 0) worst = Math.max(worst, Math.abs(d.ratio[t][3 * k + c]));
        f("delta-" + t, three(function (c) { return signed(d.delta[t][3 * k + c]); }));
        f("ratio-" + t, d.classes[k] === 0 ? "-" : worst < 100 ? worst.toFixed(3) : worst.toPrecision(3));
      }
    });
  }
  document.addEventListener("DOMContentLoaded", function () {
    setupFilters();
    document.querySelectorAll(".viewer").forEach(setupViewer);
  });
})();
)JS";

const char* const kPageCss =
    "body{font-family:sans-serif;margin:1.2em;max-width:1500px;color:#222}"
    "header dl{display:grid;grid-template-columns:max-content auto;gap:2px 12px;margin:0}dt{font-weight:bold}"
    ".verdict{padding:2px 8px;border-radius:4px}.pass{background:#cfc}.fail{background:#f99}.skip{background:#e4e4e4}"
    "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 6px;vertical-align:middle}"
    "th{background:#f4f4f4;font-size:small}td.num{text-align:right;font-variant-numeric:tabular-nums}"
    "img.thumb{height:48px;image-rendering:auto}.bar{height:6px;background:#69c;margin-top:2px}"
    ".filters button,.controls button{margin:2px;padding:3px 8px;border:1px solid #999;background:#fff;cursor:pointer}"
    ".filters button.on,.controls button.on{background:#335;color:#fff}"
    ".viewer{display:flex;gap:12px;align-items:flex-start;outline:none}.frame{overflow:auto;max-width:980px;"
    "max-height:720px;border:1px solid #999;background:#000}.frame img{display:block;image-rendering:pixelated;"
    "cursor:crosshair}.readout{font-size:small;min-width:400px}.readout td{border:none;padding:1px "
    "4px;white-space:nowrap}"
    ".legend{margin:6px 0;width:420px}.ramp{position:relative;height:12px;margin-bottom:16px}"
    ".tick{position:absolute;top:13px;font-size:10px;transform:translateX(-50%)}.tick.budget{font-weight:bold;"
    "color:#c00}.tick.budget::before{content:'';position:absolute;left:50%;top:-13px;height:12px;border-left:2px "
    "solid #c00}figure{display:inline-block;margin:4px}figcaption{font-size:small}figure img{max-width:420px;"
    "image-rendering:pixelated}pre{font-size:small;white-space:pre-wrap}small{color:#444}";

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

void WriteReport(const Report& report, const std::string& dir) {
    std::ostringstream h;
    std::string date = report.date;
    if (date.empty()) {
        const std::time_t now = std::time(nullptr);
        char text[64];
        std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
        date = text;
    }
    std::size_t failed = 0, skipped = 0;
    for (const auto& s : report.scenes) {
        const std::string st = Status(s);
        failed += st == "fail", skipped += st == "skip";
    }
    std::size_t sectionsFailed = 0;
    for (const auto& sec : report.sections) sectionsFailed += !sec.passed;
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

    h << "<div class=\"filters\">show: <button data-filter=\"all\" class=\"on\">all (" << report.scenes.size()
      << ")</button><button data-filter=\"fail\">failed (" << failed << ")</button><button data-filter=\"skip\">"
      << "skipped (" << skipped << ")</button></div>\n";
    h << "<table id=\"summary\"><tr><th></th><th>scene</th>";
    if (!report.scenes.empty())
        for (const auto& t : report.scenes.front().targets) h << "<th>simd " << Escape(t.target) << "</th>";
    h << "<th>POV-Ray</th><th>shadows vs POV-Ray's</th><th>GL coverage (llvmpipe)</th><th>reference ms</th><th>fastest "
         "simd ms</th><th>POV-Ray ms</th>"
         "</tr>\n";
    // Each time column's bars to its own slowest scene.
    double slowestReference = 1e-9, slowestSimd = 1e-9, slowestPov = 1e-9;
    auto fastestTarget = [](const SceneReport& s) {
        double fastest = 0;
        for (const auto& t : s.targets)
            if (t.ms > 0) fastest = fastest > 0 ? std::min(fastest, t.ms) : t.ms;
        return fastest;
    };
    for (const auto& s : report.scenes) {
        slowestReference = std::max(slowestReference, s.referenceMs);
        slowestSimd = std::max(slowestSimd, fastestTarget(s));
        slowestPov = std::max(slowestPov, s.povMs);
    }
    auto timeCell = [&](double ms, double slowest) {
        if (ms <= 0) return std::string("<td class=\"num\">-</td>");
        return "<td class=\"num\">" + Fixed(ms, 4) +
               "<div class=\"bar\" style=\"width:" + Fixed(std::max(2.0, 80 * ms / slowest), 3) + "px\"></div></td>";
    };
    for (const auto& s : report.scenes) {
        h << "<tr class=\"scene-row\" data-status=\"" << Status(s) << "\" data-scene=\"" << Escape(s.name) << "\"><td>";
        if (!s.referenceImage.empty())
            h << "<a href=\"#" << Escape(s.name) << "\"><img class=\"thumb\" src=\"" << Escape(s.referenceImage)
              << "\" alt=\"" << Escape(s.name) << "\"></a>";
        h << "</td><td><a href=\"#" << Escape(s.name) << "\">" << Escape(s.name) << "</a><br><small>" << s.width << "x"
          << s.height << ", " << s.triangles << " triangles</small></td>";
        if (!s.error.empty()) {
            h << "<td class=\"fail\" colspan=\"" << s.targets.size() + 3 << "\"><b>error</b> " << Escape(s.error)
              << "</td><td colspan=\"3\"></td></tr>\n";
            continue;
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
        h << timeCell(s.referenceMs, slowestReference) << timeCell(fastestTarget(s), slowestSimd)
          << timeCell(s.povMs, slowestPov) << "</tr>\n";
    }
    h << "</table>\n";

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

    for (const auto& s : report.scenes) {
        const std::string st = Status(s);
        h << "<section class=\"scene\" id=\"" << Escape(s.name) << "\"><h2>" << Escape(s.name)
          << " <span class=\"verdict " << st << "\">"
          << (st == "fail"   ? "FAIL"
              : st == "skip" ? "pass, some skipped"
                             : "pass")
          << "</span></h2>\n"
          << "<p><small>" << Escape(s.path) << ": " << Escape(s.settings) << "</small></p>\n";
        if (!s.error.empty()) {
            h << "<p class=\"fail\">" << Escape(s.error) << "</p></section>\n";
            continue;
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
            if (!s.povScene.empty())
                h << " <a href=\"" << Escape(s.povScene) << "\">the exported POV-Ray scene</a> (gzip)";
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
