// SPDX-License-Identifier: MIT
// The report's data: half floats, bfloat16 bounds and base64 against hand-encoded values, the
// pixel script's filter and zlib stream undone, a pixel script read back and checked against
// the frames it was made from, the histogram's bins at their edges, the log heat map's stops,
// the readout's pixel classes on a hand-made frame.
#include "harness/report/report_data.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "harness/errors.h"

namespace slr::test {
namespace {

TEST(ReportData, HalfFloatsAsIeeeBinary16) {
    EXPECT_EQ(HalfFloat(0.0f), 0x0000);
    EXPECT_EQ(HalfFloat(-0.0f), 0x8000);
    EXPECT_EQ(HalfFloat(1.0f), 0x3C00);
    EXPECT_EQ(HalfFloat(0.5f), 0x3800);
    EXPECT_EQ(HalfFloat(-2.0f), 0xC000);
    EXPECT_EQ(HalfFloat(65504.0f), 0x7BFF);  // the largest half
    EXPECT_EQ(HalfFloat(65519.0f), 0x7BFF);  // rounds down to it
    EXPECT_EQ(HalfFloat(65520.0f), 0x7C00);  // ties to even: infinity
    EXPECT_EQ(HalfFloat(std::numeric_limits<float>::infinity()), 0x7C00);
    EXPECT_EQ(HalfFloat(std::nanf("")) & 0x7C00, 0x7C00);
    EXPECT_NE(HalfFloat(std::nanf("")) & 0x03FF, 0);
    EXPECT_EQ(HalfFloat(0.1f), 0x2E66);                   // 0.0999755859375
    EXPECT_EQ(HalfFloat(1.0f + 1.0f / 2048), 0x3C00);     // a tie: to even
    EXPECT_EQ(HalfFloat(1.0f + 3.0f / 2048), 0x3C02);     // a tie: to even (up)
    EXPECT_EQ(HalfFloat(std::ldexp(1.0f, -14)), 0x0400);  // the least normal
    EXPECT_EQ(HalfFloat(std::ldexp(1.0f, -24)), 0x0001);  // the least subnormal
    EXPECT_EQ(HalfFloat(std::ldexp(3.0f, -25)), 0x0002);  // 1.5 subnormal steps: to even
    EXPECT_EQ(HalfFloat(std::ldexp(1.0f, -25)), 0x0000);  // half a step: to even (0)
    EXPECT_EQ(HalfFloat(1e-7f), 0x0002);                  // 1.68 steps of 2^-24
}

TEST(ReportData, Base64AsRfc4648) {
    auto b64 = [](const char* s) { return Base64(reinterpret_cast<const std::uint8_t*>(s), std::strlen(s)); };
    EXPECT_EQ(b64(""), "");
    EXPECT_EQ(b64("M"), "TQ==");
    EXPECT_EQ(b64("Ma"), "TWE=");
    EXPECT_EQ(b64("Man"), "TWFu");
    EXPECT_EQ(b64("any carnal pleas"), "YW55IGNhcm5hbCBwbGVhcw==");
    const std::uint8_t high[] = {0xFF, 0xFE, 0xFD};
    EXPECT_EQ(Base64(high, 3), "//79");
}

TEST(ReportData, Base64RoundTrip) {
    std::vector<std::uint8_t> bytes(1000);
    std::mt19937 rng(7);
    for (auto& b : bytes) b = std::uint8_t(rng());
    for (std::size_t n : {0, 1, 2, 3, 998, 1000}) {
        const std::vector<std::uint8_t> part(bytes.begin(), bytes.begin() + std::ptrdiff_t(n));
        EXPECT_EQ(FromBase64(Base64(part.data(), part.size())), part) << n;
    }
    EXPECT_THROW(FromBase64("TW*u"), InputError);
}

TEST(ReportData, BFloat16AndBoundCodes) {
    EXPECT_EQ(BFloat16(1.0f), 0x3F80);
    EXPECT_EQ(BFloat16(1.0f + std::ldexp(1.0f, -8)), 0x3F80);      // a tie: to even
    EXPECT_EQ(BFloat16(1.0f + 3 * std::ldexp(1.0f, -8)), 0x3F82);  // a tie: to even (up)
    EXPECT_EQ(BFloat16(-2.0f), 0xC000);
    EXPECT_EQ(BFloat16(std::numeric_limits<float>::infinity()), 0x7F80);
    EXPECT_TRUE(std::isnan(FromBFloat16(BFloat16(std::nanf("")))));
    EXPECT_EQ(FromBFloat16(0x3FC0), 1.5f);
    // Bounds keep 5 of bfloat16's 7 mantissa bits: steps of 1/32 between 1 and 2.
    static_assert(kBoundMantissaBits == 5);
    EXPECT_EQ(BoundCode(1.0f), 0x3F80 >> 2);
    EXPECT_EQ(FromBoundCode(BoundCode(1.0f + std::ldexp(1.0f, -6))), 1.0f);  // half a step: to even
    EXPECT_EQ(FromBoundCode(BoundCode(1.0f + 3 * std::ldexp(1.0f, -7))), 1.0f + std::ldexp(1.0f, -5));
    EXPECT_EQ(FromBoundCode(BoundCode(1.99f)), 2.0f);  // the carry into the exponent
    EXPECT_EQ(FromBoundCode(BoundCode(0.0f)), 0.0f);
    EXPECT_EQ(FromBoundCode(BoundCode(std::numeric_limits<float>::infinity())), std::numeric_limits<float>::infinity());
    for (float v : {3e-9f, 2.7e-6f, 0.37f, 41.0f})  // within half a step: 2^-6 relative
        EXPECT_NEAR(FromBoundCode(BoundCode(v)), v, v * std::ldexp(1.0f, -6)) << v;
}

TEST(ReportData, PlanarFilterUndone) {
    std::mt19937 rng(3);
    for (int bytes : {1, 2, 4})
        for (bool predict : {false, true})
            for (auto [w, h] : {std::pair{1, 1}, {7, 3}, {16, 9}}) {
                const std::uint32_t mask = bytes == 4 ? 0xFFFFFFFFu : (1u << (8 * bytes)) - 1;
                std::vector<std::uint32_t> values(std::size_t(3 * w * h));
                for (auto& v : values) v = std::uint32_t(rng()) & mask;
                const auto filtered = FilterPlanar(values, w, h, bytes, predict);
                ASSERT_EQ(filtered.size(), values.size() * std::size_t(bytes));
                EXPECT_EQ(UnfilterPlanar(filtered.data(), w, h, bytes, predict), values)
                    << bytes << " bytes, predict " << predict << ", " << w << "x" << h;
            }
}

TEST(ReportData, PlanarFilterLeavesSmoothImagesSmall) {
    // A plane a + b i + c j per channel, green = red + 5 and blue = red - 3: red's residuals are
    // its first value (1000: two bytes), its first row's steps (37) and first column's (11), one
    // byte each, and 0 inside; green's and blue's less red's and green's are 0 but at the first
    // pixel (5 and -8: a byte each).
    const int w = 20, h = 10;
    std::vector<std::uint32_t> values(std::size_t(3 * w * h));
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const std::uint32_t red = 1000 + 37u * std::uint32_t(i) + 11u * std::uint32_t(j);
            const std::size_t k = 3 * std::size_t(j * w + i);
            values[k] = red, values[k + 1] = red + 5, values[k + 2] = red - 3;
        }
    const auto filtered = FilterPlanar(values, w, h, 4, true);
    std::size_t nonzero = 0;
    for (auto b : filtered) nonzero += b != 0;
    EXPECT_EQ(nonzero, std::size_t(2 + (w - 1) + (h - 1) + 1 + 1));
    EXPECT_LT(Deflate(filtered).size(), 100u);
}

TEST(ReportData, DeflateUndone) {
    std::string text;
    for (int i = 0; i < 1000; ++i) text += "slr " + std::to_string(i % 17) + "\n";
    const std::vector<std::uint8_t> data(text.begin(), text.end());
    const auto deflated = Deflate(data);
    EXPECT_LT(deflated.size(), data.size() / 4);
    EXPECT_EQ(deflated[0] & 0x0F, 8) << "zlib's header: deflate";
    EXPECT_EQ(Inflate(deflated), data);
    std::vector<std::uint8_t> cut(deflated.begin(), deflated.begin() + 10);
    EXPECT_THROW(Inflate(cut), InputError);
}

Image Frame(int w, int h) {
    Image img;
    img.width = w;
    img.height = h;
    img.rgb.assign(std::size_t(w) * h * 3, 0.0f);
    img.depth.assign(std::size_t(w) * h, 0.0f);
    img.triangle.assign(std::size_t(w) * h, kNoTriangle);
    return img;
}

TEST(ReportData, HistogramBinsByHalfDecades) {
    Image img = Frame(8, 1);
    for (auto& t : img.triangle) t = 0;
    img.triangle[7] = kNoTriangle;  // not counted
    const std::vector<double> ratio = {0, 1e-5, std::pow(10.0, -3.5), 0.5, 1.0, 1.0000001, 11, 3};
    const auto bins = RatioHistogram(ratio, img);
    ASSERT_EQ(bins.size(), std::size_t(kHistogramBins));
    const std::vector<std::uint64_t> expected = {1, 2, 0, 0, 0, 0, 0, 0, 2, 1, 0, 1};
    EXPECT_EQ(bins, expected);
    EXPECT_DOUBLE_EQ(HistogramUpperEdge(8), 1.0);  // the budget closes bin 8
    EXPECT_EQ(HistogramUpperEdge(kHistogramBins - 1), std::numeric_limits<double>::infinity());
}

TEST(ReportData, LogMapStops) {
    const RgbImage map = LogRatioMap(5, 1, {0, 1e-4, 1, 10, 1e6});
    auto at = [&](int i, int c) { return map.rgb[std::size_t(3 * i + c)]; };
    EXPECT_EQ(at(0, 0) + at(0, 1) + at(0, 2), 0.0f);  // 0: black
    EXPECT_NEAR(at(1, 2), 0.30, 1e-6);                // 1e-4: dark blue
    EXPECT_NEAR(at(2, 0), 1.0, 1e-6);                 // the budget: yellow
    EXPECT_NEAR(at(2, 1), 0.9, 1e-6);
    EXPECT_NEAR(at(2, 2), 0.0, 1e-6);
    for (int c = 0; c < 3; ++c) {  // >= 10: white
        EXPECT_NEAR(at(3, c), 1.0, 1e-6);
        EXPECT_NEAR(at(4, c), 1.0, 1e-6);
    }
}

TEST(ReportData, PixelClasses) {
    Image img = Frame(5, 4);
    // Triangle 0 on columns 0..2, triangle 1 on columns 3..4 of rows 0..2; row 3 background.
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 5; ++i) img.triangle[img.Index(i, j)] = i < 3 ? 0 : 1;
    const auto cls = ClassifyPixels(img, {std::size_t(img.Index(0, 0))});
    auto at = [&](int i, int j) { return cls[img.Index(i, j)]; };
    EXPECT_EQ(at(0, 0), PixelClass::kAmbiguous);
    EXPECT_EQ(at(1, 1), PixelClass::kInterior);  // its 3x3 is all triangle 0
    EXPECT_EQ(at(2, 1), PixelClass::kEdge);      // next to triangle 1
    EXPECT_EQ(at(1, 2), PixelClass::kEdge);      // next to the background
    EXPECT_EQ(at(4, 0), PixelClass::kInterior);
    EXPECT_EQ(at(2, 3), PixelClass::kBackground);
}

