// SPDX-License-Identifier: MIT
// Exact coverage of snapped triangles: integer edge functions with the top-left fill rule.
#pragma once

#include <array>
#include <cstdint>

#include "core/vertex_stage.h"

namespace slr::ref {

// Scope: which samples a ScreenTriangle covers. Does: the edge function
//   E(x, y) = dx * (y - y0) - dy * (x - x0)     (Fixed.8 coordinates, int64, exact)
// of each directed edge (x0, y0) -> (x0 + dx, y0 + dy), positive inside; a sample on an edge is
// covered only if the edge is a top edge (dy == 0, dx > 0: the interior lies below it, y down)
// or a left edge (dy < 0: the interior lies to its right). Two triangles sharing an edge see it
// with opposite directions, so exactly one of them owns each sample on it.
// Does not: clip (the vertex stage's guard band bounds the coordinates), interpolate.
struct Edge {
    std::int64_t x0, y0, dx, dy;
    bool topLeft;
    // Smallest value of E at which a sample counts as covered.
    std::int64_t Threshold() const { return topLeft ? 0 : 1; }
    std::int64_t Evaluate(std::int64_t x, std::int64_t y) const { return dx * (y - y0) - dy * (x - x0); }
};

struct TriangleCoverage {
    std::array<Edge, 3> edges;     // edge k runs from vertex k to vertex k+1
    int rowBegin = 0, rowEnd = 0;  // rows whose sample line crosses the triangle, clamped
};

TriangleCoverage SetupCoverage(const ScreenTriangle& tri, int height);

// Direct test of one sample (pixel i, j): the definition the scanline spans must reproduce.
bool SampleCovered(const TriangleCoverage& cov, int i, int j);

// The covered samples of row j as the pixel range [begin, end) clamped to [0, width);
// begin >= end when none. Solves E(256 i + 128, 256 j + 128) >= threshold for i exactly.
struct Span {
    int begin = 0, end = 0;
    bool Empty() const { return begin >= end; }
};
Span CoveredSpan(const TriangleCoverage& cov, int j, int width);

// Sample position of pixel index i in Fixed.8.
constexpr std::int64_t SampleCoordinate(int i) { return std::int64_t{i} * kSubpixelScale + kSubpixelScale / 2; }

}  // namespace slr::ref
