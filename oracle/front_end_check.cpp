// SPDX-License-Identifier: MIT
#include "oracle/front_end_check.h"

#include <array>
#include <cstring>
#include <sstream>
#include <utility>

#include "simd/renderer_state.h"

namespace slr::simd {

namespace {

std::string Bits(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}

// The first field in which two screen vertices differ, bit for bit; empty if none.
// varyings: the range the frame's shading reads (the front end fills those only).
std::string VertexDifference(const ScreenVertex& a, const ScreenVertex& b,
                             std::pair<std::size_t, std::size_t> varyings) {
    auto differ = [](double p, double q) { return std::memcmp(&p, &q, sizeof p) != 0; };
    if (a.x != b.x || a.y != b.y)
        return "snapped position (" + std::to_string(a.x) + ", " + std::to_string(a.y) + ") vs (" +
               std::to_string(b.x) + ", " + std::to_string(b.y) + ")";
    const std::pair<const char*, std::pair<double, double>> fields[] = {{"sx", {a.sx, b.sx}},
                                                                        {"sy", {a.sy, b.sy}},
                                                                        {"window depth", {a.zWin, b.zWin}},
                                                                        {"1/w", {a.q, b.q}},
                                                                        {"view depth", {a.viewDepth, b.viewDepth}}};
    for (const auto& [name, values] : fields)
        if (differ(values.first, values.second))
            return std::string(name) + " " + Bits(values.first) + " vs " + Bits(values.second);
    for (std::size_t k = varyings.first; k < varyings.second; ++k)
        if (differ(a.varyings[k], b.varyings[k]))
            return "varying " + std::to_string(k) + " " + Bits(a.varyings[k]) + " vs " + Bits(b.varyings[k]);
    return {};
}

}  // namespace

std::string CompareFrontEndWithScalar(const Renderer& renderer, std::size_t* triangles) {
    const RendererState& state = renderer.State();
    const VertexColours colours = FrameColours(state);
    VertexStageStats counts;
    const ScreenGeometry scalar =
        RunVertexStageIndexed(state.camera, state.world, state.scene.render.cull, colours, &counts);
    if (triangles) *triangles = scalar.size();
    if (scalar.size() != state.stats.screenTriangles)
        return "the vectorised front end kept " + std::to_string(state.stats.screenTriangles) +
               " triangles, the shared scalar stage " + std::to_string(scalar.size());
    // The dropped triangles' counts (its threads' counts summed).
    const VertexStageStats& vectorised = state.stats.vertex;
    const std::array<std::pair<const char*, std::array<std::size_t, 2>>, 5> pairs{{
        {"culled", {vectorised.culledBack, counts.culledBack}},
        {"near-clipped", {vectorised.clippedNear, counts.clippedNear}},
        {"guard-clipped", {vectorised.clippedGuard, counts.clippedGuard}},
        {"degenerate", {vectorised.degenerate, counts.degenerate}},
        {"off-screen or beyond-far", {vectorised.outside, counts.outside}},
    }};
    for (const auto& [what, n] : pairs)
        if (n[0] != n[1])
            return std::string("the vectorised front end counted ") + std::to_string(n[0]) + " " + what +
                   " triangles, the shared scalar stage " + std::to_string(n[1]);
    const bool perspective = state.params.perspectiveInterpolation && state.camera.perspective;
    const std::pair<std::size_t, std::size_t> varyings = {std::size_t(FirstSetUpSlot(state.params) - kSlotFirstVarying),
                                                          std::size_t(EndSetUpSlot(state.params) - kSlotFirstVarying)};
    Corners scratch;
    for (const FrontEndChunk& chunk : state.frontEnd.chunks) {
        const FrontEnd::PartialGeometry& part = state.frontEnd.partialGeometry[chunk.madeBy];
        for (std::size_t k = chunk.localBegin, t = chunk.first; k < chunk.localEnd; ++k, ++t) {
            const KeptTriangle& kept = part.kept[k];
            const ScreenTriangle expected = scalar.Get(t);
            const std::string where =
                "screen triangle " + std::to_string(t) + " (world triangle " + std::to_string(expected.source) + ")";
            if (kept.source != expected.source || kept.backFacing != expected.backFacing ||
                kept.snappedInterpolation != expected.snappedInterpolation)
                return where + ": the vectorised front end made world triangle " + std::to_string(kept.source) +
                       (kept.backFacing ? ", back" : ", front") +
                       (kept.snappedInterpolation ? ", snapped interpolation" : "") + "; the scalar stage " +
                       (expected.backFacing ? "back" : "front") +
                       (expected.snappedInterpolation ? ", snapped interpolation" : "");
            const std::array<const ScreenVertex*, 3> v = CornersOf(state, colours, part, kept, scratch);
            for (std::size_t c = 0; c < 3; ++c)
                if (const std::string d = VertexDifference(*v[c], expected.v[c], varyings); !d.empty())
                    return where + " corner " + std::to_string(c) + ": " + d;
            // The set-up the frame used against the set-up of the scalar stage's triangle.
            TriangleConstants constants{};
            TriangleWalk walk{};
            PolygonPiece piece;
            SetUpTriangle(state, {&expected.v[0], &expected.v[1], &expected.v[2]}, expected.source, expected.backFacing,
                          expected.snappedInterpolation, std::uint32_t(t), perspective, constants, walk,
                          state.setUp.pieces.empty() ? nullptr : &piece, SpanWalker::Division::kInteger);
            const TriangleConstants& made = state.setUp.triangles[t].constants;
            if (std::memcmp(&constants, &made, offsetof(TriangleConstants, receiver)) != 0 ||
                constants.receiver != made.receiver)
                return where + ": kernel constants differ from the scalar set-up's";
            if (std::memcmp(&walk.edges, &state.setUp.triangles[t].walk.edges, sizeof walk.edges) != 0)
                return where + ": edge set-up differs from the scalar set-up's";
            if (std::memcmp(&walk, &state.setUp.triangles[t].walk, sizeof walk) != 0)
                return where + ": barycentric set-up differs from the scalar set-up's";
            if (!state.setUp.pieces.empty() && (piece.polygon != state.setUp.pieces[t].polygon ||
                                                std::memcmp(&piece.z0, &state.setUp.pieces[t].z0, 3 * sizeof(double))))
                return where + ": polygon piece differs from the scalar set-up's";
            const std::array<int, 4> bounds =
                TileBounds(scalar, t, state.scene.width, state.scene.height, state.tileSize);
            if (bounds != state.bins.bounds[t]) return where + ": tile bounds differ from the scalar binning's";
        }
    }
    return {};
}

}  // namespace slr::simd
