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
#include "harness/image_io.h"

namespace slr {

// The classes of the readout: no triangle in the reference; interior; an edge pixel (its 3x3
// neighbourhood shows another triangle or the background: the POV-Ray comparison's edge rule);
// a depth outcome the float error left ambiguous on some target.
enum class PixelClass : std::uint8_t { kBackground = 0, kInterior = 1, kEdge = 2, kAmbiguous = 3 };
std::vector<PixelClass> ClassifyPixels(const Image& reference, const std::vector<std::size_t>& ambiguousPixels);

// Writes DIR/NAME_pixels.js: slrPixels[NAME] = {width, height, the reference as float32 RGB,
// POV-Ray as 16-bit linear RGB (or null: not rendered), the class, each channel's error bound,
// and each target's difference from the reference per channel}, all base64 little-endian.
// Bounds and differences are IEEE half floats of the value times 2^20 (kPixelScale): 3
// significant digits from 6e-14 up to 0.0625, where a difference beyond that shows as infinite.
// That is the size of a 16-bit image per channel, where floats would double it.
constexpr double kPixelScale = 1048576.0;
struct TargetFrame {
    std::string target;
    const Image* frame = nullptr;
};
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
std::uint16_t HalfFloat(float value);  // round to nearest even; overflow to infinity

}  // namespace slr
