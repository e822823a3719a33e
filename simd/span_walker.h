// SPDX-License-Identifier: MIT
// The SIMD renderer's coverage: the raster rules by incremental integer edge stepping.
#pragma once

#include <array>
#include <cstdint>

#include "reference/vertex_stage.h"

namespace slr::simd {

// Scope: the covered samples of one snapped triangle, row by row, and the exact edge function
// values at each span's first sample. An implementation of DESIGN.md's raster rules that is
// independent of reference/raster.cpp: instead of dividing per row, each edge keeps its span
// bound as quotient and remainder and steps both from row to row (Bresenham's way), so that the
// cross-check compares two different derivations of the same exact coverage.
class SpanWalker {
public:
    SpanWalker(const ScreenTriangle& tri, int width, int height) : SpanWalker(tri, 0, width, 0, height) {}
    // Only the samples of pixels [x0, x1) x [y0, y1) (a tile). invertedTieBreak plants a
    // fault for the fuzzer's tests: samples on an edge go to the right/bottom triangle.
    SpanWalker(const ScreenTriangle& tri, int x0, int x1, int y0, int y1, bool invertedTieBreak = false)
        : SpanWalker({&tri.v[0], &tri.v[1], &tri.v[2]}, x0, x1, y0, y1, invertedTieBreak) {}
    // The triangle by its vertices in place (a ScreenGeometry's, without copying them out).
    SpanWalker(const std::array<const ScreenVertex*, 3>& v, int x0, int x1, int y0, int y1,
               bool invertedTieBreak = false);

    struct Span {
        int y, x0, x1;
        std::array<std::int64_t, 3> edgeAtX0;  // E_k at the centre of pixel x0 (>= threshold)
    };
    bool Next(Span& span);

    std::int64_t Area2() const { return area2_; }
    // Change of E_k per pixel step in x.
    std::int64_t EdgeStepX(int k) const { return -edges_[k].dy * std::int64_t{256}; }

private:
    struct Edge {
        std::int64_t dx, dy, x0, y0;
        std::int64_t threshold;  // 0 on top-left edges, 1 elsewhere
        std::int64_t c;          // E at x = 0 of the current row: dx (ys - y0) + dy x0
        // Non-horizontal edges: the bound floor(num / den) kept as quotient and remainder.
        std::int64_t quotient, remainder, den, stepQuotient, stepRemainder;
    };
    void StepRow();

    std::array<Edge, 3> edges_{};
    std::int64_t area2_ = 0;
    int xMin_ = 0, xMax_ = 0;  // inclusive pixel bounds
    int row_ = 0, rowEnd_ = 0;
};

}  // namespace slr::simd
