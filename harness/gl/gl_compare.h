// SPDX-License-Identifier: MIT
// Internal to harness/gl/: what the EGL rasterizer hands the comparison.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "harness/gl/gl_raster.h"

namespace slr {

// px: the corners' reach within which triangles are drawn (gl_raster.h).
inline constexpr double kGlReach = 2048;

#if SLR_WITH_GL
// The comparison of GL's ids and depths (and Gouraud colours) with the reference's, given what
// GL drew: drawn[t] = 0 for triangles beyond GL's range (their samples not compared).
GlComparison CompareFrames(const std::vector<ScreenTriangle>& triangles, const Image& reference,
                           const std::vector<char>& drawn, const std::vector<std::uint32_t>& glId,
                           const std::vector<float>& glDepth, const std::vector<float>& glColour,
                           const GlColours& colours, std::string renderer);
#endif

}  // namespace slr
