// SPDX-License-Identifier: MIT
// Image files through OpenImageIO: 16-bit PNG (linear or sRGB), float EXR with R, G, B, A, Z.
#pragma once

#include <string>
#include <vector>

#include "core/image.h"

namespace slr {

enum class PngEncoding { kLinear, kSrgb };

// .png: 16-bit RGB, clipped to [0, 1], linear unless kSrgb; .exr: float R, G, B, A (coverage),
// Z (view depth, +inf where uncovered). Throws InputError on an unknown extension or failure.
void WriteImage(const Image& image, const std::string& path, PngEncoding encoding = PngEncoding::kLinear);

// An RGB image read back as float (PNG: k/65535 exactly), row 0 at the top.
struct RgbImage {
    int width = 0, height = 0;
    std::vector<float> rgb;
    float At(int i, int j, int c) const { return rgb[(std::size_t(j) * width + i) * 3 + c]; }
};
RgbImage ReadRgbImage(const std::string& path);
void WriteRgbImage(const RgbImage& image, const std::string& path, PngEncoding encoding);
RgbImage ToRgb(const Image& image);
// An 8-bit PNG for people to look at: sRGB-encoded from linear (renders), or as it is
// (heat maps, whose values are already display colours).
void WritePreviewPng(const RgbImage& image, const std::string& path, bool fromLinear);

// The sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1].
double LinearToSrgb(double v);

}  // namespace slr