// The stream of a written pixel script, inflated, and its arrays taken apart as the page does.
struct ReadBack {
    std::vector<std::uint8_t> classes;
    std::vector<std::uint32_t> reference, povray, bounds;
    std::vector<std::vector<std::int32_t>> targets;  // the codes, previous targets' added back
    std::vector<float> escapes;
    std::string header;
};

ReadBack ReadPixelScript(const std::string& path, int w, int h, bool pov, std::size_t targets) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    const std::string script = text.str();
    std::smatch m;
    EXPECT_TRUE(std::regex_search(script, m, std::regex("deflated: \"([A-Za-z0-9+/=]*)\"")));
    ReadBack r;
    r.header = script.substr(0, script.find("deflated"));
    const std::vector<std::uint8_t> data = Inflate(FromBase64(m[1].str()));
    const std::size_t n = std::size_t(w) * std::size_t(h);
    std::size_t off = 0;
    r.classes.assign(data.begin(), data.begin() + std::ptrdiff_t(n));
    off += n;
    r.reference = UnfilterPlanar(data.data() + off, w, h, 4, true);
    off += 12 * n;
    if (pov) {
        r.povray = UnfilterPlanar(data.data() + off, w, h, 2, true);
        off += 6 * n;
    }
    r.bounds = UnfilterPlanar(data.data() + off, w, h, 2, true);
    off += 6 * n;
    std::vector<std::uint32_t> previous(3 * n, 0);
    for (std::size_t t = 0; t < targets; ++t) {
        const auto stored = UnfilterPlanar(data.data() + off, w, h, 2, false);
        off += 6 * n;
        std::vector<std::int32_t> codes(3 * n);
        for (std::size_t k = 0; k < 3 * n; ++k) {
            previous[k] = (stored[k] + previous[k]) & 0xFFFF;
            codes[k] = std::int32_t(std::int16_t(std::uint16_t(previous[k])));
        }
        r.targets.push_back(codes);
    }
    EXPECT_EQ((data.size() - off) % 4, 0u);
    r.escapes.resize((data.size() - off) / 4);
    if (!r.escapes.empty()) std::memcpy(r.escapes.data(), data.data() + off, data.size() - off);
    return r;
}

