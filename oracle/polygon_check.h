// SPDX-License-Identifier: MIT
// An oracle for the scanned polygons' shared part: the edge walk both renderers start their
// spans from (core/polygon_scan.h) cannot be seen by the differential check, so its rows are
// recomputed here directly from the vertices, and the premise of the SIMD budget's step 2b (a
// scanned polygon's covered samples lie between its row's crossings, in one run) is checked.
#pragma once

#include <cstddef>
#include <string>

#include "core/scene.h"
#include "reference/renderer.h"

namespace slr {

struct PolygonCheckResult {
    std::string failure;  // empty: agrees; else what differs, with the polygon and row
    std::size_t polygons = 0, rows = 0;
};

// out: the reference's outputs for the scene (its screen triangles and polygons).
PolygonCheckResult CheckScannedPolygons(const Scene& scene, const ref::RenderOutputs& out);

// The same scene with render.polygons "triangulate".
Scene Triangulated(const Scene& scene);

}  // namespace slr
