// SPDX-License-Identifier: MIT
// The front-end oracle: after a frame, the frame's screen triangles as the vectorised front end
// made them (snapped and exact positions, depths, 1/w, varyings, facing, order) and their kernel
// constants, edge and barycentric set-up and tile bounds, against the shared scalar vertex
// stage's triangles (RunVertexStageIndexed) set up by the scalar path, bit for bit.
#pragma once

#include <cstddef>
#include <string>

#include "simd/renderer.h"

namespace slr::simd {

// Empty if they agree, else the first difference; triangles: how many were compared.
std::string CompareFrontEndWithScalar(const Renderer& renderer, std::size_t* triangles = nullptr);

}  // namespace slr::simd
