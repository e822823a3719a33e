// SPDX-License-Identifier: MIT
// Incremental exact edge stepping.
#include "simd/span_walker.h"

#include <algorithm>

namespace slr::simd {
namespace {

constexpr std::int64_t kOne = 256, kHalf = 128;  // one pixel and half a pixel in Fixed.8

// floor(a / b) for b > 0, as quotient and a remainder in [0, b).
void FloorDivMod(std::int64_t a, std::int64_t b, std::int64_t& q, std::int64_t& r) {
    q = a / b;
    r = a % b;
    if (r < 0) {
        r += b;
        --q;
    }
}

}  // namespace

SpanWalker::SpanWalker(const std::array<const ScreenVertex*, 3>& v, int x0, int x1, int y0, int y1,
                       bool invertedTieBreak)
    : xMin_(x0), xMax_(x1 - 1) {
    std::int64_t minY = v[0]->y, maxY = v[0]->y;
    for (const ScreenVertex* p : v) {
        minY = std::min(minY, p->y);
        maxY = std::max(maxY, p->y);
    }
    area2_ = (v[1]->x - v[0]->x) * (v[2]->y - v[0]->y) - (v[2]->x - v[0]->x) * (v[1]->y - v[0]->y);
    // First row whose sample line y = 256 j + 128 is at or below minY, last at or above maxY.
    std::int64_t first, rem;
    FloorDivMod(minY - kHalf + kOne - 1, kOne, first, rem);
    std::int64_t last;
    FloorDivMod(maxY - kHalf, kOne, last, rem);
    row_ = int(std::clamp<std::int64_t>(first, y0, y1));
    rowEnd_ = int(std::clamp<std::int64_t>(last + 1, y0, y1));

    const std::int64_t ys = std::int64_t(row_) * kOne + kHalf;
    for (int k = 0; k < 3; ++k) {
        const ScreenVertex& a = *v[k];
        const ScreenVertex& b = *v[(k + 1) % 3];
        Edge& e = edges_[k];
        e.dx = b.x - a.x;
        e.dy = b.y - a.y;
        e.x0 = a.x;
        e.y0 = a.y;
        const bool topLeft = (e.dy == 0 && e.dx > 0) || e.dy < 0;
        e.threshold = topLeft != invertedTieBreak ? 0 : 1;
        e.c = e.dx * (ys - e.y0) + e.dy * e.x0;
        if (e.dy == 0) continue;
        // Right edge (dy > 0):  i <= floor((c - 128 dy - t) / (256 dy)).
        // Left edge (dy < 0):   i >= -floor((c + 128 |dy| - t) / (256 |dy|)).
        // Either way the numerator grows by 256 dx per row.
        const std::int64_t ady = e.dy > 0 ? e.dy : -e.dy;
        const std::int64_t num = e.dy > 0 ? e.c - kHalf * e.dy - e.threshold : e.c + kHalf * ady - e.threshold;
        e.den = kOne * ady;
        FloorDivMod(num, e.den, e.quotient, e.remainder);
        FloorDivMod(kOne * e.dx, e.den, e.stepQuotient, e.stepRemainder);
    }
}

void SpanWalker::StepRow() {
    ++row_;
    for (Edge& e : edges_) {
        e.c += kOne * e.dx;
        if (e.dy == 0) continue;
        e.quotient += e.stepQuotient;
        e.remainder += e.stepRemainder;
        if (e.remainder >= e.den) {
            e.remainder -= e.den;
            ++e.quotient;
        }
    }
}

bool SpanWalker::Next(Span& span) {
    for (; row_ < rowEnd_; StepRow()) {
        std::int64_t lo = xMin_, hi = xMax_;
        bool empty = false;
        for (const Edge& e : edges_) {
            if (e.dy == 0) empty |= e.c < e.threshold;  // constant along the row
            else if (e.dy > 0) hi = std::min(hi, e.quotient);
            else lo = std::max(lo, -e.quotient);
        }
        if (empty || lo > hi) continue;
        span.y = row_;
        span.x0 = int(lo);
        span.x1 = int(hi + 1);
        const std::int64_t xs = lo * kOne + kHalf;
        for (int k = 0; k < 3; ++k) span.edgeAtX0[k] = edges_[k].c - edges_[k].dy * xs;
        StepRow();
        return true;
    }
    return false;
}

}  // namespace slr::simd
