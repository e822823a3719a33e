// SPDX-License-Identifier: MIT
// The error budget of Gouraud shading with shadows (error_budget.h step 10b): each light
// sample's term lit at the vertices, interpolated apart and scaled by its visibility.
#include <algorithm>
#include <cmath>

#include "oracle/error_budget.h"

namespace slr::simd {
namespace {

constexpr double u = kFloatUnitRoundoff;

}  // namespace

// Per world vertex and light sample, the bound of the SIMD renderer's float term: slr's own
// vertex lighting given that light alone and no ambient term (simd/vertex_lighting.cpp), so
// steps 4-9 for that one light, plus the rounding of the one fma that adds it to the sum of 0.
// Per triangle, the worst of its corners' bounds (every vertex of a scanned polygon, step 2b)
// and the term's slot magnitude, from the reference's own terms clipped and scanned as the
// renderers do (ref::LightTermTriangles).
void ErrorBudget::ModelGouraudLightTerms(const std::vector<ScreenPolygon>& polygons) {
    const KernelArithmetic slrArithmetic;
    const std::size_t numLights = lights_.size(), n = world_.positions.size();
    std::vector<Vec3> front(n * numLights), back(n * numLights);
    for (std::size_t v = 0; v < n; ++v) {
        const Vec3& p = world_.positions[v];
        const Vec3& normal = world_.normals[v];
        const double pErr = u * glm::length(p);
        double vErr = 2 * u;
        if (camera_.perspective)
            vErr = 2 * (pErr + u * (glm::length(camera_.eye) + glm::length(p))) / glm::length(camera_.eye - p) +
                   slrArithmetic.NormalizeRoundoffs() * u;
        const Vec3 view = camera_.ViewVector(p);
        const Material& m = scene_.materials[std::size_t(world_.vertexMaterial[v])];
        for (std::size_t l = 0; l < numLights; ++l) {
            auto bound = [&](const Vec3& side) {
                const TermBound t = LightTermBound(slrArithmetic, lights_[l], p, side, view, pErr, 2 * u, vErr, m);
                return t.termErr + t.whole + u * (t.term + t.whole);
            };
            front[v * numLights + l] = bound(normal);
            back[v * numLights + l] = bound(-normal);
        }
    }

    const ref::ShadingContext ctx = ref::MakeShadingContext(scene_, camera_, lights_);
    const ref::GouraudTerms terms = ref::LightVertexTerms(world_, ctx);
    const bool twoSided = scene_.render.twoSided, negate = FlipsBackFaces(scene_.render);
    const std::vector<std::vector<ScreenTriangle>> lightTriangles =
        ref::LightTermTriangles(camera_, world_, scene_.render.cull, terms, twoSided, negate, screen_);
    std::vector<std::vector<ScreenPolygon>> lightPolygons;
    if (!polygons.empty())
        for (std::size_t l = 0; l < numLights; ++l)
            lightPolygons.push_back(
                ProjectPolygons(camera_, world_, scene_.render.cull, terms.Light(l, twoSided, negate)));

    lightVertexBound_.assign(screen_.size() * numLights * 3, 0.0);
    lightM_.assign(screen_.size() * numLights * 3, 0.0);
    for (std::size_t t = 0; t < screen_.size(); ++t) {
        const ScreenTriangle& tri = screen_[t];
        const auto& source = world_.triangles[tri.source];
        const ScreenPolygon* polygon = polygons.empty() ? nullptr : ScannedPolygonOf(world_, polygons, tri.source);
        const std::vector<std::uint32_t> corners = polygon
                                                       ? world_.polygons[std::size_t(source.polygon)].v
                                                       : std::vector<std::uint32_t>(source.v.begin(), source.v.end());
        const bool backLit = tri.backFacing && twoSided;
        auto weight = [&](const ScreenVertex& v) { return perspectiveInterpolation_ ? v.q : 1.0; };
        for (std::size_t l = 0; l < numLights; ++l) {
            double* bound = &lightVertexBound_[(t * numLights + l) * 3];
            double* m = &lightM_[(t * numLights + l) * 3];
            for (auto v : corners) {
                const Vec3& b = (backLit ? back : front)[v * numLights + l];
                for (int c = 0; c < 3; ++c) bound[c] = std::max(bound[c], b[c]);
            }
            const ScreenTriangle& lt = lightTriangles[l][t];
            for (int c = 0; c < 3; ++c) {
                auto value = [&](const ScreenVertex& v) { return v.varyings[kVaryingColour + c] * weight(v); };
                if (polygon) {  // step 2b: the largest |vertex value| of the polygon
                    const ScreenPolygon& lp = lightPolygons[l][std::size_t(source.polygon)];
                    for (const ScreenVertex& v : lp.v) m[c] = std::max(m[c], std::abs(value(v)));
                } else {  // step 2: |a0| + |a1 - a0| + |a2 - a0|
                    const double a0 = value(lt.v[0]);
                    m[c] = std::abs(a0) + std::abs(value(lt.v[1]) - a0) + std::abs(value(lt.v[2]) - a0);
                }
            }
        }
    }
}

// The sample's colour is A_ambient + sum over l of vis_l A_l: each A a slot (steps 2, 3) over
// vertex values within their bounds (above); vis_l the reference's where it is certain (a
// plane's 0 or 1, exactly; a PCF fraction, lit taps over taps, within the division's D u),
// and where it is within float32 reach of flipping (step 13) the light's whole term allowed
// for that fraction. Each light's fma(vis, A_l, sum) rounds the running sum, which only grows
// (step 8): u of the final colour per light.
SampleBudget ErrorBudget::GouraudWithShadows(std::uint32_t t, const ref::SampleVaryings& s, double q,
                                             const std::vector<double>& vis, const std::vector<double>& visAmbiguity,
                                             SampleBudget out) const {
    const TriangleModel& tm = triangles_[t];
    const std::size_t numLights = lights_.size();
    const double visRounding = shadows_->method() == ShadowMethod::kMap ? arithmetic_.divisionError * u : 0.0;
    Vec3 bound, total, shadowFlip(0);
    for (int c = 0; c < 3; ++c) {
        bound[c] = tm.gouraudVertexBound[c] + SlotError(tm, tm.colourM[c], s.colour[c], q);
        total[c] = std::abs(s.colour[c]) + bound[c];
    }
    for (std::size_t l = 0; l < numLights; ++l) {
        const Vec3& a = s.lightColours[l];
        const double* vertexBound = &lightVertexBound_[(t * numLights + l) * 3];
        const double* m = &lightM_[(t * numLights + l) * 3];
        for (int c = 0; c < 3; ++c) {
            const double err = vertexBound[c] + SlotError(tm, m[c], a[c], q) + visRounding * std::abs(a[c]);
            const double whole = std::abs(a[c]) + err;
            bound[c] += vis[l] * err + visAmbiguity[l] * whole;
            shadowFlip[c] += visAmbiguity[l] * whole;
            total[c] += (vis[l] + visAmbiguity[l]) * whole;
        }
    }
    for (int c = 0; c < 3; ++c) bound[c] += double(numLights) * u * total[c];
    out.ambiguous = tm.gouraudAmbiguous;
    out.colour = bound;
    out.colourWithoutFlips = bound - shadowFlip;
    return out;
}

}  // namespace slr::simd
