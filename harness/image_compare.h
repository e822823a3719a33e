// SPDX-License-Identifier: MIT
// Named image comparisons (built on OpenImageIO's), with evidence images on failure.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "harness/image_io.h"
#include "reference/image.h"

namespace slr {

// exact:     every channel equal.
// maxabs:    max |a - b| <= threshold.
// percent:   at most `percent` % of pixels have a channel with |a - b| > threshold.
// edge:      position-tolerant (as dEQP's verifier): a pixel over the threshold still passes if
//            it lies within `radius` pixels of an edge (a silhouette or shadow boundary, given
//            as a mask; without a mask every pixel may) and its value matches, within the
//            threshold, a's value at some pixel within `radius` (either side of the edge).
//            Those pixels are counted and reported, never hidden.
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
    std::size_t over = 0;         // pixels with a channel over the threshold
    std::size_t edgeMatched = 0;  // of those, passed by the edge rule
    std::size_t failing = 0;      // pixels that fail the metric
    double maxError = 0, meanError = 0, rmsError = 0, psnr = 0;
    int maxX = 0, maxY = 0, maxChannel = 0;
    std::string Summary() const;  // one line
};

// a is the reference. edgeMask: one byte per pixel, non-zero near an edge (kEdge only).
// errorMap, if given, receives a heat map of max |a - b| per pixel (black = equal; dark red =
// 1 LSB; through yellow to white at 1/16 = 4096 LSB, log scale; blue = passed by the edge rule).
CompareResult CompareImages(const RgbImage& a, const RgbImage& b, const CompareSpec& spec,
                            const std::vector<std::uint8_t>* edgeMask = nullptr, RgbImage* errorMap = nullptr);

// A frame as the 16-bit PNG it would be written to: clipped to [0, 1], rounded as POV-Ray does.
RgbImage Quantize16(const Image& image);

// Pixels within `radius` of a silhouette: a neighbour shows a different object (or none).
// objectOf maps a triangle id to its object; with internalEdges, any different triangle counts.
std::vector<std::uint8_t> SilhouetteMask(const Image& image, const std::vector<int>& objectOf, int radius,
                                         bool internalEdges);

// Heat map of a per-pixel ratio (e.g. error / bound): black 0, red 1/2, yellow 1, white >= 2.
RgbImage RatioMap(int width, int height, const std::vector<double>& ratio);

}  // namespace slr
