// SPDX-License-Identifier: MIT
// Named image comparisons (built on OpenImageIO's), with evidence images on failure.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"
#include "harness/io/image_io.h"

namespace slr {

// exact:     every channel equal.
// maxabs:    max |a - b| <= threshold.
// percent:   at most `percent` % of pixels have a channel with |a - b| > threshold.
// edge:      position-tolerant (as dEQP's verifier). With edge ranges given: every interior
//            pixel must be within the threshold; an edge pixel over it is matched when its
//            value lies in the pixel's range (either side of the edge, or a blend), else it
//            is unmatched; edge pixels are counted by kind and reported, never hidden, but
//            only interior pixels decide. Without edge ranges every pixel is an edge pixel
//            whose range is a's values within `radius`, and every pixel must match.
enum class Metric { kExact, kMaxAbs, kPercentOver, kEdge };
const char* Name(Metric m);
bool ParseMetric(const std::string& name, Metric* out);

struct CompareSpec {
    Metric metric = Metric::kMaxAbs;
    double threshold = 0;  // linear units (1/65535 is one 16-bit LSB)
    double percent = 0;
    int radius = 1;
};

struct CompareResult {
    std::string metric;
    double threshold = 0;
    bool passed = false;
    std::size_t pixels = 0;
    std::size_t over = 0;                           // pixels with a channel over the threshold
    std::size_t edgeMatched = 0;                    // of those, passed by the edge rule
    std::size_t failing = 0;                        // pixels that fail the metric
    std::size_t edgePixels = 0, edgeUnmatched = 0;  // kEdge with ranges: edge pixels, and those
                                                    // over the threshold matching neither side
    double maxError = 0, meanError = 0, rmsError = 0, psnr = 0;
    int maxX = 0, maxY = 0, maxChannel = 0;
    std::vector<std::array<int, 2>> firstFailing;   // up to 8 failing pixels, in scan order
    std::vector<std::array<int, 2>> failingPixels;  // all of them and the unmatched edge pixels (<= 2^20)
    std::string Summary() const;                    // one line
};

// Edge pixels and what each may match: per pixel a [lo, hi] range per channel (6 floats:
// lo r g b, hi r g b); a pixel is an edge pixel where lo <= hi.
struct EdgeRanges {
    int width = 0, height = 0;
    std::vector<float> range;
    bool IsEdge(int i, int j) const { return range[Index(i, j)] <= range[Index(i, j) + 3]; }
    std::size_t Index(int i, int j) const { return (std::size_t(j) * std::size_t(width) + std::size_t(i)) * 6; }
};

// a is the reference. For kEdge, edges (if given) says which pixels are edge pixels and what
// they may match; without it every pixel may match the range of a's values within the radius.
// errorMap, if given, receives a heat map of max |a - b| per pixel (black = equal; dark red =
// 1 LSB; through yellow to white at 4096 LSB, log scale; blue = passed by the edge rule).
CompareResult CompareImages(const RgbImage& a, const RgbImage& b, const CompareSpec& spec,
                            const EdgeRanges* edges = nullptr, RgbImage* errorMap = nullptr);

// A frame as the 16-bit PNG it would be written to: clipped to [0, 1], rounded as POV-Ray does.
RgbImage Quantize16(const Image& image);

// Heat map of a per-pixel ratio (e.g. error / bound): black 0, red 1/2, yellow 1, white >= 2.
RgbImage RatioMap(int width, int height, const std::vector<double>& ratio);

}  // namespace slr
