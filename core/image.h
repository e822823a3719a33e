// SPDX-License-Identifier: MIT
// A rendered frame, as every renderer returns it.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "core/scene.h"

namespace slr {

inline constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;

// Scope: linear RGB (unclipped), the screen triangle that won the depth test at each sample
// (coverage: != kNoTriangle) and the view depth there (+inf where uncovered). Row 0 is the top.
struct Image {
    int width = 0, height = 0;
    std::vector<double> rgb;              // 3 per pixel
    std::vector<double> depth;            // view depth along the camera's forward axis
    std::vector<std::uint32_t> triangle;  // index into the vertex stage's output

    Image() = default;
    Image(int w, int h, const Vec3& background)
        : width(w),
          height(h),
          rgb(std::size_t(w) * std::size_t(h) * 3),
          depth(std::size_t(w) * std::size_t(h), std::numeric_limits<double>::infinity()),
          triangle(std::size_t(w) * std::size_t(h), kNoTriangle) {
        for (std::size_t i = 0; i < depth.size(); ++i)
            for (int c = 0; c < 3; ++c) rgb[3 * i + c] = background[c];
    }
    std::size_t Index(int i, int j) const { return std::size_t(j) * std::size_t(width) + std::size_t(i); }
    Vec3 Colour(int i, int j) const {
        const std::size_t k = 3 * Index(i, j);
        return {rgb[k], rgb[k + 1], rgb[k + 2]};
    }
    bool Covered(int i, int j) const { return triangle[Index(i, j)] != kNoTriangle; }
};

}  // namespace slr
