// SPDX-License-Identifier: MIT
#include "harness/report_data.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "harness/errors.h"

namespace slr {

std::vector<PixelClass> ClassifyPixels(const Image& reference, const std::vector<std::size_t>& ambiguousPixels) {
    const int w = reference.width, h = reference.height;
    std::vector<PixelClass> out(std::size_t(w) * std::size_t(h), PixelClass::kBackground);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const std::uint32_t own = reference.triangle[reference.Index(i, j)];
            if (own == kNoTriangle) continue;
            bool edge = false;
            for (int dj = -1; dj <= 1 && !edge; ++dj)
                for (int di = -1; di <= 1 && !edge; ++di) {
                    const int x = i + di, y = j + dj;
                    if (x < 0 || y < 0 || x >= w || y >= h) continue;
                    edge = reference.triangle[reference.Index(x, y)] != own;
                }
            out[reference.Index(i, j)] = edge ? PixelClass::kEdge : PixelClass::kInterior;
        }
    for (std::size_t p : ambiguousPixels)
        if (p < out.size()) out[p] = PixelClass::kAmbiguous;
    return out;
}

std::string Base64(const std::uint8_t* data, std::size_t size) {
    static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((size + 2) / 3 * 4);
    for (std::size_t i = 0; i < size; i += 3) {
        const std::uint32_t b = std::uint32_t(data[i]) << 16 | (i + 1 < size ? std::uint32_t(data[i + 1]) << 8 : 0) |
                                (i + 2 < size ? std::uint32_t(data[i + 2]) : 0);
        out += kAlphabet[(b >> 18) & 63];
        out += kAlphabet[(b >> 12) & 63];
        out += i + 1 < size ? kAlphabet[(b >> 6) & 63] : '=';
        out += i + 2 < size ? kAlphabet[b & 63] : '=';
    }
    return out;
}

std::uint16_t HalfFloat(float value) {
    std::uint32_t f;
    std::memcpy(&f, &value, 4);
    const std::uint16_t sign = std::uint16_t((f >> 16) & 0x8000);
    const std::uint32_t magnitude = f & 0x7FFFFFFF;
    if (magnitude > 0x7F800000) return sign | 0x7E00;   // NaN
    if (magnitude >= 0x477FF000) return sign | 0x7C00;  // rounds beyond 65504: infinity
    if (magnitude < 0x38800000) {                       // a half subnormal (or zero)
        if (magnitude < 0x33000000) return sign;        // below half the least subnormal
        const std::uint32_t mantissa = (magnitude & 0x7FFFFF) | 0x800000;
        const int shift = 126 - int(magnitude >> 23);  // 14 .. 24
        const std::uint32_t half = mantissa >> shift, rest = mantissa & ((1u << shift) - 1), mid = 1u << (shift - 1);
        return sign | std::uint16_t(half + (rest > mid || (rest == mid && (half & 1))));
    }
    // Normal: rebias the exponent, round the mantissa to 10 bits (to nearest even; a carry into
    // the exponent is right).
    const std::uint32_t rebiased = magnitude - (112u << 23);
    const std::uint32_t half = rebiased >> 13, rest = rebiased & 0x1FFF;
    return sign | std::uint16_t(half + (rest > 0x1000 || (rest == 0x1000 && (half & 1))));
}

namespace {

std::uint16_t To16(double v) { return std::uint16_t(std::floor(std::clamp(v, 0.0, 1.0) * 65535 + 0.5)); }

template <class T>
std::string Encode(const std::vector<T>& values) {
    return Base64(reinterpret_cast<const std::uint8_t*>(values.data()), values.size() * sizeof(T));
}

std::string JsString(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (c == '<') {  // never "</script>" inside a script
            out += "\\u003c";
            continue;
        }
        out += c;
    }
    return out + "\"";
}

}  // namespace

void WritePixelScript(const std::string& path, const std::string& name, const Image& reference, const RgbImage& pov,
                      const std::vector<PixelClass>& classes, const std::vector<float>& channelBounds,
                      const std::vector<TargetFrame>& targets) {
    const std::size_t n = std::size_t(reference.width) * std::size_t(reference.height);
    std::vector<float> ref(3 * n);
    std::vector<std::uint16_t> povValues, bounds(3 * n, 0);
    for (std::size_t k = 0; k < 3 * n; ++k) ref[k] = float(reference.rgb[k]);
    for (std::size_t k = 0; k < 3 * n && k < channelBounds.size(); ++k)
        bounds[k] = HalfFloat(float(channelBounds[k] * kPixelScale));
    if (!pov.rgb.empty()) {
        povValues.resize(3 * n);
        for (std::size_t k = 0; k < 3 * n && k < pov.rgb.size(); ++k) povValues[k] = To16(pov.rgb[k]);
    }
    std::ostringstream s;
    s << "// Pixel values of " << name << " for the report's readout (harness/report_data.h).\n"
      << "slrPixels[" << JsString(name) << "] = {width: " << reference.width << ", height: " << reference.height
      << ", scale: " << kPixelScale << ",\n reference: \"" << Encode(ref)
      << "\",\n povray: " << (povValues.empty() ? "null" : "\"" + Encode(povValues) + "\"") << ",\n classes: \""
      << Encode(classes) << "\",\n bounds: \"" << Encode(bounds) << "\",\n differences: {";
    bool first = true;
    for (const auto& t : targets) {
        std::vector<std::uint16_t> half(3 * n, 0);
        const Image& f = *t.frame;
        for (std::size_t k = 0; k < 3 * n && k < f.rgb.size(); ++k)
            if (reference.triangle[k / 3] != kNoTriangle || f.triangle[k / 3] != kNoTriangle)
                half[k] = HalfFloat(float((double(f.rgb[k]) - double(reference.rgb[k])) * kPixelScale));
        s << (first ? "" : ",") << "\n  " << JsString(t.target) << ": \"" << Encode(half) << "\"";
        first = false;
    }
    s << "}};\n";
    std::ofstream out(path);
    out << s.str();
    if (!out) throw InputError(path + ": cannot write the pixel data");
}

