// SPDX-License-Identifier: MIT
// The SIMD renderer's shadow geometry: stencil shadow volumes, projected shadow polygons, and
// the shared shadow maps in the kernel's layout. Built once per scene.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry.h"
#include "reference/shadows.h"
#include "simd/huge_pages.h"
#include "simd/span_kernel.h"

namespace slr::simd {

// How a shadow-volume face takes part in stencil counting at a pixel whose visible surface lies
// on triangle S (the face's source triangle is T):
//  kTriangle:    a face of T's own volume (an open mesh's triangle): skipped when T == S, since
//                a surface does not shadow itself;
//  kMeshNearCap: the near cap of a closed mesh's volume, which is T itself: when T == S (it is
//                the surface, which is lit) counted as behind the surface if the cap faces the
//                camera and in front of it if not (the camera inside the volume sees the cap
//                from behind), by depth otherwise;
//  kMeshOther:   the rest of a closed mesh's volume: by depth.
enum class VolumeRole : std::uint8_t { kTriangle, kMeshNearCap, kMeshOther };

// Scope: per light sample (in the kernel's light order),
//  volume:    for a closed mesh (MeshTopology), the textbook's volume: the light-facing
//             triangles as the near cap, their extrusion as the far cap, and the silhouette
//             edges (between a light-facing and a light-averted triangle) extruded as sides;
//             for an open mesh, which has no inside, and for a closed mesh around the light
//             (whose silhouette volume would be empty), the volume of every triangle (near
//             cap, far cap, three sides). Outward faces; z-fail counting is exact for both;
//  projected: every non-receiver triangle projected from the light onto each receiver plane,
//             clipped to the part between the plane and the light (no anti-shadows);
//  map:       the maps of ref::BuildShadowMap (the rule: both renderers look up the same map),
//             flattened for MapVisibility.
// Does not: rasterise (the renderer does, per frame, through the shared vertex stage).
class ShadowGeometry {
public:
    // maps: the scene's shadow maps already built (the reference's: ref::ShadowModel::Maps), one
    // per light sample in `lights`' order; null: built here.
    ShadowGeometry(const Scene& scene, const WorldGeometry& world, const std::vector<LightSample>& lights,
                   const std::vector<const ref::ShadowMap*>* maps = nullptr);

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
    void BuildVolumes(const WorldGeometry& world, const std::vector<LightSample>& lights);
    void BuildProjected(const Scene& scene, const WorldGeometry& world, const std::vector<LightSample>& lights);
    void BuildMaps(const Scene& scene, const WorldGeometry& world, const std::vector<LightSample>& lights,
                   const std::vector<const ref::ShadowMap*>* builtMaps);

    std::vector<float, HugePageAllocator<float>> mapDepth_;
    std::vector<float> faceMatrix_, lightPosition_;
    std::vector<int> firstFace_, cube_;
};

// How far a shadow volume reaches: its far cap must lie beyond every scene point inside the
// volume, or z-fail misses the cap there. For a point light each occluder vertex moves along
// its ray to distance R from the light; a far-cap triangle then lies in a plane at distance
// R * c from the light, where c = |n . d| for its plane normal n and any of its vertex
// directions d (c -> 0 as the light nears the triangle's plane), and every scene point lies
// within D (the farthest scene vertex) of the light, so R = 2 D / c_min over all triangles
// (factor 2: margin over the rounding of the cap's plane). c is clamped to kMinCapCosine: a
// light within 1e-4 rad of a triangle's plane may see the cap fall short beyond 2e4 D.
// A directional light moves every vertex by R along the light's direction; a cap is then its
// triangle translated, so R = 2 x the scene's extent along that direction suffices.
// Perspective cameras see window depth <= f / (f - n) however far a point is; orthographic
// ones see it grow with R, and the float depth error with it (error_budget.h step 13,
// MaxVolumeWindowDepth), so R is no larger than the scene needs.
inline constexpr double kMinCapCosine = 1e-4;

struct VolumeExtrusion {
    VolumeExtrusion(const WorldGeometry& world, const LightSample& light);
    // Vertex p of an occluder moved away from the light sample to the volume's far end.
    Vec3 Away(const Vec3& p) const;

    LightSample light;
    double reach = 1;  // R
};

// The largest window depth of any shadow-volume vertex (for the z error of volume faces).
double MaxVolumeWindowDepth(const Scene& scene, const WorldGeometry& world, const std::vector<LightSample>& lights);

}  // namespace slr::simd
