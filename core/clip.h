// SPDX-License-Identifier: MIT
// Sutherland-Hodgman clipping of a convex polygon to a half-space: the one clipper, used by the
// vertex stage (near plane, guard band) and by the shadow geometry (projected polygons).
#pragma once

#include <cstddef>
#include <vector>

namespace slr {

// The part of the convex polygon `in` where distance(v) >= 0, in order. An edge that crosses
// the boundary gets a new vertex lerp(a, b, t) at t = da / (da - db), from its inside end's
// side, so that an edge shared by two polygons is cut at the same point in both. Vertices on
// the boundary (distance 0) are kept.
template <class Vertex, class Distance, class Lerp>
std::vector<Vertex> ClipToHalfSpace(const std::vector<Vertex>& in, Distance distance, Lerp lerp) {
    std::vector<Vertex> out;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const Vertex& a = in[i];
        const Vertex& b = in[(i + 1) % in.size()];
        const double da = distance(a), db = distance(b);
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) out.push_back(lerp(a, b, da / (da - db)));
    }
    return out;
}

}  // namespace slr
