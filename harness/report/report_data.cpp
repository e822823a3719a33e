// SPDX-License-Identifier: MIT
#include "harness/report/report_data.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "harness/errors.h"
#if SLR_WITH_ZLIB
#include <zlib.h>
#endif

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

std::uint16_t BFloat16(float value) {
    std::uint32_t b;
    std::memcpy(&b, &value, 4);
    if ((b & 0x7FFFFFFFu) > 0x7F800000u) return std::uint16_t((b >> 16) | 0x40);  // NaN, quiet
    const std::uint32_t rest = b & 0xFFFFu, half = b >> 16;
    return std::uint16_t(half + (rest > 0x8000u || (rest == 0x8000u && (half & 1))));  // a carry is right
}

std::uint16_t BoundCode(float value) {
    // bfloat16 rounded again to kBoundMantissaBits, its dropped low bits shifted out.
    constexpr int drop = 7 - kBoundMantissaBits;
    const std::uint32_t b = BFloat16(value), rest = b & ((1u << drop) - 1), kept = b >> drop;
    const std::uint32_t mid = drop > 0 ? 1u << (drop - 1) : 1u;
    if (drop == 0) return std::uint16_t(b);
    if ((b & 0x7F80u) == 0x7F80u) return std::uint16_t(kept);  // infinity or NaN: no rounding into them
    return std::uint16_t(kept + (rest > mid || (rest == mid && (kept & 1))));
}

float FromBoundCode(std::uint16_t code) { return FromBFloat16(std::uint16_t(code << (7 - kBoundMantissaBits))); }

float FromBFloat16(std::uint16_t value) {
    const std::uint32_t b = std::uint32_t(value) << 16;
    float f;
    std::memcpy(&f, &b, 4);
    return f;
}

namespace {

std::uint32_t Predicted(const std::vector<std::uint32_t>& plane, int w, int i, int j) {
    const auto at = [&](int x, int y) { return plane[std::size_t(y) * std::size_t(w) + std::size_t(x)]; };
    if (i > 0 && j > 0) return at(i - 1, j) + at(i, j - 1) - at(i - 1, j - 1);  // wraps: the inverse wraps alike
    if (i > 0) return at(i - 1, j);
    if (j > 0) return at(i, j - 1);
    return 0;
}

// A residual of `bytes` bytes as a signed number with its sign in the lowest bit (0, -1, 1,
// -2... -> 0, 1, 2, 3...), so that small residuals of either sign leave the high byte planes 0.
std::uint32_t ZigZag(std::uint32_t r, int bytes) {
    const int bits = 8 * bytes;
    const std::uint32_t mask = bytes == 4 ? 0xFFFFFFFFu : (1u << bits) - 1;
    const std::uint32_t negative = (r >> (bits - 1)) & 1;
    return ((r << 1) ^ (negative ? mask : 0)) & mask;
}

std::uint32_t UnZigZag(std::uint32_t z, int bytes) {
    const std::uint32_t mask = bytes == 4 ? 0xFFFFFFFFu : (1u << (8 * bytes)) - 1;
    return ((z >> 1) ^ (z & 1 ? mask : 0)) & mask;
}

}  // namespace

// With predict, a channel's residual is also taken less the channel before's at the same
// pixel: what changes one channel at a shadow's or a light's edge changes the others alike.
std::vector<std::uint8_t> FilterPlanar(const std::vector<std::uint32_t>& values, int width, int height, int bytes,
                                       bool predict) {
    const std::size_t n = std::size_t(width) * std::size_t(height);
    const std::uint32_t mask = bytes == 4 ? 0xFFFFFFFFu : (1u << (8 * bytes)) - 1;
    std::vector<std::uint32_t> spatial(3 * n), plane(n);
    for (int c = 0; c < 3; ++c) {
        for (std::size_t k = 0; k < n; ++k) plane[k] = values[3 * k + std::size_t(c)];
        for (int j = 0; j < height; ++j)
            for (int i = 0; i < width; ++i) {
                const std::size_t k = std::size_t(j) * std::size_t(width) + std::size_t(i);
                spatial[std::size_t(c) * n + k] = (plane[k] - (predict ? Predicted(plane, width, i, j) : 0)) & mask;
            }
    }
    std::vector<std::uint8_t> out(3 * n * std::size_t(bytes));
    for (std::size_t k = 0; k < 3 * n; ++k) {
        const std::uint32_t r = predict && k >= n ? (spatial[k] - spatial[k - n]) & mask : spatial[k];
        const std::uint32_t z = ZigZag(r, bytes);
        for (int b = 0; b < bytes; ++b) out[std::size_t(b) * 3 * n + k] = std::uint8_t(z >> (8 * b));
    }
    return out;
}

