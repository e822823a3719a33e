// SPDX-License-Identifier: MIT
// The attributes a vertex carries from the vertex stage to the spans: one layout for every
// renderer (the SIMD kernel's slots are these after z and q). Plain enums, no includes: the
// kernel's interface header includes it.
#pragma once

namespace slr {

// World-linear attributes carried through clipping (linear in world space along any edge).
enum Varying : int {
    kVaryingPosition = 0,  // world position, 3
    kVaryingNormal = 3,    // world vertex normal (unit at the vertices), 3
    kVaryingColour = 6,    // Gouraud vertex colour, 3
    kNumVaryings = 9,
};

}  // namespace slr
