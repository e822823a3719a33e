// SPDX-License-Identifier: MIT
// The span interface shared by both renderers: one row's covered samples of one triangle.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/image.h"
#include "core/vertex_stage.h"

namespace slr {

// The interpolants of a span, all linear in screen space. In `perspective` interpolation the
// varyings are carried premultiplied by q = 1/w and divided by q per sample; in `screen`
// interpolation they are carried as they are (the textbook's bilinear interpolation).
enum Interpolant : int {
    kInterpZWin = 0,                                 // window depth, for the depth test
    kInterpQ = 1,                                    // 1/w
    kInterpVaryings = 2,                             // kNumVaryings values (vertex_stage.h)
    kInterpDepthQ = kInterpVaryings + kNumVaryings,  // view depth * q
    kNumInterpolants,
};

// Scope: everything a span shader needs for samples x0 .. x1-1 of row y: the interpolants at
// the centre of pixel x0 and their change per pixel step in x. The reference walks it
// incrementally (I(x+1) = I(x) + dI); the SIMD kernel evaluates start + k*step per lane.
struct ScanSpan {
    int y = 0, x0 = 0, x1 = 0;
    std::array<double, kNumInterpolants> start{}, step{};
    std::uint32_t triangle = kNoTriangle;  // the id written where the depth test passes
    Vec3 faceNormal{0, 0, 1};              // world space, for flat shading
    int material = 0;
    std::uint32_t source = 0;  // WorldGeometry triangle
    bool receiver = false;     // on a receiver quad
    // A scanned polygon's piece: its depths (z-buffer and view depth) stay its own triangle's
    // planes while every other interpolant is the polygon's; these are that triangle's view
    // depth * q and q (start, step) for the view depth written out.
    bool polygonPiece = false;
    std::array<double, 2> planeDepthQ{}, planeQ{};
    // Gouraud with shadows: per light sample, its own colour term (times q in perspective
    // interpolation) at x0 and its step, walked like the other interpolants; the colour
    // interpolant then holds the ambient term alone.
    std::vector<Vec3> lightStart, lightStep;
};

}  // namespace slr
