// SPDX-License-Identifier: MIT
// The fill rule, one definition for every rasterizer of slr (the reference's exact coverage, the
// SIMD renderer's span walker): a sample exactly on an edge belongs to the triangle only if the
// edge is a top edge (horizontal, the interior below it: y runs down) or a left edge (the
// interior to its right). Directed edges run around a triangle of positive area (raster.h's
// edge functions positive inside), so a top edge has dy == 0, dx > 0 and a left edge dy < 0.
// Two triangles sharing an edge see it in opposite directions: exactly one owns its samples.
// Shared code is what the renderers cannot check against each other; the GL leg
// (harness/gl/gl_raster.h) holds it to llvmpipe's rule.
#pragma once

#include <cstdint>

namespace slr {

constexpr bool IsTopLeftEdge(std::int64_t dx, std::int64_t dy) { return (dy == 0 && dx > 0) || dy < 0; }

}  // namespace slr
