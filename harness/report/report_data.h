// SPDX-License-Identifier: MIT
// What the report's pages show besides images: each scene's pixel values for the readout under
// the pointer (a script beside the images, so that the report works from file://, where a page
// may not read the pixels of its own images), the histogram of error/bound, and plots as SVG.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/image.h"
#include "harness/io/image_io.h"

namespace slr {

// The classes of the readout: no triangle in the reference; interior; an edge pixel (its 3x3
// neighbourhood shows another triangle or the background: the POV-Ray comparison's edge rule);
// a depth outcome the float error left ambiguous on some target.
enum class PixelClass : std::uint8_t { kBackground = 0, kInterior = 1, kEdge = 2, kAmbiguous = 3 };
std::vector<PixelClass> ClassifyPixels(const Image& reference, const std::vector<std::size_t>& ambiguousPixels);

// Writes DIR/NAME_pixels.js: slrPixels[NAME] = {width, height, the targets' names, and one
// zlib stream (base64) that the page inflates with the browser's DecompressionStream}. The
// readout shows what the stream holds, no more: it stores each value at the precision the
// readout prints, so that deflate is left with little noise. In this order, little-endian;
// "planar" arrays channel by channel, each value less its prediction (left + up - up-left; not
// for the targets, whose values are noise), byte plane by byte plane:
//   classes     u8 per pixel (PixelClass)
//   reference   i32 planar: the reference's colour in millionths (round(v 1e6), the readout's 6
//               decimals; kNotANumber for NaN), clamped to the int32 range
//   povray      u16 planar: POV-Ray's 16-bit linear value (only if it rendered the scene)
//   bounds      u16 planar: each channel's error bound times kPixelScale as a bfloat16 (the
//               upper half of a float32, rounded to nearest: 8 significant bits, 2-3 digits)
//   per target  i16 planar: (target - reference) / bound in thousandths (kRatioScale), 0 where
//               neither has a triangle; kEscaped where the bound is 0 or the ratio beyond
//               +-32.7, that difference then a float32 in the escapes that follow; each stored
//               less the previous target's (mod 2^16), so that targets that agree cost nothing
//   escapes     f32: the escaped differences, target by target in pixel order
// So the readout's error/bound is the comparison's to 0.001, and a difference is that ratio
// times the stored bound.
constexpr double kPixelScale = 1048576.0;
constexpr double kMillionths = 1e6;
constexpr double kRatioScale = 1000.0;
constexpr std::int16_t kEscaped = -32768;
constexpr std::int32_t kNotANumber = -2147483647 - 1;
struct TargetFrame {
    std::string target;
    const Image* frame = nullptr;
};
std::uint16_t BFloat16(float value);  // round to nearest even; NaN stays NaN
float FromBFloat16(std::uint16_t value);
// A bound as stored: a bfloat16 with kBoundMantissaBits of its 7 mantissa bits (rounded to
// nearest even), shifted down by the bits dropped.
constexpr int kBoundMantissaBits = 5;
std::uint16_t BoundCode(float value);
float FromBoundCode(std::uint16_t code);
// The planar filter of the stream's arrays (bytes per value 1, 2 or 4; predict: subtract the
// left + up - up-left prediction, wrapping) and its inverse (the tests'; the page has its own).
std::vector<std::uint8_t> FilterPlanar(const std::vector<std::uint32_t>& values, int width, int height, int bytes,
                                       bool predict);
std::vector<std::uint32_t> UnfilterPlanar(const std::uint8_t* data, int width, int height, int bytes, bool predict);
// zlib's format (RFC 1950), what DecompressionStream("deflate") reads; and its inverse.
std::vector<std::uint8_t> Deflate(const std::vector<std::uint8_t>& data);
std::vector<std::uint8_t> Inflate(const std::vector<std::uint8_t>& data);
void WritePixelScript(const std::string& path, const std::string& name, const Image& reference, const RgbImage& pov,
                      const std::vector<PixelClass>& classes, const std::vector<float>& channelBounds,
                      const std::vector<TargetFrame>& targets);

// Error/bound histogram: bin 0 exactly 0, then half decades from 1e-4 (bin 1: (0, 10^-3.5]) to
// 10 (bin 10: (10^0.5, 10]), bin 11 above 10. The budget line, 1, is the edge of bins 8 and 9.
constexpr int kHistogramBins = 12;
std::vector<std::uint64_t> RatioHistogram(const std::vector<double>& ratio, const Image& reference);
double HistogramUpperEdge(int bin);  // bin's upper edge (0 for bin 0, infinity for the last)

// Heat map of error/bound on a log scale: black where the ratio is 0 or there is no triangle,
// 1e-4 .. 10 through dark blue, magenta and orange to yellow at the budget (1) and white at 10
// and beyond; the legend is LogRatioLegendHtml.
RgbImage LogRatioMap(int width, int height, const std::vector<double>& ratio);
std::string LogRatioLegendHtml();

// Inline SVG plots for the report (no library: a few rectangles and polylines).
std::string HistogramSvg(const std::map<std::string, std::vector<std::uint64_t>>& perTarget);
struct TimelinePoint {
    double seconds = 0;
    std::uint64_t cases = 0;
    std::map<std::string, double> maxErrorOverBound;
};
std::string TimelineSvg(const std::vector<TimelinePoint>& timeline);

std::string Base64(const std::uint8_t* data, std::size_t size);
std::vector<std::uint8_t> FromBase64(const std::string& text);
std::uint16_t HalfFloat(float value);  // round to nearest even; overflow to infinity

}  // namespace slr
