// SPDX-License-Identifier: MIT
#include "harness/fuzz/planted_faults.h"

#include <cmath>
#include <utility>

#include "harness/errors.h"
#include "simd/renderer_state.h"

namespace slr {
namespace planted {
namespace {

// floor(a / 256), as the walker's set-up divides (an arithmetic shift).
std::int64_t FloorBy256(std::int64_t a) { return a >> 8; }

}  // namespace

int InvertedTieBreakSpans(const simd::RendererState& state, const simd::TriangleWalk& walk, int x0, int x1, int y0,
                          int y1, simd::TileScratch& scratch) {
    // The walk as SpanWalker::Prepare makes it with each edge's threshold the other way: the
    // thresholds, and the rows that horizontal edges bound with them.
    simd::TriangleWalk w = walk;
    simd::EdgeSetup& s = w.edges;
    std::int64_t minY = s.edges[0].y0, maxY = s.edges[0].y0;
    for (const simd::SpanEdge& e : s.edges)
        minY = std::min<std::int64_t>(minY, e.y0), maxY = std::max<std::int64_t>(maxY, e.y0);
    s.firstRow = FloorBy256(minY - 128 + 255);
    s.endRow = s.area2 == 0 ? s.firstRow : FloorBy256(maxY - 128) + 1;
    for (simd::SpanEdge& e : s.edges) {
        e.threshold = 1 - e.threshold;
        if (e.dy == 0 && e.dx > 0) s.firstRow = std::max(s.firstRow, FloorBy256(e.y0 - 128 + e.threshold + 255));
        if (e.dy == 0 && e.dx < 0) s.endRow = std::min(s.endRow, FloorBy256(e.y0 - 128 - e.threshold) + 1);
    }
    return simd::TileSpans(state, w, x0, x1, y0, y1, scratch);
}

int TileSpanEndSpans(const simd::RendererState& state, const simd::TriangleWalk& walk, int x0, int x1, int y0, int y1,
                     simd::TileScratch& scratch) {
    const int n = simd::TileSpans(state, walk, x0, x1, y0, y1, scratch);
    int kept = 0;
    for (int k = 0; k < n; ++k) {
        simd::SpanInput span = scratch.spans[std::size_t(k)];
        if (span.x1 == x1 - x0 && x1 < state.scene.width) --span.x1;
        if (span.x1 > span.x0) scratch.spans[std::size_t(kept++)] = span;
    }
    return kept;
}

bool PolygonHalfPixelSpan(const simd::RendererState& state, std::uint32_t t, int x0, int y0, simd::SpanInput& span,
                          simd::TriangleConstants& out, float* lightScratch) {
    if (!simd::PolygonSpanConstants(state, t, x0, y0, span, out, lightScratch)) return false;
    for (int k = 0; k < state.numPolygonSlots; ++k) {
        const int s = state.polygonSlots[std::size_t(k)];
        out.a0[s] -= 0.5f * out.d1[s];
    }
    return true;
}

// The vertex stage as every target projects it (bit for bit alike: the front-end oracle's rule),
// by the scalar target's kernel.
void Project(const simd::VertexProjectionInput& in) { simd::GetVertexProjectionFunction(simd::Target::kScalar)(in); }

void TruncatingProjection(const simd::VertexProjectionInput& in) {
    Project(in);
    for (int i = 0; i < in.count; ++i) {
        simd::ProjectedVertex& v = in.out[i];
        if (v.needsClipping) continue;
        v.x = std::int64_t(std::trunc(v.sx * double(simd::kVertexProjectionSubpixels)));
        v.y = std::int64_t(std::trunc(v.sy * double(simd::kVertexProjectionSubpixels)));
    }
}

void LaneSwappedProjection(const simd::VertexProjectionInput& in) {
    Project(in);
    for (int i = 0; i + 1 < in.count; i += 2) {
        std::swap(in.out[i].x, in.out[i + 1].x);
        std::swap(in.out[i].y, in.out[i + 1].y);
    }
}

}  // namespace planted

simd::Renderer::Stages PlantedFault(const std::string& name) {
    simd::Renderer::Stages stages;
    if (name.empty()) return stages;
    if (name == "tie-break")
        stages.triangleSpans = planted::InvertedTieBreakSpans;
    else if (name == "tile-span-end")
        stages.triangleSpans = stages.shadowSpans = planted::TileSpanEndSpans;
    else if (name == "polygon-half-pixel")
        stages.polygonSpan = planted::PolygonHalfPixelSpan;
    else if (name == "snap-truncate")
        stages.vertexProjection = planted::TruncatingProjection;
    else if (name == "snap-lane-swap")
        stages.vertexProjection = planted::LaneSwappedProjection;
    else
        throw InputError("--plant-fault: '" + name + "' is not one of " + std::string(kPlantedFaults));
    return stages;
}

}  // namespace slr
