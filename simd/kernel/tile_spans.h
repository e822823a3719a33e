// SPDX-License-Identifier: MIT
// One triangle's spans in one tile on batches of doubles, a row per lane (TileSpansKernel,
// simd/span_kernel.h: the bounds and why they are exact).
// Part of the span kernel body (simd/span_kernel_impl.h): templates on Arch only, included
// only from simd/arch/*.cpp (docs/design.md, "one target per object").
#pragma once

#include <cstdint>

#include "simd/kernel/vertex_projection.h"
#include "simd/span_kernel.h"

namespace slr::simd {
namespace detail {

// Lane k's number, k = 0 .. 15 (the widest batch of doubles is 8). A member of a template on
// Arch: an inline variable would be one symbol shared by every target's object
// (scripts/check-arch-objects.sh).
template <class Arch>
struct DoubleLaneNumbers {
    alignas(64) static constexpr double kValues[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
};

template <class Arch>
int TileSpansT(const TileSpansInput& in) {
    using L = DoubleLanes<Arch>;
    using D = typename L::D;
    constexpr int kLanes = int(D::size);
    static_assert(kLanes <= 16);
    alignas(64) double lo[kLanes], hi[kLanes], b1[kLanes], b2[kLanes];
    const TriangleWalk& w = *in.walk;
    // The sloped edges: num = dx (ys - y0) + c with c = dy x0 - 128 dy - t (in int64, exact).
    D dx[3], y0[3], c[3], den[3];
    bool right[3];
    int sloped = 0;
    for (const SpanEdge& e : w.edges.edges) {
        if (e.dy == 0) continue;
        dx[sloped] = D(double(e.dx));
        y0[sloped] = D(double(e.y0));
        c[sloped] = D(double(std::int64_t(e.dy) * e.x0 - 128 * std::int64_t(e.dy) - e.threshold));
        den[sloped] = D(256.0 * double(e.dy > 0 ? e.dy : -e.dy));
        right[sloped] = e.dy > 0;
        ++sloped;
    }
    const D laneRow = D::load_unaligned(DoubleLaneNumbers<Arch>::kValues), xMin = D(double(in.xMin)),
            xMax = D(double(in.xMax));
    const D p0x = D(w.p0x), p0y = D(w.p0y), ex1 = D(w.ex1), ey1 = D(w.ey1), ex2 = D(w.ex2), ey2 = D(w.ey2),
            invArea = D(w.invArea), half = D(0.5);
    int n = 0;
    for (int row = in.rowBegin; row < in.rowEnd; row += kLanes) {
        const D j = D(double(row)) + laneRow;
        const D ys = j * D(256.0) + D(128.0);
        D first = xMin, last = xMax;
        for (int s = 0; s < sloped; ++s) {
            const D q = L::Floor((dx[s] * (ys - y0[s]) + c[s]) / den[s]);
            if (right[s])
                last = L::Min(last, q);
            else
                first = L::Max(first, D(0.0) - q);
        }
        const D px = first + half - p0x, py = j + half - p0y;
        ((px * ey2 - py * ex2) * invArea).store_unaligned(b1);
        ((ex1 * py - ey1 * px) * invArea).store_unaligned(b2);
        first.store_unaligned(lo);
        last.store_unaligned(hi);
        const int rows = in.rowEnd - row < kLanes ? in.rowEnd - row : kLanes;
        for (int k = 0; k < rows; ++k) {
            if (lo[k] > hi[k]) continue;
            SpanInput& span = in.out[n++];
            span.y = row + k - in.tileY0;
            span.x0 = int(lo[k]) - in.tileX0;
            span.x1 = int(hi[k]) + 1 - in.tileX0;
            span.b1 = float(b1[k]);
            span.b2 = float(b2[k]);
            span.db1 = w.db1;
            span.db2 = w.db2;
        }
    }
    return n;
}

}  // namespace detail

template <class Arch>
int TileSpansKernel::operator()(Arch, const TileSpansInput& in) const {
    return detail::TileSpansT<Arch>(in);
}

}  // namespace slr::simd
