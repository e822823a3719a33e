// SPDX-License-Identifier: MIT
// The SIMD renderer's shadow geometry: stencil shadow volumes, projected shadow polygons, and
// the shared shadow maps in the kernel's layout. Built once per scene.
#pragma once

#include <cstdint>
#include <vector>

#include "reference/geometry.h"
#include "reference/shadows.h"
#include "simd/span_kernel.h"

namespace slr::simd {

// How a shadow-volume face takes part in stencil counting at a pixel whose visible surface lies
// on triangle S (the face's source triangle is T):
//  kTriangle:    a face of T's own volume (an open mesh's triangle): skipped when T == S, since
//                a surface does not shadow itself;
//  kMeshNearCap: the near cap of a closed mesh's volume, which is T itself: counted as behind
//                the surface when T == S (it is the surface), by depth otherwise;
//  kMeshOther:   the rest of a closed mesh's volume: by depth.
enum class VolumeRole : std::uint8_t { kTriangle, kMeshNearCap, kMeshOther };

// Scope: per light sample (in the kernel's light order),
//  volume:    for a closed mesh (MeshTopology), the textbook's volume: the light-facing
//             triangles as the near cap, their extrusion as the far cap, and the silhouette
//             edges (between a light-facing and a light-averted triangle) extruded as sides;
//             for an open mesh, which has no inside, the volume of every triangle (near cap,
//             far cap, three sides). Outward faces; z-fail counting is exact for both;
//  projected: every non-receiver triangle projected from the light onto each receiver plane,
//             clipped to the part between the plane and the light (no anti-shadows);
//  map:       the maps of ref::BuildShadowMap (the rule: both renderers look up the same map),
//             flattened for MapVisibility.
// Does not: rasterise (the renderer does, per frame, through the shared vertex stage).
class ShadowGeometry {
public:
    ShadowGeometry(const Scene& scene, const WorldGeometry& world, const std::vector<LightSample>& lights);

    ShadowMethod method = ShadowMethod::kNone;
    std::vector<WorldGeometry> volumes;                // per light sample
    std::vector<std::vector<std::uint32_t>> occluder;  // per light sample, per volume triangle: its source
    std::vector<std::vector<VolumeRole>> role;         // per light sample, per volume triangle
    std::vector<WorldGeometry> projected;              // per light sample
    std::vector<std::vector<int>> projectedPlane;      // per light sample, per triangle: receiver plane
    std::vector<int> planeOf;                          // per world triangle: its receiver plane, or -1
    int numPlanes = 0;
    ShadowMaps maps;  // kernel view of the storage below

private:
    std::vector<float> mapDepth_, faceMatrix_, lightPosition_;
    std::vector<int> firstFace_, cube_;
};

// How far a shadow volume reaches beyond its occluder: the far cap must lie beyond every
// surface, so each vertex moves away from the light by Scale (scene radius + the light's
// distance from the scene's centre). A perspective camera sees far points at window depth
// <= f/(f - n) however far they are, so the scale is large (a point light may sit within
// 1e-4 rad of a triangle's plane); an orthographic one sees window depth grow with distance,
// and float depth error with it (error_budget.h step 13), so 16 (a triangle subtending up to
// 172 degrees at a point light).
inline constexpr double kPerspectiveExtrusion = 1e4, kOrthographicExtrusion = 16;

struct VolumeExtrusion {
    VolumeExtrusion(const Scene& scene, const WorldGeometry& world);
    // Vertex p of an occluder moved away from light sample l to the volume's far end.
    Vec3 Away(const Vec3& p, const LightSample& l) const;

    Vec3 centre{0};
    double radius = 1, scale = kPerspectiveExtrusion;
};

// The largest window depth of any shadow-volume vertex (for the z error of volume faces).
double MaxVolumeWindowDepth(const Scene& scene, const WorldGeometry& world, const std::vector<LightSample>& lights);

}  // namespace slr::simd