double HistogramUpperEdge(int bin) {
    if (bin <= 0) return 0;
    if (bin >= kHistogramBins - 1) return std::numeric_limits<double>::infinity();
    return std::pow(10.0, -4.0 + 0.5 * bin);
}

std::vector<std::uint64_t> RatioHistogram(const std::vector<double>& ratio, const Image& reference) {
    std::vector<std::uint64_t> bins(kHistogramBins, 0);
    for (std::size_t k = 0; k < ratio.size() && k < reference.triangle.size(); ++k) {
        if (reference.triangle[k] == kNoTriangle) continue;
        int b = 0;
        while (b < kHistogramBins - 1 && ratio[k] > HistogramUpperEdge(b)) ++b;
        ++bins[std::size_t(b)];
    }
    return bins;
}

namespace {

// The log map's colour stops: t = (log10(ratio) + 4) / 5, so 1e-4 -> 0, the budget 1 -> 0.8.
struct Stop {
    double t, r, g, b;
};
constexpr Stop kStops[] = {{0.0, 0.05, 0.05, 0.30},
                           {0.4, 0.55, 0.10, 0.60},
                           {0.6, 0.90, 0.30, 0.20},
                           {0.8, 1.00, 0.90, 0.00},
                           {1.0, 1.00, 1.00, 1.00}};

void LogRamp(double ratio, float* rgb) {
    const double t = std::clamp((std::log10(ratio) + 4) / 5, 0.0, 1.0);
    for (std::size_t k = 1; k < std::size(kStops); ++k) {
        if (t > kStops[k].t && k + 1 < std::size(kStops)) continue;
        const Stop &a = kStops[k - 1], &b = kStops[k];
        const double u = (t - a.t) / (b.t - a.t);
        rgb[0] = float(a.r + u * (b.r - a.r));
        rgb[1] = float(a.g + u * (b.g - a.g));
        rgb[2] = float(a.b + u * (b.b - a.b));
        return;
    }
}

std::string Css(const Stop& s) {
    std::ostringstream o;
    o << "rgb(" << int(s.r * 255) << "," << int(s.g * 255) << "," << int(s.b * 255) << ") " << s.t * 100 << "%";
    return o.str();
}

const char* const kTargetColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2"};

}  // namespace

RgbImage LogRatioMap(int width, int height, const std::vector<double>& ratio) {
    RgbImage out;
    out.width = width;
    out.height = height;
    out.rgb.assign(std::size_t(width) * std::size_t(height) * 3, 0.0f);
    for (std::size_t i = 0; i < ratio.size() && 3 * i < out.rgb.size(); ++i)
        if (ratio[i] > 0) LogRamp(ratio[i], &out.rgb[3 * i]);
    return out;
}

std::string LogRatioLegendHtml() {
    std::string gradient = "linear-gradient(to right";
    for (const Stop& s : kStops) gradient += ", " + Css(s);
    gradient += ")";
    std::ostringstream h;
    h << "<div class=\"legend\"><div class=\"ramp\" style=\"background:" << gradient << "\">";
    const char* labels[] = {"1e-4", "1e-3", "0.01", "0.1", "1", "10"};
    for (int k = 0; k <= 5; ++k)
        h << "<span class=\"tick" << (k == 4 ? " budget" : "") << "\" style=\"left:" << k * 20 << "%\">" << labels[k]
          << (k == 4 ? " = budget" : "") << "</span>";
    h << "</div><small>|simd - reference| / bound, log scale; black: 0 or no triangle</small></div>";
    return h.str();
}

