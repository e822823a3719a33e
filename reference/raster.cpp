// SPDX-License-Identifier: MIT
// Exact per-row coverage by integer edge functions.
#include "reference/raster.h"

#include <algorithm>
#include <limits>

#include "core/fill_rule.h"

namespace slr::ref {
TriangleCoverage SetupCoverage(const ScreenTriangle& tri, int height) {
    TriangleCoverage cov;
    std::int64_t minY = tri.v[0].y, maxY = tri.v[0].y;
    for (int k = 0; k < 3; ++k) {
        const ScreenVertex& a = tri.v[k];
        const ScreenVertex& b = tri.v[(k + 1) % 3];
        Edge& e = cov.edges[k];
        e.x0 = a.x;
        e.y0 = a.y;
        e.dx = b.x - a.x;
        e.dy = b.y - a.y;
        e.topLeft = IsTopLeftEdge(e.dx, e.dy);
        minY = std::min(minY, a.y);
        maxY = std::max(maxY, a.y);
    }
    // Rows j with minY <= 256 j + 128 <= maxY.
    const RowRange rows = SampleRows(minY, maxY, height);
    cov.rowBegin = rows.begin, cov.rowEnd = rows.end;
    return cov;
}

bool SampleCovered(const TriangleCoverage& cov, int i, int j) {
    const std::int64_t x = SampleCoordinate(i), y = SampleCoordinate(j);
    for (const Edge& e : cov.edges)
        if (e.Evaluate(x, y) < e.Threshold()) return false;
    return true;
}

Span CoveredSpan(const TriangleCoverage& cov, int j, int width) {
    const std::int64_t ys = SampleCoordinate(j);
    const std::int64_t half = kSubpixelScale / 2;
    std::int64_t lo = 0, hi = std::int64_t{width} - 1;  // inclusive pixel bounds
    for (const Edge& e : cov.edges) {
        // Along the row, E(x) = c - dy * x with x = 256 i + 128.
        const std::int64_t c = e.dx * (ys - e.y0) + e.dy * e.x0;
        const std::int64_t t = e.Threshold();
        if (e.dy == 0) {
            if (c < t) return {};
        } else if (e.dy < 0) {  // E grows with x: a lower bound on i
            const std::int64_t a = -e.dy;
            lo = std::max(lo, CeilDiv(t - c - half * a, kSubpixelScale * a));
        } else {  // E falls with x: an upper bound on i
            hi = std::min(hi, FloorDiv(c - half * e.dy - t, kSubpixelScale * e.dy));
        }
    }
    if (lo > hi) return {};
    return {static_cast<int>(lo), static_cast<int>(hi + 1)};
}

}  // namespace slr::ref
