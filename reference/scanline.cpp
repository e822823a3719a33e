// SPDX-License-Identifier: MIT
// Edge walking and span setup.
#include "reference/scanline.h"

#include <algorithm>
#include <cmath>

namespace slr::ref {
namespace {

double Pixels(std::int64_t fixed) { return double(fixed) / double(kSubpixelScale); }

}  // namespace

std::array<double, kNumInterpolants> VertexInterpolants(const ScreenVertex& v, Interpolation interpolation) {
    std::array<double, kNumInterpolants> values{};
    const double weight = interpolation == Interpolation::kPerspective ? v.q : 1.0;
    values[kInterpZWin] = v.zWin;
    values[kInterpQ] = v.q;
    for (int k = 0; k < kNumVaryings; ++k) values[kInterpVaryings + k] = v.varyings[k] * weight;
    values[kInterpDepthQ] = v.viewDepth * v.q;  // view depth is always perspective-correct
    return values;
}

ScanlineWalker::ScanlineWalker(const ScreenTriangle& tri, Interpolation interpolation, int width, int height)
    : coverage_(SetupCoverage(tri, height)), width_(width), row_(coverage_.rowBegin) {
    for (int k = 0; k < 3; ++k) vertexValues_[k] = VertexInterpolants(tri.v[k], interpolation);

    // The plane of each interpolant over the vertices' interpolation positions (vertex_stage.h).
    std::array<std::array<double, 2>, 3> p;
    for (int k = 0; k < 3; ++k) p[k] = InterpolationPoint(tri.v[k], tri.snappedInterpolation);
    origin_ = p[0];
    const double dX1 = p[1][0] - p[0][0], dY1 = p[1][1] - p[0][1];
    const double dX2 = p[2][0] - p[0][0], dY2 = p[2][1] - p[0][1];
    const double area2 = dX1 * dY2 - dX2 * dY1;  // > 0: same orientation as the snapped triangle
    for (int k = 0; k < kNumInterpolants; ++k) {
        const double d1 = vertexValues_[1][k] - vertexValues_[0][k];
        const double d2 = vertexValues_[2][k] - vertexValues_[0][k];
        dx_[k] = (d1 * dY2 - d2 * dY1) / area2;
        dy_[k] = (d2 * dX1 - d1 * dX2) / area2;
    }

    // Left edges of the snapped triangle go upwards (dy < 0); together they span every row.
    // Each is walked incrementally: its crossing x_a with the row's sample line moves by
    // dx/dy per row, and the interpolants at the crossing by dI/dy + (dx/dy) dI/dx.
    for (int k = 0; k < 3; ++k) {
        const ScreenVertex& bottom = tri.v[k];
        const ScreenVertex& top = tri.v[(k + 1) % 3];
        if (top.y >= bottom.y) continue;
        EdgeWalker& e = left_[numLeft_++];
        const double xb = Pixels(bottom.x), yb = Pixels(bottom.y);
        const double xt = Pixels(top.x), yt = Pixels(top.y);
        // Rows whose sample line y = j + 1/2 lies within [yt, yb], clamped to the triangle's.
        e.firstRow = std::max(coverage_.rowBegin, int(std::ceil(yt - 0.5)));
        e.lastRow = std::min(coverage_.rowEnd - 1, int(std::floor(yb - 0.5)));
        e.dxPerRow = (xt - xb) / (yt - yb);
        for (int i = 0; i < kNumInterpolants; ++i) e.dValuePerRow[i] = dy_[i] + e.dxPerRow * dx_[i];
        // The first row is evaluated directly; later rows are stepped by Advance.
        e.row = e.firstRow;
        e.x = xb + (e.firstRow + 0.5 - yb) * e.dxPerRow;
        for (int i = 0; i < kNumInterpolants; ++i)
            e.value[i] = vertexValues_[0][i] + dx_[i] * (e.x - origin_[0]) + dy_[i] * (e.firstRow + 0.5 - origin_[1]);
    }
}

void ScanlineWalker::Advance(EdgeWalker& e, int row) {
    for (; e.row < row; ++e.row) {  // the textbook's incremental step along the edge
        e.x += e.dxPerRow;
        for (int i = 0; i < kNumInterpolants; ++i) e.value[i] += e.dValuePerRow[i];
    }
}

bool ScanlineWalker::Next(ScanSpan& span) {
    while (row_ < coverage_.rowEnd) {
        const int j = row_++;
        const Span s = CoveredSpan(coverage_, j, width_);
        if (s.Empty()) continue;
        EdgeWalker* edge = nullptr;
        for (int k = 0; k < numLeft_ && !edge; ++k)
            if (left_[k].firstRow <= j && j <= left_[k].lastRow) edge = &left_[k];
        if (!edge) continue;  // unreachable for a non-degenerate triangle
        Advance(*edge, j);
        span.y = j;
        span.x0 = s.begin;
        span.x1 = s.end;
        for (int k = 0; k < kNumInterpolants; ++k) {
            span.start[k] = edge->value[k] + (s.begin + 0.5 - edge->x) * dx_[k];
            span.step[k] = dx_[k];
        }
        return true;
    }
    return false;
}

double ScanlineWalker::DirectValue(int k, int i, int j) const {
    return vertexValues_[0][k] + dx_[k] * (i + 0.5 - origin_[0]) + dy_[k] * (j + 0.5 - origin_[1]);
}

}  // namespace slr::ref
