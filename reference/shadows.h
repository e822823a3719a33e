// SPDX-License-Identifier: MIT
// Shadows in the reference: per light sample, the visibility of a surface point, decided the
// obviously-right way for each method of render.shadows (docs/design.md).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "reference/renderer.h"

namespace slr::ref {

// Scope: segment queries against world triangles, exact in double (Moller-Trumbore with
// inclusive edges, so that a segment through an edge shared by two occluder triangles is
// blocked).
class TriangleBvh {
public:
    // world must outlive the tree.
    TriangleBvh(const WorldGeometry& world, std::vector<std::uint32_t> triangles);
    // The textbook's shadow test: does origin + t dir hit a triangle for some t in (tMin, tMax)?
    // Triangle `exclude` (the surface the origin lies on) takes no part.
    bool Occluded(const Vec3& origin, const Vec3& dir, double tMin, double tMax, std::uint32_t exclude = ~0u) const;

    // The cross-check's question about the same segment: is the answer within `tolerance`
    // (world units) of flipping? It is where the segment passes within the tolerance of some
    // triangle's edge (blocked robustly only by a hit inside a triangle whose edges all stay
    // farther away and whose plane is farther from the origin): the shadow boundaries of the
    // other methods are those edges swept away from the light, so this is where a float
    // renderer may differ. everyBoundary: ambiguous wherever any boundary passes within the
    // tolerance, even where another triangle blocks robustly (stencil counts add, so one
    // volume's error shifts the sum).
    struct Occlusion {
        bool blocked = false;    // Occluded's answer
        bool ambiguous = false;  // within the tolerance of flipping
    };
    Occlusion OccludedWithin(const Vec3& origin, const Vec3& dir, double tMin, double tMax, double tolerance,
                             std::uint32_t exclude = ~0u, bool everyBoundary = false) const;
    // Is a triangle other than `exclude` within `radius` of p? (A point that close to another
    // surface is on the boundary of that triangle's shadow volume, within float reach.)
    bool NearPoint(const Vec3& p, double radius, std::uint32_t exclude) const;

private:
    struct Node {
        Vec3 lo, hi;
        std::uint32_t first = 0, count = 0;  // leaf: triangles [first, first + count)
        std::uint32_t left = 0, right = 0;   // inner node: children
    };
    std::uint32_t Build(std::uint32_t first, std::uint32_t count, int depth);
    // Calls visit(world triangle) for each triangle of the leaves whose boxes, widened by
    // `widen`, the segment crosses, until visit returns true.
    template <class Visit>
    void ForEachNearSegment(const Vec3& origin, const Vec3& dir, double tMin, double tMax, double widen,
                            std::uint32_t exclude, Visit visit) const;

    const WorldGeometry& world_;
    std::vector<std::uint32_t> tris_;
    std::vector<Node> nodes_;
};

// A shadow map: depths from a light's camera, the nearest surface's view depth per texel
// centre, rasterised with the raster rules of docs/design.md section 2 (the same vertex stage and exact
// coverage as the camera's image). Shared by both renderers: the rule is that they look up the
// same map (stored as float), each in its own precision.
struct ShadowMapFace {
    CameraTransform camera;    // size x size
    std::vector<float> depth;  // +inf where no surface
};
struct ShadowMap {
    int size = 0;
    std::vector<ShadowMapFace> faces;  // 1 (directional, orthographic) or 6 (point: a cube)
    bool cube = false;
};

// Builds the map of one light sample for the scene's geometry: per texel, the nearest surface's
// depth at the texel centre plus slopeBias (2 pcf + 1) times that surface's depth change to the
// neighbouring texels' centres (ShadowSettings::slopeBias).
ShadowMap BuildShadowMap(const WorldGeometry& world, const LightSample& light, int size, double slopeBias = 0,
                         int pcf = 0);

// The cube face a direction from a point light falls on (+x, -x, +y, -y, +z, -z).
int CubeFace(const Vec3& d);

// Scope: LightVisibility for render.shadows.method. Does: volume (exact: the segment from the
// point to the light sample meets no triangle), projected (the same test against the
// non-receiver triangles, applied to receiver surfaces only), map (lookup with bias and PCF).
// Soft shadows come from area lights being their sample grids. Does not: Gouraud (per-light
// terms are not interpolated; the loader rejects the combination).

// Segment methods ignore hits within kTouchingDistance * (|p| + 1) world units of the point p
// (surfaces touching it: neighbours across an edge, which rounding may put a hair in front).
// The point is computed in double from the pixel's ray and its triangle's plane, so it is off
// by a few units of 2^-53 of the magnitudes involved; 1e-9 leaves a factor of ~1e6 for rays
// grazing the neighbour, and stays far below what float32 can resolve at the point
// (2^-24 |p|), which the cross-check's tolerance exceeds.
constexpr double kTouchingDistance = 1e-9;

class ShadowModel : public LightVisibility {
public:
    // Null when the scene has no shadows.
    static std::unique_ptr<ShadowModel> Create(const Scene& scene, const WorldGeometry& world,
                                               const std::vector<LightSample>& lights);

    void Evaluate(const ShadowQuery& query, double* vis) const override;
    // Visibility and, per light sample, whether it is within float32 reach of flipping
    // (tolerance: a world distance for segment tests; a fraction of a texel and a relative
    // depth for map lookups). ambiguity receives for each sample the fraction of its
    // visibility that is uncertain.
    // positionError: how far the other renderer's shading position may be from query.position
    // (a map lookup there may pick another texel or flip its compare).
    void EvaluateWithAmbiguity(const ShadowQuery& query, double tolerance, double* vis, double* ambiguity,
                               double positionError = 0) const;

    const std::vector<ShadowMap>& Maps() const { return maps_; }
    ShadowMethod method() const { return method_; }
    double bias() const { return bias_; }
    int pcf() const { return pcf_; }

private:
    ShadowModel() = default;
    double MapLookup(const ShadowMap& map, const Vec3& p, const Vec3& lightPos, double tolerance, double positionError,
                     double* ambiguity) const;

    ShadowMethod method_ = ShadowMethod::kNone;
    WorldGeometry world_;  // copies: the model outlives the render that made it
    std::vector<LightSample> lights_;
    std::unique_ptr<TriangleBvh> occluders_;
    std::vector<ShadowMap> maps_;
    double bias_ = 0, sceneRadius_ = 1;
    int pcf_ = 0;
};

}  // namespace slr::ref
