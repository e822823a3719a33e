// SPDX-License-Identifier: MIT
// The textbook's scanline walk of one triangle: left edge, then across the span.
#pragma once

#include <array>

#include "reference/raster.h"
#include "reference/span.h"

namespace slr::ref {

// Per-vertex interpolant vector for the given interpolation mode (see span.h).
std::array<double, kNumInterpolants> VertexInterpolants(const ScreenVertex& v, Interpolation interpolation);

// Scope: produces the spans of one triangle, row by row from the top. Coverage comes from the
// exact CoveredSpan of raster.h. The interpolants follow the textbook: along the active left
// edge the values at the row's crossing point are stepped incrementally from row to row
// (I_a(y+1) = I_a(y) + dI_a/dy), then the span starts at I_a + (x0 + 1/2 - x_a) dI/dx, with
// dI/dx the triangle's constant gradient. Does not: shade, depth-test.
class ScanlineWalker {
public:
    ScanlineWalker(const ScreenTriangle& tri, Interpolation interpolation, int width, int height);

    // Fills the next non-empty span; false when the triangle is done.
    bool Next(ScanSpan& span);

    // The plane-equation value of interpolant k at the centre of pixel (i, j): the direct
    // evaluation that the incremental walk must agree with (to rounding).
    double DirectValue(int k, int i, int j) const;

private:
    struct EdgeWalker {
        int firstRow = 0, lastRow = -1;  // rows whose sample line meets the edge
        int row = 0;                     // the row x and values belong to
        double x = 0, dxPerRow = 0;      // crossing point, in pixels
        std::array<double, kNumInterpolants> value{}, dValuePerRow{};
    };
    void Advance(EdgeWalker& e, int row);

    TriangleCoverage coverage_;
    int width_;
    int row_;
    std::array<std::array<double, kNumInterpolants>, 3> vertexValues_;
    std::array<double, 2> origin_;  // vertex 0 in pixels
    std::array<double, kNumInterpolants> dx_{}, dy_{};
    std::array<EdgeWalker, 3> left_;  // left edges (at most two are used)
    int numLeft_ = 0;
};

}  // namespace slr::ref