TEST(ReportData, PixelScriptReadBack) {
    // 4x2: pixel 0 background in both; pixels 1..6 covered; pixel 7 covered by the target only
    // (a coverage mismatch: no bound, so its difference is escaped).
    const int w = 4, h = 2;
    Image ref = Frame(w, h), a = Frame(w, h), b = Frame(w, h);
    std::vector<float> bounds(3 * 8, 0.0f);
    for (std::size_t p = 0; p < 8; ++p)
        for (int c = 0; c < 3; ++c) {
            const std::size_t k = 3 * p + std::size_t(c);
            ref.rgb[k] = 0.25 + 0.01 * double(p) + 0.1 * c + 1e-9;
            a.rgb[k] = b.rgb[k] = ref.rgb[k];
        }
    for (std::size_t p = 1; p < 7; ++p) {
        ref.triangle[p] = a.triangle[p] = b.triangle[p] = 0;
        for (int c = 0; c < 3; ++c) bounds[3 * p + std::size_t(c)] = float(1e-6 * double(p));
    }
    a.triangle[7] = b.triangle[7] = 0;
    a.rgb[3 * 2 + 0] += 0.5e-6;     // pixel 2 red: ratio 0.25
    a.rgb[3 * 3 + 1] -= 2.9999e-6;  // pixel 3 green: ratio -1.000 (rounded from -0.99997)
    a.rgb[3 * 7 + 2] = 0.9;         // pixel 7 blue: escaped (no bound)
    b.rgb[3 * 7 + 2] = 0.9;
    a.rgb[3 * 0 + 0] += 0.125;  // background in both: not stored
    b.rgb[3 * 0 + 0] += 0.125;
    RgbImage pov;
    pov.width = w, pov.height = h;
    pov.rgb.assign(3 * 8, 0.5f);
    const std::string path = testing::TempDir() + "/readback_pixels.js";
    WritePixelScript(path, "readback", ref, pov, ClassifyPixels(ref, {}), bounds,
                     {{"a", &a}, {"b", &b}, {"a-again", &a}});
    const ReadBack r = ReadPixelScript(path, w, h, true, 3);
    EXPECT_NE(r.header.find("targets: [\"a\", \"b\", \"a-again\"]"), std::string::npos) << r.header;
    EXPECT_EQ(r.classes[0], std::uint8_t(PixelClass::kBackground));
    for (std::size_t k = 0; k < 3 * 8; ++k) {
        EXPECT_EQ(std::int32_t(r.reference[k]), std::int32_t(std::nearbyint(ref.rgb[k] * 1e6))) << k;
        EXPECT_EQ(r.povray[k], 32768u) << k;  // 0.5 in 16 bits
        EXPECT_EQ(r.bounds[k], BoundCode(float(bounds[k] * kPixelScale))) << k;
    }
    auto code = [&](std::size_t t, std::size_t p, int c) { return r.targets[t][3 * p + std::size_t(c)]; };
    EXPECT_EQ(code(0, 2, 0), 250);    // 0.5e-6 / 2e-6 in thousandths
    EXPECT_EQ(code(0, 3, 1), -1000);  // -2.9999e-6 / 3e-6
    EXPECT_EQ(code(0, 0, 0), 0);      // background in both
    EXPECT_EQ(code(0, 7, 2), kEscaped);
    EXPECT_EQ(code(1, 2, 0), 0);  // b agrees with the reference there
    EXPECT_EQ(code(1, 7, 2), kEscaped);
    EXPECT_EQ(r.targets[2], r.targets[0]);  // a again: the same codes
    ASSERT_EQ(r.escapes.size(), 3u);        // a, b and a again at pixel 7 blue
    for (float e : r.escapes) EXPECT_EQ(e, float(0.9 - ref.rgb[3 * 7 + 2]));
    for (std::size_t k = 0; k < 3 * 8; ++k) {
        if (k != 3 * 2 && k != 3 * 3 + 1 && k != 3 * 7 + 2) {
            EXPECT_EQ(r.targets[0][k], 0) << k;
        }
    }
}

}  // namespace
}  // namespace slr::test
