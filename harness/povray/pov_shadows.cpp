// SPDX-License-Identifier: MIT
// POV-Ray's shadow rule and the per-sample comparison of the scene's shadow method with it.
#include "harness/povray/pov_shadows.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "harness/povray/povray.h"

namespace slr {

PovRayShadows::PovRayShadows(const WorldGeometry& world, const std::vector<LightSample>& lights)
    : world_(world), lights_(lights) {
    std::vector<std::uint32_t> all, nonReceivers;
    for (std::uint32_t t = 0; t < world_.triangles.size(); ++t) {
        all.push_back(t);
        if (!world_.triangles[t].receiver) nonReceivers.push_back(t);
    }
    all_ = std::make_unique<ref::TriangleBvh>(world_, std::move(all));
    nonReceivers_ = std::make_unique<ref::TriangleBvh>(world_, std::move(nonReceivers));
    for (const LightSample& l : lights_)
        parallelAt_.push_back(l.directional ? PovParallelLightPosition(world_, l) : Vec3(0));
    // float32 vertices: each coordinate within 2^-24 of itself relative; 8 of those of the largest
    // coordinate (plus one unit) cover the vertex, the edge and the hit point moving with them.
    double largest = 1;
    for (const Vec3& p : world_.positions) largest = std::max({largest, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    floatReach_ = 8 * 0x1p-24 * largest;
}

Vec3 PovRayShadows::Ray(const Vec3& p, std::size_t l) const {
    const LightSample& light = lights_[l];
    // A parallel light's shadow ray ends at the plane through its position (docs/design.md section 5).
    if (light.directional) return light.toLight * glm::dot(parallelAt_[l] - p, light.toLight);
    return light.position - p;
}

double PovRayShadows::Visibility(const Vec3& p, std::size_t l, double tolerance, bool* ambiguous) const {
    const Vec3 ray = Ray(p, l);
    const double length = glm::length(ray);
    const double t0 = kRayTolerance / length, t1 = 1 - kRayTolerance / length, dt = tolerance / length;
    if (!ambiguous) return t0 < t1 && all_->Occluded(p, ray, t0, t1) ? 0.0 : 1.0;
    bool blocked = false, uncertain = false;
    if (t0 < t1) {
        const ref::TriangleBvh::Occlusion occlusion = all_->OccludedWithin(p, ray, t0, t1, tolerance);
        blocked = occlusion.blocked, uncertain = occlusion.ambiguous;
    }
    // A hit within the tolerance of either end of the window may fall inside or outside it.
    if (!uncertain) uncertain = all_->Occluded(p, ray, t0 - dt, t0 + dt) || all_->Occluded(p, ray, t1 - dt, t1 + dt);
    *ambiguous = uncertain;
    return blocked ? 0.0 : 1.0;
}

void PovRayShadows::Evaluate(const ref::ShadowQuery& query, double* vis) const {
    for (std::size_t l = 0; l < lights_.size(); ++l) vis[l] = Visibility(query.surface, l);
}

void PovRayShadows::EvaluateWithAmbiguity(const ref::ShadowQuery& query, double tolerance, double* vis,
                                          bool* ambiguous) const {
    for (std::size_t l = 0; l < lights_.size(); ++l) vis[l] = Visibility(query.surface, l, tolerance, &ambiguous[l]);
}

bool PovRayShadows::HitBetween(const Vec3& p, std::size_t l, double from, double to, std::uint32_t exclude) const {
    const Vec3 ray = Ray(p, l);
    const double length = glm::length(ray);
    // Surfaces within the reference's touching distance of p (world units at p's magnitude,
    // ref::kTouchingDistance) take no part in either; a fraction of the ray instead would grow
    // with a directional light's long ray and miss hits the reference counts.
    const double touching = ref::kTouchingDistance * (glm::length(p) + 1);
    return all_->Occluded(p, ray, std::max(from, touching) / length, std::min(to / length, 1.0), exclude);
}

bool PovRayShadows::EdgeNearRay(const Vec3& p, std::size_t l, double reach, std::uint32_t exclude) const {
    const Vec3 ray = Ray(p, l);
    const double length = glm::length(ray);
    const double t0 = kRayTolerance / length, t1 = 1 - kRayTolerance / length;
    return t0 < t1 && all_->OccludedWithin(p, ray, t0, t1, reach, exclude).ambiguous;
}

bool PovRayShadows::BlockedByNonReceivers(const Vec3& p, std::size_t l) const {
    const Vec3 ray = Ray(p, l);
    const double length = glm::length(ray);
    const double t0 = kRayTolerance / length, t1 = 1 - kRayTolerance / length;
    return t0 < t1 && nonReceivers_->Occluded(p, ray, t0, t1);
}

void BoundedPovVisibility::Evaluate(const ref::ShadowQuery& query, double* vis) const {
    for (std::size_t l = 0; l < pov_.Lights().size(); ++l) {
        bool ambiguous = false;
        vis[l] = pov_.Visibility(query.surface, l, pov_.FloatReach(), &ambiguous);
        if (ambiguous) vis[l] = bound_ == kLow ? 0.0 : 1.0;
    }
}

std::string ShadowMaskAgreement::Summary() const {
    std::ostringstream s;
    s << method << " shadows vs POV-Ray's: " << samples << " samples (pixel x light), " << differ << " differ ("
      << 100.0 * double(differ) / double(std::max<std::size_t>(samples, 1)) << "%): " << boundary << " at a boundary, "
      << window << " by POV-Ray's 1e-3 ray tolerance, " << receiver << " off receivers (projected), " << map
      << " within a map's uncertainty";
    if (mapBand > 0)
        s << " (the map's derived uncertainty covers " << mapBand << " samples, "
          << 100.0 * double(mapBand) / double(std::max<std::size_t>(samples, 1)) << "%)";
    s << "; " << unexplained << " unexplained";
    if (unexplained > 0) s << ", first at (" << failX << "," << failY << ") light sample " << failLight;
    return s.str();
}

namespace {

const char* MethodName(ShadowMethod m) {
    switch (m) {
        case ShadowMethod::kNone:
            return "no";
        case ShadowMethod::kProjected:
            return "projected";
        case ShadowMethod::kMap:
            return "map";
        case ShadowMethod::kVolume:
            return "volume";
    }
    return "?";
}

}  // namespace

ShadowMaskAgreement CompareShadowMasks(const Scene& scene, const ref::RenderOutputs& out, const Image& reference,
                                       const PovRayShadows& pov) {
    ShadowMaskAgreement a;
    const ShadowSettings& settings = scene.render.shadows;
    a.method = MethodName(settings.method);
    if (!out.shadows || out.samples.empty()) return a;
    const WorldGeometry world = BuildWorldGeometry(scene);
    const CameraTransform camera = MakeCameraTransform(scene.camera, scene.width, scene.height);
    const std::vector<LightSample>& lights = pov.Lights();
    // The map's world radius (ref::BuildShadowMap frames a directional light's map on it).
    Vec3 lo(1e300), hi(-1e300);
    for (const Vec3& p : world.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double radius = world.positions.empty() ? 1.0 : std::max(1e-6, glm::length(hi - lo) / 2);

    std::vector<double> mine(lights.size());
    for (int j = 0; j < scene.height; ++j) {
        for (int i = 0; i < scene.width; ++i) {
            const std::size_t idx = reference.Index(i, j);
            if (reference.triangle[idx] == kNoTriangle) continue;
            const std::uint32_t source = out.triangles[reference.triangle[idx]].source;
            const WorldGeometry::Triangle& tri = world.triangles[source];
            const ref::SampleVaryings& s = out.samples[idx];
            const Vec3 p = ref::SurfacePoint(s, scene.render.interpolation, camera, i, j);
            out.shadows->Evaluate({s.position, p, tri.faceNormal, source, tri.receiver, i, j}, mine.data());
            for (std::size_t l = 0; l < lights.size(); ++l) {
                const LightSample& light = lights[l];
                ++a.samples;
                bool ambiguous = false;
                const double theirs = pov.Visibility(p, l, pov.FloatReach(), &ambiguous);
                // Maps: the derived uncertainty (see the header). A texel spans 2 r / size of a
                // directional light's map, 2 |major axis| / size of a cube face at the point.
                bool inBand = false;
                if (settings.method == ShadowMethod::kMap) {
                    const Vec3 d = light.directional ? Vec3(0) : glm::abs(p - light.position);
                    const double texel =
                        2 * (light.directional ? radius : std::max({d.x, d.y, d.z})) / settings.mapSize;
                    // The farthest tap's texel centre: pcf texels off the point's texel, whose
                    // centre is within half a texel of the point on each map axis.
                    const double r = std::sqrt(2.0) * (settings.pcf + 0.5) * texel;
                    const Vec3 toLight = light.directional ? light.toLight : glm::normalize(light.position - p);
                    const double c = std::max(std::abs(glm::dot(tri.faceNormal, toLight)), 1e-6);
                    const double step = std::sqrt(std::max(0.0, 1 - c * c)) / c * r;  // tan(theta) r
                    const bool nearBoundary = pov.EdgeNearRay(p, l, r, source);
                    // The map's float depths: 1e-5 of their magnitude (the distance to a point
                    // light; a directional light's map frame, ref::BuildShadowMap, spans 4 r + 2)
                    // covers their rounding and the lookup's.
                    const double depthScale = light.directional ? 4 * radius + 2 : glm::length(p - light.position);
                    const bool acne = settings.bias <= step + 1e-5 * (depthScale + 1);
                    // The slope bias moves an occluder's stored depth back by at most this (an
                    // occluder nearer the light has texels no wider than the point's).
                    const double slopeOffset = settings.slopeBias * (2 * settings.pcf + 1) * kMaxShadowSlope * texel;
                    const bool peterPan = pov.HitBetween(p, l, 0, settings.bias + slopeOffset + step + r, source);
                    inBand = nearBoundary || acne || peterPan;
                    a.mapBand += inBand;
                }
                if (std::abs(mine[l] - theirs) <= 1e-12) continue;
                ++a.differ;
                const double length = pov.RayLength(p, l), window = PovRayShadows::kRayTolerance + pov.FloatReach();
                if (ambiguous) {
                    ++a.boundary;
                } else if (settings.method == ShadowMethod::kProjected &&
                           (!tri.receiver || !pov.BlockedByNonReceivers(p, l))) {
                    ++a.receiver;
                } else if (pov.HitBetween(p, l, 0, window, source) ||
                           pov.HitBetween(p, l, length - window, length, source)) {
                    ++a.window;
                } else if (inBand) {
                    ++a.map;
                } else if (a.unexplained++ == 0) {
                    a.failX = i, a.failY = j, a.failLight = int(l);
                }
            }
        }
    }
    return a;
}

}  // namespace slr
