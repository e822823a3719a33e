// SPDX-License-Identifier: MIT
// An oracle for the stage both renderers share (world geometry, camera, vertex stage): the
// differential check cannot see a fault there, since both renderers consume the same triangles.
// This recomputes each unclipped triangle from the scene file's numbers along a separate path
// (object transforms applied by hand, the camera's basis and projection from their textbook
// formulas instead of GLM's matrices, the vertex normals summed from each vertex's faces) and
// compares.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/scene.h"
#include "core/vertex_stage.h"

namespace slr {

struct SharedStageResult {
    std::string failure;  // empty: agrees; else what differs, with the triangle and vertex
    std::size_t verticesChecked = 0;
    std::size_t trianglesChecked = 0;           // presence (and facing) predicted and checked
    std::vector<std::uint32_t> checkedSources;  // their world triangles
    // Within rounding of a decision (a snap at a half grid step, the near or far plane, the
    // screen's edge): counted, not checked.
    std::size_t ambiguous = 0;
    // Vertex normals checked against the faces around each vertex (or the file's, or the
    // face's), and those whose sum is within rounding of vanishing: counted, not checked.
    std::size_t normalsChecked = 0, ambiguousNormals = 0;
    bool applicable = true;  // false for scenes with objects other than triangle meshes
    // The dropped triangles' counts this oracle predicts from the triangles it checked, and
    // whether they are the stage's whole counts (every triangle checked: none clipped or
    // ambiguous) or lower bounds (a clipped triangle's pieces may add to any of them).
    VertexStageStats predicted;
    bool countsExact = false;
};

// triangles: the shared vertex stage's output for the scene (ref::RenderOutputs::triangles);
// counts: its counts of dropped triangles (RenderStats::vertex), checked against the
// prediction; null: not checked.
SharedStageResult CheckSharedStage(const Scene& scene, const std::vector<ScreenTriangle>& triangles,
                                   const VertexStageStats* counts = nullptr);

}  // namespace slr