std::vector<std::uint32_t> UnfilterPlanar(const std::uint8_t* data, int width, int height, int bytes, bool predict) {
    const std::size_t n = std::size_t(width) * std::size_t(height);
    const std::uint32_t mask = bytes == 4 ? 0xFFFFFFFFu : (1u << (8 * bytes)) - 1;
    std::vector<std::uint32_t> spatial(3 * n), out(3 * n), plane(n);
    for (std::size_t k = 0; k < 3 * n; ++k) {
        std::uint32_t z = 0;
        for (int b = 0; b < bytes; ++b) z |= std::uint32_t(data[std::size_t(b) * 3 * n + k]) << (8 * b);
        const std::uint32_t r = UnZigZag(z, bytes);
        spatial[k] = predict && k >= n ? (r + spatial[k - n]) & mask : r;
    }
    for (int c = 0; c < 3; ++c) {
        for (int j = 0; j < height; ++j)
            for (int i = 0; i < width; ++i) {
                const std::size_t k = std::size_t(j) * std::size_t(width) + std::size_t(i);
                plane[k] = (spatial[std::size_t(c) * n + k] + (predict ? Predicted(plane, width, i, j) : 0)) & mask;
            }
        for (std::size_t k = 0; k < n; ++k) out[3 * k + std::size_t(c)] = plane[k];
    }
    return out;
}

#if SLR_WITH_ZLIB
std::vector<std::uint8_t> Deflate(const std::vector<std::uint8_t>& data) {
    uLongf size = compressBound(uLong(data.size()));
    std::vector<std::uint8_t> out(size);
    if (compress2(out.data(), &size, data.data(), uLong(data.size()), Z_BEST_COMPRESSION) != Z_OK)
        throw InputError("the report's pixel data: zlib cannot compress it");
    out.resize(size);
    return out;
}

std::vector<std::uint8_t> Inflate(const std::vector<std::uint8_t>& data) {
    z_stream z{};
    if (inflateInit(&z) != Z_OK) throw InputError("zlib: cannot start inflating");
    std::vector<std::uint8_t> out;
    std::uint8_t chunk[65536];
    z.next_in = const_cast<Bytef*>(data.data());
    z.avail_in = uInt(data.size());
    int status = Z_OK;
    while (status == Z_OK) {
        z.next_out = chunk;
        z.avail_out = sizeof chunk;
        status = inflate(&z, Z_NO_FLUSH);
        out.insert(out.end(), chunk, chunk + (sizeof chunk - z.avail_out));
    }
    inflateEnd(&z);
    if (status != Z_STREAM_END) throw InputError("zlib: not a whole zlib stream");
    return out;
}
#else
std::vector<std::uint8_t> Deflate(const std::vector<std::uint8_t>&) {
    throw InputError("this slr was built without zlib (SLR_WITH_ZLIB=OFF): it cannot write the report's pixel data");
}

std::vector<std::uint8_t> Inflate(const std::vector<std::uint8_t>&) {
    throw InputError("this slr was built without zlib (SLR_WITH_ZLIB=OFF): it cannot read deflated data");
}
#endif

std::vector<std::uint8_t> FromBase64(const std::string& text) {
    std::vector<std::uint8_t> out;
    std::uint32_t bits = 0;
    int count = 0;
    for (char ch : text) {
        int v;
        if (ch >= 'A' && ch <= 'Z')
            v = ch - 'A';
        else if (ch >= 'a' && ch <= 'z')
            v = ch - 'a' + 26;
        else if (ch >= '0' && ch <= '9')
            v = ch - '0' + 52;
        else if (ch == '+')
            v = 62;
        else if (ch == '/')
            v = 63;
        else if (ch == '=')
            break;
        else
            throw InputError("base64: a character outside the alphabet");
        bits = bits << 6 | std::uint32_t(v);
        if ((count += 6) >= 8) {
            count -= 8;
            out.push_back(std::uint8_t(bits >> count));
        }
    }
    return out;
}

