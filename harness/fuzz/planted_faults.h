// SPDX-License-Identifier: MIT
// Faults planted in the SIMD renderer to prove that the fuzzer catches them: each is a stage
// function swapped in through simd::Renderer::Stages, the renderer's one seam; no stage knows of
// them. (The span kernel's own faults are built from the kernel's source in tests/fuzz/, and the
// mutation catalogue plants faults as text: scripts/mutation_score.py.)
#pragma once

#include <string>

#include "simd/renderer.h"

namespace slr {

// The faults `--plant-fault NAME` plants, as the command line lists them.
inline constexpr const char* kPlantedFaults =
    "tie-break | tile-span-end | polygon-half-pixel | snap-truncate | snap-lane-swap";

// The stage functions of fault `name` (one of kPlantedFaults; empty: none). Throws InputError for
// another name.
simd::Renderer::Stages PlantedFault(const std::string& name);

namespace planted {

// tie-break: a triangle's samples on an edge go to the right/bottom triangle (each edge's
// top-left threshold inverted), in its spans in every tile.
int InvertedTieBreakSpans(const simd::RendererState& state, const simd::TriangleWalk& walk, int x0, int x1, int y0,
                          int y1, simd::TileScratch& scratch);
// tile-span-end: spans that reach a tile's right edge inside the frame end a sample short (only
// frames of several tile columns show it); triangles' and shadows' alike.
int TileSpanEndSpans(const simd::RendererState& state, const simd::TriangleWalk& walk, int x0, int x1, int y0, int y1,
                     simd::TileScratch& scratch);
// polygon-half-pixel: a scanned polygon's spans start from the pixel's edge, not its centre.
bool PolygonHalfPixelSpan(const simd::RendererState& state, std::uint32_t t, int x0, int y0, simd::SpanInput& span,
                          simd::TriangleConstants& out, float* lightScratch);
// snap-truncate: the vectorised vertex stage snaps by truncation toward zero.
void TruncatingProjection(const simd::VertexProjectionInput& in);
// snap-lane-swap: vertices 0 and 1 of every pair exchange their snapped x and y (as a kernel
// that stored its batch's lanes in the wrong order would).
void LaneSwappedProjection(const simd::VertexProjectionInput& in);

}  // namespace planted
}  // namespace slr