std::string HistogramSvg(const std::map<std::string, std::vector<std::uint64_t>>& perTarget) {
    const int w = 560, h = 170, left = 40, bottom = 30, top = 10;
    const double plotW = w - left - 10, plotH = h - bottom - top;
    std::uint64_t most = 1;
    for (const auto& [t, bins] : perTarget)
        for (auto c : bins) most = std::max(most, c);
    const double yMax = std::log10(double(most) + 1);
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"hist\" width=\"" << w << "\" height=\"" << h
      << "\" font-family=\"sans-serif\" font-size=\"10\">";
    const double binW = plotW / kHistogramBins, barW = binW / (double(perTarget.size()) + 1);
    const char* binLabels[] = {"0", "", "1e-3", "", "0.01", "", "0.1", "", "1", "", "10", ">10"};
    for (int b = 0; b < kHistogramBins; ++b)
        s << "<text x=\"" << left + (b + 1) * binW << "\" y=\"" << h - bottom + 12 << "\" text-anchor=\"middle\">"
          << binLabels[b] << "</text>";
    int k = 0;
    for (const auto& [target, bins] : perTarget) {
        for (int b = 0; b < kHistogramBins && b < int(bins.size()); ++b) {
            if (bins[std::size_t(b)] == 0) continue;
            const double bh = plotH * std::log10(double(bins[std::size_t(b)]) + 1) / yMax;
            s << "<rect x=\"" << left + b * binW + (k + 0.5) * barW << "\" y=\"" << top + plotH - bh << "\" width=\""
              << barW << "\" height=\"" << bh << "\" fill=\"" << kTargetColours[k % 7] << "\"><title>" << target << ": "
              << bins[std::size_t(b)] << " pixels</title></rect>";
        }
        s << "<text x=\"" << left + 5 + 60 * k << "\" y=\"" << h - 4 << "\" fill=\"" << kTargetColours[k % 7] << "\">"
          << target << "</text>";
        ++k;
    }
    // The budget: error/bound 1 is the upper edge of bin 8.
    const double budgetX = left + 9 * binW;
    s << "<line x1=\"" << budgetX << "\" y1=\"" << top << "\" x2=\"" << budgetX << "\" y2=\"" << top + plotH
      << "\" stroke=\"#c00\" stroke-dasharray=\"4 2\"/><text x=\"" << budgetX + 3 << "\" y=\"" << top + 9
      << "\" fill=\"#c00\">budget</text>";
    s << "<line x1=\"" << left << "\" y1=\"" << top + plotH << "\" x2=\"" << left + plotW << "\" y2=\"" << top + plotH
      << "\" stroke=\"#333\"/><text x=\"4\" y=\"" << top + 8 << "\">pixels</text><text x=\"4\" y=\"" << top + 20
      << "\">(log)</text></svg>";
    return s.str();
}

std::string TimelineSvg(const std::vector<TimelinePoint>& timeline) {
    if (timeline.size() < 2) return "";
    const int w = 560, h = 160, left = 50, bottom = 24, top = 10, gap = 40;
    const double panelW = (w - left - gap - 10) / 2.0, plotH = h - bottom - top;
    const double tMax = std::max(timeline.back().seconds, 1e-9);
    double casesMax = 1, ratioMax = 1.2;
    std::map<std::string, std::string> lines;
    for (const auto& p : timeline) {
        casesMax = std::max(casesMax, double(p.cases));
        for (const auto& [t, r] : p.maxErrorOverBound) ratioMax = std::max(ratioMax, r * 1.1);
    }
    std::ostringstream s, cases;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"timeline\" width=\"" << w << "\" height=\"" << h
      << "\" font-family=\"sans-serif\" font-size=\"10\">";
    for (const auto& p : timeline) {
        cases << left + panelW * p.seconds / tMax << "," << top + plotH * (1 - double(p.cases) / casesMax) << " ";
        for (const auto& [t, r] : p.maxErrorOverBound) {
            std::ostringstream pt;
            pt << left + panelW + gap + panelW * p.seconds / tMax << "," << top + plotH * (1 - r / ratioMax) << " ";
            lines[t] += pt.str();
        }
    }
    s << "<polyline fill=\"none\" stroke=\"#333\" stroke-width=\"1.5\" points=\"" << cases.str() << "\"/>";
    s << "<text x=\"" << left << "\" y=\"" << h - 6 << "\">cases over " << tMax << " s (up to "
      << std::uint64_t(casesMax) << ")</text>";
    int k = 0;
    for (const auto& [t, pts] : lines) {
        s << "<polyline fill=\"none\" stroke=\"" << kTargetColours[k % 7] << "\" stroke-width=\"1.5\" points=\"" << pts
          << "\"><title>" << t << "</title></polyline>";
        s << "<text x=\"" << left + panelW + gap + 45 * k << "\" y=\"" << top + 8 << "\" fill=\""
          << kTargetColours[k % 7] << "\">" << t << "</text>";
        ++k;
    }
    const double budgetY = top + plotH * (1 - 1 / ratioMax);
    s << "<line x1=\"" << left + panelW + gap << "\" y1=\"" << budgetY << "\" x2=\"" << left + 2 * panelW + gap
      << "\" y2=\"" << budgetY << "\" stroke=\"#c00\" stroke-dasharray=\"4 2\"/><text x=\"" << left + panelW + gap
      << "\" y=\"" << h - 6 << "\">max error/bound per target (dashed: the budget, 1)</text>";
    for (double x : {double(left), left + panelW + gap})
        s << "<rect x=\"" << x << "\" y=\"" << top << "\" width=\"" << panelW << "\" height=\"" << plotH
          << "\" fill=\"none\" stroke=\"#999\"/>";
    s << "</svg>";
    return s.str();
}

}  // namespace slr
