// SPDX-License-Identifier: MIT
// Incremental exact edge stepping.
#include "simd/span_walker.h"

#include <stdexcept>

#include "core/fill_rule.h"

namespace slr::simd {
namespace {

constexpr std::int64_t kOne = 256, kHalf = 128;  // one pixel and half a pixel in Fixed.8

// floor(a / b) for b > 0, as quotient and a remainder in [0, b), by int64 division.
void FloorDivModInteger(std::int64_t a, std::int64_t b, std::int64_t& q, std::int64_t& r) {
    q = a / b;
    r = a % b;
    if (r < 0) {
        r += b;
        --q;
    }
}

// The same through a double quotient where that is exact, which is many times faster than an
// int64 division. For |a|, b < 2^53 both convert exactly and a / b is correctly rounded:
// |fl(a/b) - a/b| <= 2^-53 |a| / b < 1 / b, while a non-integer a/b is at least 1 / b from
// every integer, so no integer lies between a/b and fl(a/b) (an integer quotient is exact):
// floor(fl(a/b)) = floor(a/b). Truncation and a step down below zero take the floor (std::floor
// is a library call on baseline x86-64); the remainder then follows exactly in int64.
constexpr std::int64_t kExactInDouble = std::int64_t(1) << 53;
// floor(a / b) and the remainder from quotient = fl(a / b), for |a|, b < 2^53.
[[gnu::always_inline]] inline void FloorFromQuotient(std::int64_t a, std::int64_t b, double quotient, std::int64_t& q,
                                                     std::int64_t& r) {
    q = std::int64_t(quotient);
    q -= double(q) > quotient;
    r = a - q * b;
}
[[gnu::always_inline]] inline void FloorDivMod(std::int64_t a, std::int64_t b, std::int64_t& q, std::int64_t& r) {
    if (a <= -kExactInDouble || a >= kExactInDouble || b >= kExactInDouble) return FloorDivModInteger(a, b, q, r);
    FloorFromQuotient(a, b, double(a) / double(b), q, r);
}

// The edges' 32-bit fields hold coordinates below 2^30 in magnitude (the stage keeps them within
// 2^28.1) and so differences below 2^31.
bool InEdgeRange(std::int64_t c) { return c > -(std::int64_t(1) << 30) && c < (std::int64_t(1) << 30); }

// TileSpansKernel's bound on |num| needs coordinates below 2^24 (simd/span_kernel.h).
bool InExactRange(std::int64_t c) { return c > -(std::int64_t(1) << 24) && c < (std::int64_t(1) << 24); }

// kFast: floor divisions by 256 as arithmetic shifts; else by int64 division.
template <bool kFast, class Corner>
void SetUpEdges(const std::array<const Corner*, 3>& v, EdgeSetup& s) {
    auto floorDiv = [](std::int64_t a, std::int64_t b) {
        if constexpr (kFast) return a >> 8;  // b = kOne (floor: the shift is arithmetic)
        std::int64_t q, r;
        FloorDivModInteger(a, b, q, r);
        return q;
    };
    std::int64_t dx[3], dy[3];
    s.exactInDouble = 1;
    for (int k = 0; k < 3; ++k) {
        const Corner& a = *v[std::size_t(k)];
        const Corner& b = *v[std::size_t((k + 1) % 3)];
        if (!InEdgeRange(a.x) || !InEdgeRange(a.y))
            throw std::logic_error("span walker: a snapped coordinate beyond the guard band's 2^28.1 subpixels");
        dx[k] = b.x - a.x, dy[k] = b.y - a.y;
        s.exactInDouble &= InExactRange(a.x) && InExactRange(a.y) ? 1 : 0;
    }
    std::int64_t minY = v[0]->y, maxY = v[0]->y;
    for (const Corner* p : v) {
        minY = std::min(minY, p->y);
        maxY = std::max(maxY, p->y);
    }
    s.area2 = dx[0] * (v[2]->y - v[0]->y) - (v[2]->x - v[0]->x) * dy[0];
    // First row whose sample line y = 256 j + 128 is at or below minY, last at or above maxY.
    s.firstRow = floorDiv(minY - kHalf + kOne - 1, kOne);
    s.endRow = s.area2 == 0 ? s.firstRow : floorDiv(maxY - kHalf, kOne) + 1;
    for (int k = 0; k < 3; ++k) {
        const Corner& a = *v[std::size_t(k)];
        SpanEdge& e = s.edges[k];
        e.dx = std::int32_t(dx[k]);
        e.dy = std::int32_t(dy[k]);
        e.x0 = std::int32_t(a.x);
        e.y0 = std::int32_t(a.y);
        const bool topLeft = IsTopLeftEdge(e.dx, e.dy);
        e.threshold = topLeft ? 0 : 1;
        if (e.dy == 0) {
            // E = dx (ys - y0) >= t with ys = 256 j + 128 and t in {0, 1}: for dx > 0,
            // ys - y0 >= ceil(t / dx) = t; for dx < 0, ys - y0 <= floor(-t / |dx|) = -t.
            if (e.dx > 0) s.firstRow = std::max(s.firstRow, floorDiv(e.y0 - kHalf + e.threshold + kOne - 1, kOne));
            if (e.dx < 0) s.endRow = std::min(s.endRow, floorDiv(e.y0 - kHalf - e.threshold, kOne) + 1);
        }
    }
}

template <class Corner>
void SetUpEdgesBy(const std::array<const Corner*, 3>& v, EdgeSetup& setup, SpanWalker::Division division) {
    if (division == SpanWalker::Division::kInteger)
        SetUpEdges<false>(v, setup);
    else
        SetUpEdges<true>(v, setup);
}

}  // namespace

void SpanWalker::Prepare(const std::array<const ScreenVertex*, 3>& v, EdgeSetup& setup, Division division) {
    SetUpEdgesBy(v, setup, division);
}

void SpanWalker::Prepare(const std::array<const ProjectedVertex*, 3>& v, EdgeSetup& setup, Division division) {
    SetUpEdgesBy(v, setup, division);
}

// Edge e's bound on row `row`. With c = E at x = 0 of the row, dx (ys - y0) + dy x0:
// right edge (dy > 0):  i <= floor((c - 128 dy - t) / (256 dy));
// left edge (dy < 0):   i >= -floor((c + 128 |dy| - t) / (256 |dy|)).
// Either numerator is c - 128 dy - t.
inline SpanWalker::Bound SpanWalker::BoundAt(const SpanEdge& e, int row) {
    const std::int64_t ys = std::int64_t(row) * kOne + kHalf;
    const std::int64_t c = std::int64_t(e.dx) * (ys - e.y0) + std::int64_t(e.dy) * e.x0;
    const std::int64_t num = c - kHalf * e.dy - e.threshold;
    Bound b{0, 0, kOne * (e.dy > 0 ? e.dy : -e.dy), 0, 0};
    FloorDivMod(num, b.den, b.quotient, b.remainder);
    // The row-to-row step: the numerator grows by 256 dx per row (|256 dx| < 2^39).
    FloorDivMod(kOne * e.dx, b.den, b.stepQuotient, b.stepRemainder);
    return b;
}

SpanWalker::SpanWalker(const EdgeSetup& setup, int x0, int x1, int y0, int y1)
    : area2_(setup.area2), xMin_(x0), xMax_(x1 - 1) {
    row_ = int(std::clamp<std::int64_t>(setup.firstRow, y0, y1));
    rowEnd_ = int(std::clamp<std::int64_t>(setup.endRow, y0, y1));
    if (row_ >= rowEnd_) return;
    // The sloped edges of each side (a non-degenerate triangle has one or two on each).
    int right[2], left[2], rights = 0, lefts = 0;
    for (int k = 0; k < 3; ++k) {
        const std::int32_t dy = setup.edges[k].dy;
        if (dy > 0) right[rights++] = k;
        if (dy < 0) left[lefts++] = k;
    }
    if (rights == 0 || lefts == 0) {  // (no area: the row range is empty already)
        rowEnd_ = row_;
        return;
    }
    // A side of two edges k and k + 1 (cyclically) meets at vertex k + 1. Right edges run down:
    // the first in the cycle is the upper; left edges run up: the second is.
    auto split = [&](const int(&edges)[2], bool goingDown, Bound& active) {
        int first = edges[0], second = edges[1];
        if ((first + 1) % 3 != second) std::swap(first, second);  // edges 2 and 0
        const SpanEdge& upper = setup.edges[goingDown ? first : second];
        const SpanEdge& lower = setup.edges[goingDown ? second : first];
        const SpanEdge& meeting = setup.edges[second];  // starts at the shared vertex
        // The first row whose sample line is at or below the shared vertex.
        const int switchRow = int((std::int64_t(meeting.y0) - kHalf + kOne - 1) >> 8);
        if (switchRow <= row_) {
            active = BoundAt(lower, row_);
        } else {
            active = BoundAt(upper, row_);
            if (switchRow < rowEnd_) switchRow_ = switchRow, lower_ = lower, lowerIsRight_ = goingDown;
        }
    };
    if (rights == 2)
        split(right, true, right_);
    else
        right_ = BoundAt(setup.edges[right[0]], row_);
    if (lefts == 2)
        split(left, false, left_);
    else
        left_ = BoundAt(setup.edges[left[0]], row_);
}

void SpanWalker::SwitchToLowerEdge() { (lowerIsRight_ ? right_ : left_) = BoundAt(lower_, row_); }

std::int64_t SpanWalker::EdgeAt(const EdgeSetup& setup, int k, int x, int y) {
    const SpanEdge& e = setup.edges[k];
    return std::int64_t(e.dx) * (std::int64_t(y) * kOne + kHalf - e.y0) -
           std::int64_t(e.dy) * (std::int64_t(x) * kOne + kHalf - e.x0);
}

}  // namespace slr::simd
