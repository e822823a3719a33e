// SPDX-License-Identifier: MIT
// Triangle set-up: per screen triangle, the kernel's constants and the edge walk; its spans in a tile.
#include <algorithm>

#include "simd/renderer_state.h"

namespace slr::simd {

namespace {

template <class Corner>
void WalkOfCorners(const std::array<const Corner*, 3>& v, bool snappedInterpolation, TriangleWalk& w,
                   SpanWalker::Division division) {
    SpanWalker::Prepare(v, w.edges, division);
    std::array<std::array<double, 2>, 3> p;
    for (int k = 0; k < 3; ++k) p[std::size_t(k)] = InterpolationPoint(*v[std::size_t(k)], snappedInterpolation);
    w.p0x = p[0][0];
    w.p0y = p[0][1];
    w.ex1 = p[1][0] - p[0][0], w.ey1 = p[1][1] - p[0][1];
    w.ex2 = p[2][0] - p[0][0], w.ey2 = p[2][1] - p[0][1];
    w.invArea = 1.0 / (w.ex1 * w.ey2 - w.ex2 * w.ey1);
    w.db1 = float(w.ey2 * w.invArea);
    w.db2 = float(-w.ey1 * w.invArea);
}

// The set-up after the walk, from each corner's slot values in double (values[k][s]: z, q and
// the varyings this shading reads, premultiplied by q in perspective interpolation); the
// kernel gets a0 and the differences in float. The other slots keep the 0 they were created
// with.
void StoreConstants(const RendererState& state, const double (&values)[3][kNumSlots], std::uint32_t source,
                    bool backFacing, std::uint32_t t, TriangleConstants& tc, PolygonPiece* piece) {
    const auto& world = state.world.triangles[source];
    tc.id = t;
    tc.material = world.material;
    tc.receiver = world.receiver;
    // Two-sided "facing": a back face is lit on its back (its vertex normals are negated already).
    const double side = backFacing && FlipsBackFaces(state.scene.render) ? -1.0 : 1.0;
    for (int k = 0; k < 3; ++k) tc.faceNormal[k] = float(side * world.faceNormal[k]);
    auto store = [&](int s) {
        tc.a0[s] = float(values[0][s]);
        tc.d1[s] = float(values[1][s] - values[0][s]);
        tc.d2[s] = float(values[2][s] - values[0][s]);
    };
    store(kSlotZ);
    store(kSlotQ);
    const int first = FirstSetUpSlot(state.params), end = EndSetUpSlot(state.params);
    for (int s = first; s < end; ++s) store(s);
    if (piece) {
        *piece = PolygonPiece{};
        if (ScannedPolygonOf(state.world, state.polygons, source)) {
            piece->polygon = world.polygon;
            piece->z0 = values[0][kSlotZ];
            piece->dz1 = values[1][kSlotZ] - values[0][kSlotZ];
            piece->dz2 = values[2][kSlotZ] - values[0][kSlotZ];
        }
    }
}

}  // namespace

void SetUpTriangle(const RendererState& state, const std::array<const ScreenVertex*, 3>& v, std::uint32_t source,
                   bool backFacing, bool snappedInterpolation, std::uint32_t t, bool perspective, TriangleConstants& tc,
                   TriangleWalk& walk, PolygonPiece* piece, SpanWalker::Division division) {
    WalkOfCorners(v, snappedInterpolation, walk, division);
    const int first = FirstSetUpSlot(state.params), end = EndSetUpSlot(state.params);
    double values[3][kNumSlots];
    for (int k = 0; k < 3; ++k) {
        const ScreenVertex& sv = *v[std::size_t(k)];
        const double weight = perspective ? sv.q : 1.0;
        values[k][kSlotZ] = sv.zWin;
        values[k][kSlotQ] = sv.q;
        for (int s = first; s < end; ++s) values[k][s] = sv.varyings[std::size_t(s - kSlotFirstVarying)] * weight;
    }
    StoreConstants(state, values, source, backFacing, t, tc, piece);
}

void SetUpProjectedTriangle(const RendererState& state, const VertexColours& colours,
                            const std::array<std::uint32_t, 3>& corners, bool backFacing, std::uint32_t source,
                            bool snappedInterpolation, std::uint32_t t, bool perspective, TriangleConstants& tc,
                            TriangleWalk& walk, PolygonPiece* piece) {
    const ProjectedVertex* projected = state.projected.vertices.data();
    const std::array<const ProjectedVertex*, 3> v{&projected[corners[0]], &projected[corners[1]],
                                                  &projected[corners[2]]};
    WalkOfCorners(v, snappedInterpolation, walk, SpanWalker::Division::kShifts);
    // The varyings the shared stage's ScreenVertex would carry (the world vertex's position,
    // normal and the side's colour), those this shading reads, in SetUpTriangle's arithmetic.
    const int first = FirstSetUpSlot(state.params), end = EndSetUpSlot(state.params);
    const std::vector<Vec3>* colour = backFacing && colours.back ? colours.back : colours.front;
    auto reads = [&](int slot) { return first <= slot && slot < end; };
    double values[3][kNumSlots];
    for (int k = 0; k < 3; ++k) {
        const ProjectedVertex& p = *v[std::size_t(k)];
        const std::uint32_t i = corners[std::size_t(k)];
        const double weight = perspective ? p.q : 1.0;
        const double normalWeight = backFacing && FlipsBackFaces(state.scene.render) ? -weight : weight;
        values[k][kSlotZ] = p.zWin;
        values[k][kSlotQ] = p.q;
        if (reads(kSlotPosition))
            for (int c = 0; c < 3; ++c) values[k][kSlotPosition + c] = state.world.positions[i][c] * weight;
        if (reads(kSlotNormal))
            for (int c = 0; c < 3; ++c) values[k][kSlotNormal + c] = state.world.normals[i][c] * normalWeight;
        if (reads(kSlotColour))
            for (int c = 0; c < 3; ++c) values[k][kSlotColour + c] = (colour ? (*colour)[i][c] : 0.0) * weight;
    }
    StoreConstants(state, values, source, backFacing, t, tc, piece);
}

namespace {

// Light l's term at corner k is colour(l, k), times weight[k]: its a0 and differences made in
// double and rounded once, as StoreConstants does a slot's.
template <class Colour>
void StoreLightColours(std::size_t lights, const double (&weight)[3], const Colour& colour, float* out) {
    for (std::size_t l = 0; l < lights; ++l) {
        const Vec3 c0 = colour(l, 0) * weight[0], c1 = colour(l, 1) * weight[1], c2 = colour(l, 2) * weight[2];
        float* o = out + kLightColourFloats * l;
        for (int c = 0; c < 3; ++c) {
            o[c] = float(c0[c]);
            o[3 + c] = float(c1[c] - c0[c]);
            o[6 + c] = float(c2[c] - c0[c]);
        }
    }
}

}  // namespace

void SetUpProjectedLightColours(const RendererState& state, const std::array<std::uint32_t, 3>& corners,
                                bool backFacing, bool perspective, float* out) {
    const bool back = backFacing && state.scene.render.twoSided;
    const auto& terms = back ? state.lightBack : state.lightFront;
    double weight[3];
    for (int k = 0; k < 3; ++k) weight[k] = perspective ? state.projected.vertices[corners[std::size_t(k)]].q : 1.0;
    StoreLightColours(
        terms.size(), weight, [&](std::size_t l, int k) { return terms[l][corners[std::size_t(k)]]; }, out);
}

void SetUpClippedLightColours(const RendererState& state, const FrontEnd::PartialGeometry& part, std::uint32_t clipped,
                              bool perspective, float* out) {
    double weight[3];
    const auto& main = part.clipped.triangles[clipped].v;
    for (int k = 0; k < 3; ++k) weight[k] = perspective ? part.clipped.vertices[main[std::size_t(k)]].q : 1.0;
    StoreLightColours(
        part.lightClipped.size(), weight,
        [&](std::size_t l, int k) {
            const ScreenGeometry& g = part.lightClipped[l];
            const ScreenVertex& v = g.vertices[g.triangles[clipped].v[std::size_t(k)]];
            return Vec3(v.varyings[kVaryingColour], v.varyings[kVaryingColour + 1], v.varyings[kVaryingColour + 2]);
        },
        out);
    (void)state;
}

void ScanPolygons(RendererState& state, const VertexColours& colours) {
    PolygonStats& stats = state.stats.polygons;
    ProjectPolygons(state.camera, state.world, state.scene.render.cull, colours, state.polygons, &stats);
    state.anyScanned = stats.scanned > 0;
    state.polygonRows.resize(state.polygons.size());
    const bool perspective = state.params.perspectiveInterpolation && state.camera.perspective;
    // The slots the polygon gives (1/w and the varyings this shading reads), in this order.
    const int first = FirstSetUpSlot(state.params), end = EndSetUpSlot(state.params);
    state.numPolygonSlots = 0;
    state.polygonSlots[std::size_t(state.numPolygonSlots++)] = kSlotQ;
    for (int s = first; s < end; ++s) state.polygonSlots[std::size_t(state.numPolygonSlots++)] = s;
    const std::size_t count = std::size_t(state.numPolygonSlots);
    for (std::size_t p = 0; p < state.polygons.size(); ++p) {
        const ScreenPolygon& polygon = state.polygons[p];
        if (polygon.fate != ScreenPolygon::Fate::kScanned) continue;
        // The slots' vertex values as SetUpTriangle makes them (in the same arithmetic).
        double values[kMaxPolygonVertices * kNumSlots];
        for (std::size_t v = 0; v < polygon.v.size(); ++v) {
            const ScreenVertex& sv = polygon.v[v];
            const double weight = perspective ? sv.q : 1.0;
            double* out = &values[v * count];
            out[0] = sv.q;
            for (int s = first; s < end; ++s)
                out[std::size_t(1 + s - first)] = sv.varyings[std::size_t(s - kSlotFirstVarying)] * weight;
        }
        state.polygonRows[p].Walk(polygon, values, state.numPolygonSlots, state.scene.height);
    }
    // Gouraud with shadows: each light's term scanned like the colour (its own rows).
    const std::size_t lights = GouraudLightTerms(state.params) ? state.lightFront.size() : 0;
    state.lightPolygons.resize(lights);
    state.lightPolygonRows.resize(lights);
    for (std::size_t l = 0; l < lights; ++l) {
        ProjectPolygons(state.camera, state.world, state.scene.render.cull, LightColours(state, l),
                        state.lightPolygons[l]);
        state.lightPolygonRows[l].resize(state.polygons.size());
        for (std::size_t p = 0; p < state.polygons.size(); ++p) {
            if (state.polygons[p].fate != ScreenPolygon::Fate::kScanned) continue;
            const ScreenPolygon& polygon = state.lightPolygons[l][p];
            double values[kMaxPolygonVertices * 3];
            for (std::size_t v = 0; v < polygon.v.size(); ++v) {
                const ScreenVertex& sv = polygon.v[v];
                const double weight = perspective ? sv.q : 1.0;
                for (int c = 0; c < 3; ++c)
                    values[3 * v + std::size_t(c)] = sv.varyings[std::size_t(kVaryingColour + c)] * weight;
            }
            state.lightPolygonRows[l][p].Walk(polygon, values, 3, state.scene.height);
        }
    }
}

bool PolygonSpanConstants(const RendererState& state, std::uint32_t t, int x0, int y0, SpanInput& span,
                          TriangleConstants& out, float* lightScratch) {
    const PolygonPiece& piece = state.setUp.pieces[t];
    const PolygonRows& rows = state.polygonRows[std::size_t(piece.polygon)];
    const int frameX = span.x0 + x0, frameY = span.y + y0;
    // The fan triangle's rows lie within the polygon's, as long as the front end's vertices are
    // the shared stage's (the front-end oracle's check); where they are not, the span keeps the
    // triangle's interpolation rather than reading beyond the rows.
    if (frameY < rows.RowBegin() || frameY >= rows.RowEnd()) return false;
    double start[PolygonRows::kMaxCount], step[PolygonRows::kMaxCount];
    rows.Span(frameY, frameX, start, step);
    for (int k = 0; k < state.numPolygonSlots; ++k) {
        const int s = state.polygonSlots[std::size_t(k)];
        out.a0[s] = float(start[k]);
        out.d1[s] = float(step[k]);
        out.d2[s] = 0;
    }
    if (lightScratch && !state.lightPolygonRows.empty()) {
        for (std::size_t l = 0; l < state.lightPolygonRows.size(); ++l) {
            state.lightPolygonRows[l][std::size_t(piece.polygon)].Span(frameY, frameX, start, step);
            float* o = lightScratch + kLightColourFloats * l;
            for (int c = 0; c < 3; ++c) o[c] = float(start[c]), o[3 + c] = float(step[c]), o[6 + c] = 0;
        }
        out.lightColours = lightScratch;
    }
    // Depth: the fan triangle's own plane at the span's first sample, and its step per pixel.
    const TriangleWalk& w = state.setUp.triangles[t].walk;
    const double dx = frameX + 0.5 - w.p0x, dy = frameY + 0.5 - w.p0y;
    const double b1 = (dx * w.ey2 - dy * w.ex2) * w.invArea, b2 = (w.ex1 * dy - w.ey1 * dx) * w.invArea;
    out.a0[kSlotZ] = float(piece.z0 + b1 * piece.dz1 + b2 * piece.dz2);
    out.d1[kSlotZ] = float((w.ey2 * piece.dz1 - w.ey1 * piece.dz2) * w.invArea);
    out.d2[kSlotZ] = 0;
    span.b1 = 0, span.b2 = 0, span.db1 = 1, span.db2 = 0;
    return true;
}

void PrepareWalk(const std::array<const ScreenVertex*, 3>& v, bool snappedInterpolation, TriangleWalk& w,
                 SpanWalker::Division division) {
    WalkOfCorners(v, snappedInterpolation, w, division);
}

TriangleWalk PrepareWalk(const ScreenGeometry& g, std::uint32_t t) {
    const ScreenGeometry::Triangle& tri = g.triangles[t];
    TriangleWalk w;
    PrepareWalk({&g.vertices[tri.v[0]], &g.vertices[tri.v[1]], &g.vertices[tri.v[2]]}, tri.snappedInterpolation, w,
                SpanWalker::Division::kShifts);
    return w;
}

// Triangles with fewer rows in the tile are walked by the integer steps where the kernel stores
// spans one by one: their few rows would leave most of a batch's lanes idle (docs/performance.md,
// 2026-12-21).
constexpr int kMinKernelRows = 4;

int TileSpans(const RendererState& state, const TriangleWalk& w, int x0, int x1, int y0, int y1, TileScratch& s) {
    int n = 0;
    const int rowBegin = int(std::clamp<std::int64_t>(w.edges.firstRow, y0, y1));
    const int rowEnd = int(std::clamp<std::int64_t>(w.edges.endRow, y0, y1));
    // The target's TileSpansKernel (a row per lane): the same spans as the walker's below; -1
    // where it leaves a triangle of few rows to the walker.
    n = w.edges.exactInDouble
            ? state.tileSpans({&w, rowBegin, rowEnd, x0, x1 - 1, x0, y0, s.spans.data(), kMinKernelRows})
            : -1;
    if (n < 0) {
        n = 0;
        // Coordinates beyond the kernel's exact range (near the guard band), or few rows: the
        // walker's integer steps.
        SpanWalker walker(w.edges, x0, x1, y0, y1);
        SpanWalker::Span span;
        while (walker.Next(span)) {
            // Barycentrics of vertices 1 and 2 over the interpolation positions (vertex_stage.h),
            // in double at each span start; their per-pixel steps rounded once.
            const double dx = span.x0 + 0.5 - w.p0x, dy = span.y + 0.5 - w.p0y;
            const float b1 = float((dx * w.ey2 - dy * w.ex2) * w.invArea);
            const float b2 = float((w.ex1 * dy - w.ey1 * dx) * w.invArea);
            s.spans[std::size_t(n++)] = {span.y - y0, span.x0 - x0, span.x1 - x0, b1, b2, w.db1, w.db2};
        }
    }
    return n;
}

}  // namespace slr::simd