void WritePixelScript(const std::string& path, const std::string& name, const Image& reference, const RgbImage& pov,
                      const std::vector<PixelClass>& classes, const std::vector<float>& channelBounds,
                      const std::vector<TargetFrame>& targets) {
    const int w = reference.width, h = reference.height;
    const std::size_t n = std::size_t(w) * std::size_t(h);
    std::vector<std::uint8_t> stream(classes.size());
    std::memcpy(stream.data(), classes.data(), classes.size());
    auto append = [&](const std::vector<std::uint32_t>& values, int bytes, bool predict) {
        const std::vector<std::uint8_t> f = FilterPlanar(values, w, h, bytes, predict);
        stream.insert(stream.end(), f.begin(), f.end());
    };
    std::vector<std::uint32_t> values(3 * n, 0);
    for (std::size_t k = 0; k < 3 * n; ++k) {
        const double v = reference.rgb[k] * kMillionths;
        values[k] = std::uint32_t(
            std::isnan(v) ? kNotANumber : std::int32_t(std::nearbyint(std::clamp(v, -2147483647.0, 2147483647.0))));
    }
    append(values, 4, true);
    if (!pov.rgb.empty()) {
        std::fill(values.begin(), values.end(), 0);
        for (std::size_t k = 0; k < 3 * n && k < pov.rgb.size(); ++k) values[k] = To16(pov.rgb[k]);
        append(values, 2, true);
    }
    std::vector<double> bound(3 * n, 0.0);  // as stored: what the page divides by
    for (std::size_t k = 0; k < 3 * n; ++k) {
        const std::uint16_t code =
            k < channelBounds.size() ? BoundCode(float(channelBounds[k] * kPixelScale)) : std::uint16_t(0);
        values[k] = code;
        bound[k] = double(FromBoundCode(code)) / kPixelScale;
    }
    append(values, 2, true);
    std::vector<float> escapes;
    std::vector<std::uint32_t> previous(3 * n, 0);
    for (const auto& t : targets) {
        const Image& f = *t.frame;
        for (std::size_t k = 0; k < 3 * n; ++k) {
            const bool covered = reference.triangle[k / 3] != kNoTriangle ||
                                 (k / 3 < f.triangle.size() && f.triangle[k / 3] != kNoTriangle);
            const double delta = covered && k < f.rgb.size() ? f.rgb[k] - reference.rgb[k] : 0.0;
            // Against the bound itself, so that the readout's error/bound is the comparison's to
            // 0.001; the difference it shows is this times the stored bound.
            const double exactBound = k < channelBounds.size() ? double(channelBounds[k]) : 0.0;
            const double q = delta / exactBound * kRatioScale;
            std::int32_t code;
            if (delta == 0) {
                code = 0;
            } else if (exactBound > 0 && bound[k] > 0 && std::isfinite(bound[k]) && std::fabs(q) < 32767.5) {
                code = std::int32_t(std::nearbyint(q));
            } else {
                code = kEscaped;
                escapes.push_back(float(delta));
            }
            // Stored less the previous target's code: targets that agree cost nothing.
            values[k] = (std::uint32_t(code) - previous[k]) & 0xFFFFu;
            previous[k] = std::uint32_t(code);
        }
        append(values, 2, false);
    }
    const std::size_t head = stream.size();
    stream.resize(head + 4 * escapes.size());
    if (!escapes.empty()) std::memcpy(stream.data() + head, escapes.data(), 4 * escapes.size());
    std::ostringstream s;
    s << "// Pixel values of " << name << " for the report's readout (harness/report/report_data.h).\n"
      << "slrPixels[" << JsString(name) << "] = {version: 2, width: " << w << ", height: " << h
      << ", scale: " << kPixelScale << ", millionths: " << kMillionths << ", ratioScale: " << kRatioScale
      << ", boundMantissaBits: " << kBoundMantissaBits << ", povray: " << (pov.rgb.empty() ? "false" : "true")
      << ", targets: [";
    for (std::size_t i = 0; i < targets.size(); ++i) s << (i ? ", " : "") << JsString(targets[i].target);
    const std::vector<std::uint8_t> deflated = Deflate(stream);
    s << "],\n deflated: \"" << Base64(deflated.data(), deflated.size()) << "\"};\n";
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

// t in steps of 1/80, 16 a decade: finer than the eye reads off the ramp, and fewer colours for
// the map's PNG to store (the stops, multiples of 0.2, stay exact).
constexpr double kRampSteps = 80;

void LogRamp(double ratio, float* rgb) {
    const double t = std::clamp(std::round((std::log10(ratio) + 4) / 5 * kRampSteps) / kRampSteps, 0.0, 1.0);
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
