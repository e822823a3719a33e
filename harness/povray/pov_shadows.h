// SPDX-License-Identifier: MIT
// Shadows as POV-Ray computes them (the oracle's rule), and how far the scene's own shadow
// method is from them: per light sample, each difference explained or counted as a failure.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/geometry.h"
#include "reference/renderer.h"
#include "reference/shadows.h"

namespace slr {

// Scope: POV-Ray's hard shadows (docs/design.md section 5): one shadow ray from the surface
// point to each light sample; an occluder counts when its distance t along the ray satisfies
// kRayTolerance < t < length - kRayTolerance; every object casts (the export writes no
// no_shadow when the scene has shadows); a parallel light's ray ends at the plane of its
// exported position. Area lights are their sample grids, exported as point lights.
class PovRayShadows : public ref::LightVisibility {
public:
    static constexpr double kRayTolerance = 1e-3;  // SHADOW_TOLERANCE, world units

    PovRayShadows(const WorldGeometry& world, const std::vector<LightSample>& lights);

    void Evaluate(const ref::ShadowQuery& query, double* vis) const override;
    // Also, per light sample, whether a shadow boundary passes within `tolerance` of the point
    // (an edge of an occluder near the ray, an occluder's plane near the point, a hit within
    // it of either end of the counted window): then POV-Ray may decide either way.
    void EvaluateWithAmbiguity(const ref::ShadowQuery& query, double tolerance, double* vis, bool* ambiguous) const;
    // One light sample's visibility at p, and (if asked) whether it is within `tolerance`.
    double Visibility(const Vec3& p, std::size_t l, double tolerance = 0, bool* ambiguous = nullptr) const;
    // Whether a triangle other than `exclude` (the surface p lies on) meets light sample l's ray
    // from p between distances `from` and `to` (surfaces within the reference's touching
    // distance of p, ref::kTouchingDistance (|p| + 1) world units, do not).
    bool HitBetween(const Vec3& p, std::size_t l, double from, double to, std::uint32_t exclude) const;
    // Whether light sample l's ray from p (POV-Ray's window of it) passes within `reach` of an
    // edge of a triangle other than `exclude`, or meets one whose plane is that near p.
    bool EdgeNearRay(const Vec3& p, std::size_t l, double reach, std::uint32_t exclude) const;
    double RayLength(const Vec3& p, std::size_t l) const { return glm::length(Ray(p, l)); }
    // As Evaluate, for one light sample, with receivers taking no part (projected shadows).
    bool BlockedByNonReceivers(const Vec3& p, std::size_t l) const;
    // POV-Ray stores mesh vertices in float32: its surfaces, edges and hit points lie within
    // this of slr's double ones (a few units in the last place of the largest coordinate).
    double FloatReach() const { return floatReach_; }
    const std::vector<LightSample>& Lights() const { return lights_; }

private:
    Vec3 Ray(const Vec3& p, std::size_t l) const;  // from p to the end of light sample l's ray

    WorldGeometry world_;
    std::vector<LightSample> lights_;
    std::vector<Vec3> parallelAt_;  // per light sample: the exported parallel light's position
    std::unique_ptr<ref::TriangleBvh> all_, nonReceivers_;
    double floatReach_ = 0;
};

// The visibility POV-Ray's rule gives, with every light sample whose decision is within
// POV-Ray's float reach of flipping set to 0 (kLow) or 1 (kHigh): the darkest and brightest
// shading POV-Ray may produce at the sample.
class BoundedPovVisibility : public ref::LightVisibility {
public:
    enum Bound { kLow, kHigh };
    BoundedPovVisibility(const PovRayShadows& pov, Bound bound) : pov_(pov), bound_(bound) {}
    void Evaluate(const ref::ShadowQuery& query, double* vis) const override;

private:
    const PovRayShadows& pov_;
    Bound bound_;
};

// The scene's shadow method against POV-Ray's rule, per covered pixel and light sample.
// A difference is explained when it is
//  boundary:     within POV-Ray's float reach of a shadow boundary;
//  window:       an occluder within kRayTolerance of the point or the light, which the scene's
//                method counts and POV-Ray does not;
//  receiver:     projected shadows: the pixel is not on a receiver, or only receivers block;
//  map:          shadow maps: within the map's derived uncertainty at the sample: a shadow
//                boundary within sqrt(2) (pcf + 1/2) texels of the ray (the farthest PCF
//                tap's texel centre); or bias below the depth
//                step across that reach on the surface itself (acne: tan(theta) times it); or
//                an occluder within bias, the slope bias's largest offset and that step of
//                the point (peter-panning);
// and unexplained otherwise (the check fails).
struct ShadowMaskAgreement {
    std::string method;
    std::size_t samples = 0;  // covered pixels times light samples
    std::size_t differ = 0, boundary = 0, window = 0, receiver = 0, map = 0, unexplained = 0;
    std::size_t mapBand = 0;  // maps: samples inside the derived uncertainty, differing or not
    int failX = -1, failY = -1, failLight = -1;
    bool Passed() const { return unexplained == 0; }
    std::string Summary() const;  // one line
};

// out: the reference render of the scene with its own method (samples wanted).
ShadowMaskAgreement CompareShadowMasks(const Scene& scene, const ref::RenderOutputs& out, const Image& reference,
                                       const PovRayShadows& pov);

}  // namespace slr
