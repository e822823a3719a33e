// SPDX-License-Identifier: MIT
// The SIMD renderer's coverage: the raster rules by incremental integer edge stepping.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "core/vertex_stage.h"
#include "simd/span_kernel.h"

namespace slr::simd {

// Scope: the covered samples of one snapped triangle, row by row. An implementation of
// the raster rules (docs/design.md section 2) that is independent of reference/raster.cpp: instead of dividing
// per row, each sloped edge keeps its span bound as quotient and remainder and steps both from
// row to row (Bresenham's way), so that the cross-check compares two different derivations of
// the same exact coverage. A horizontal edge bounds rows, not columns: it becomes part of the
// row range. The per-triangle part (EdgeSetup) is computed once for a triangle walked in several
// tiles; each tile's walk then costs two divisions per sloped edge (its bound on the first row
// and its step) and a few adds per row. (The frame walks triangles of several rows in a tile
// by TileSpansKernel instead, a division per row and edge on batches of rows.)
class SpanWalker {
public:
    // E_k of a set-up at the centre of pixel (x, y), evaluated directly (for tests).
    static std::int64_t EdgeAt(const EdgeSetup& setup, int k, int x, int y);
    // How its floor divisions by 256 are done: by int64 division (the definition, for the
    // front-end oracle), or as shifts (the frame's).
    enum class Division { kInteger, kShifts };
    static void Prepare(const std::array<const ScreenVertex*, 3>& v, EdgeSetup& setup,
                        Division division = Division::kShifts);
    // The same from the vectorised vertex stage's records (their snapped x, y are ScreenVertex's).
    static void Prepare(const std::array<const ProjectedVertex*, 3>& v, EdgeSetup& setup, Division division);
    static EdgeSetup Prepare(const std::array<const ScreenVertex*, 3>& v) {
        EdgeSetup setup;
        Prepare(v, setup);
        return setup;
    }

    SpanWalker(const ScreenTriangle& tri, int width, int height) : SpanWalker(tri, 0, width, 0, height) {}
    // Only the samples of pixels [x0, x1) x [y0, y1) (a tile).
    SpanWalker(const ScreenTriangle& tri, int x0, int x1, int y0, int y1)
        : SpanWalker(Prepare({&tri.v[0], &tri.v[1], &tri.v[2]}), x0, x1, y0, y1) {}
    SpanWalker(const EdgeSetup& setup, int x0, int x1, int y0, int y1);

    struct Span {
        int y, x0, x1;
    };
    // The next row's covered samples [x0, x1); false after the last row.
    bool Next(Span& span) {
        while (row_ < rowEnd_) {
            if (row_ == switchRow_) SwitchToLowerEdge();
            const std::int64_t hi = std::min(xMax_, right_.quotient), lo = std::max(xMin_, -left_.quotient);
            span.y = row_++;
            right_.Step();
            left_.Step();
            if (lo <= hi) {
                span.x0 = int(lo);
                span.x1 = int(hi + 1);
                return true;
            }
        }
        return false;
    }

    std::int64_t Area2() const { return area2_; }

private:
    // A sloped edge's column bound at the current row, floor(num / den) as quotient and
    // remainder in [0, den): right edges (dy > 0) bound the span's last column, left edges
    // (dy < 0) its first as -quotient.
    struct Bound {
        std::int64_t quotient, remainder, den, stepQuotient, stepRemainder;
        void Step() {
            quotient += stepQuotient;
            remainder += stepRemainder;
            const bool carry = remainder >= den;
            remainder -= carry ? den : 0;
            quotient += carry;
        }
    };
    static Bound BoundAt(const SpanEdge& e, int row);
    void SwitchToLowerEdge();
    // One bound per side: a triangle's side with two sloped edges bounds its rows above their
    // shared vertex by the upper edge and from there on by the lower (on the vertex's own row
    // both give the same bound, and beyond it the other edge's line lies outside the triangle),
    // so each row takes one bound per side; the lower edge's bound is computed on its first
    // row (switchRow_).
    Bound right_{}, left_{};
    SpanEdge lower_{};  // the edge that takes over at switchRow_
    bool lowerIsRight_ = false;
    int switchRow_ = -1;
    std::int64_t area2_ = 0;
    std::int64_t xMin_ = 0, xMax_ = 0;  // inclusive pixel bounds
    int row_ = 0, rowEnd_ = 0;
};

}  // namespace slr::simd
