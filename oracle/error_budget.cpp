// SPDX-License-Identifier: MIT
// The float32 error bound of the SIMD renderer, evaluated per sample.
#include "oracle/error_budget.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "reference/raster.h"
#include "reference/scanline.h"
#include "simd/shadows.h"
#include "simd/span_walker.h"

namespace slr::simd {
namespace {

constexpr double u = kFloatUnitRoundoff;

// x^n for x > 0 (else 0), at most `cap`: the largest highlight the kernel can compute, so that
// a hopeless base error allows the whole highlight rather than infinity.
double PowUpper(double x, double n, double cap) { return x <= 0 ? 0.0 : std::min(std::pow(x, n), cap); }

}  // namespace

KernelArithmetic KernelArithmetic::Declared(const slr_kernel_arithmetic& declared) {
    KernelArithmetic a;
    auto take = [&](float value, double& field, const char* name) {
        if (value > 0 && std::isfinite(value)) {
            field = value;
        } else {
            field = kUndeclaredArithmeticError;
            a.fallbacks.push_back(name);
        }
    };
    take(declared.division_error, a.divisionError, "division_error");
    take(declared.inv_sqrt_error, a.invSqrtError, "inv_sqrt_error");
    if (declared.pow_log_slope > 0 || declared.pow_constant > 0) {
        a.powLogSlope = std::isfinite(declared.pow_log_slope) ? std::max(0.0, double(declared.pow_log_slope))
                                                              : kUndeclaredArithmeticError;
        a.powConstant = std::isfinite(declared.pow_constant) ? std::max(0.0, double(declared.pow_constant))
                                                             : kUndeclaredArithmeticError;
    } else {
        a.powLogSlope = a.powConstant = kUndeclaredArithmeticError;
        a.fallbacks.push_back("pow_log_slope/pow_constant");
    }
    a.powIntegerProducts = declared.pow_integer_products;
    return a;
}

std::string KernelArithmetic::Description() const {
    std::ostringstream d;
    d << "division " << divisionError << "u, 1/sqrt " << invSqrtError << "u, pow " << powLogSlope << "u |n log2 x| + "
      << powConstant << "u" << (powIntegerProducts ? ", integer n by products" : "");
    for (std::size_t k = 0; k < fallbacks.size(); ++k)
        d << (k == 0 ? "; undeclared, so the fallback 2^-11: " : ", ") << fallbacks[k];
    return d.str();
}

double KernelArithmetic::PowRelative(double x, float n) const {
    if (powIntegerProducts && powLogSlope == kPowSlope && powConstant == kPowConstant) return PowRelativeBound(x, n);
    if (const unsigned e = PowIntegerExponent(n); powIntegerProducts && e != 0)
        return (e - 1.0) * kFloatUnitRoundoff * (1 + e * kFloatUnitRoundoff);
    return (powLogSlope * std::abs(double(n) * std::log2(std::max(x, 1e-300))) + powConstant) * kFloatUnitRoundoff;
}

ErrorBudget::ErrorBudget(const Scene& scene, const std::vector<ScreenTriangle>& triangles,
                         std::shared_ptr<const ref::ShadowModel> shadows, KernelArithmetic arithmetic)
    : scene_(scene),
      screen_(triangles),
      world_(BuildWorldGeometry(scene)),
      camera_(MakeCameraTransform(scene.camera, scene.width, scene.height)),
      lights_(ExpandLights(scene.lights)),
      perspectiveInterpolation_(scene.render.interpolation == Interpolation::kPerspective && camera_.perspective),
      shadows_(std::move(shadows)),
      arithmetic_(std::move(arithmetic)) {
    lighting_ = {scene.ambient, &lights_, scene.render.specular};
    if (scene.render.shadows.method == ShadowMethod::kVolume) {
        // Step 13: a volume face's depth is a slot over window depths <= the deepest volume
        // vertex's, so M <= |z0| + |z1 - z0| + |z2 - z0| <= 5 zMax.
        volumeZError_ = kInterpolationRoundoffs * u * 5 * MaxVolumeWindowDepth(scene, world_, lights_);
    }

    // Gouraud: the bound of each world vertex's float colour, front and back lit (by slr's
    // own vertex lighting, whatever the span kernel).
    const KernelArithmetic slrArithmetic;
    std::vector<Vec3> vertexBoundFront, vertexBoundBack;
    std::vector<char> vertexAmbiguous;
    const bool gouraud = scene.render.shading == Shading::kGouraud;
    if (gouraud) {
        vertexBoundFront.resize(world_.positions.size());
        vertexBoundBack.resize(world_.positions.size());
        vertexAmbiguous.resize(world_.positions.size());
        for (std::size_t v = 0; v < world_.positions.size(); ++v) {
            const Vec3& p = world_.positions[v];
            const Vec3& n = world_.normals[v];
            const double pErr = u * glm::length(p);
            double vErr = 2 * u;
            if (camera_.perspective)
                vErr = 2 * (pErr + u * (glm::length(camera_.eye) + glm::length(p))) / glm::length(camera_.eye - p) +
                       slrArithmetic.NormalizeRoundoffs() * u;
            const Vec3 view = camera_.ViewVector(p);
            const Material& m = scene.materials[std::size_t(world_.vertexMaterial[v])];
            bool ambiguous = false;
            vertexBoundFront[v] = LightingBound(slrArithmetic, p, n, view, pErr, 2 * u, vErr, m, &ambiguous);
            vertexBoundBack[v] = LightingBound(slrArithmetic, p, -n, view, pErr, 2 * u, vErr, m, &ambiguous);
            vertexAmbiguous[v] = ambiguous;
        }
    }

    // Scanned polygons (step 2b), as the renderers drew them: with the reference's vertex
    // colours for Gouraud (the colour slot's magnitude).
    gouraudLightTerms_ = gouraud && scene.render.shadows.method != ShadowMethod::kNone;
    std::vector<ScreenPolygon> polygons;
    if (!world_.polygons.empty()) {
        std::vector<Vec3> front, back;
        VertexColours colours;
        ref::GouraudTerms terms;
        const ref::ShadingContext ctx = ref::MakeShadingContext(scene, camera_, lights_);
        if (gouraudLightTerms_) {
            terms = ref::LightVertexTerms(world_, ctx);
            colours = terms.Ambient(scene.render.twoSided, FlipsBackFaces(scene.render));
        } else if (gouraud) {
            ref::LightVertices(world_, ctx, &front, scene.render.twoSided ? &back : nullptr);
            colours = {&front, scene.render.twoSided ? &back : nullptr};
        }
        colours.negateBackNormals = FlipsBackFaces(scene.render);
        polygons = ProjectPolygons(camera_, world_, scene.render.cull, colours);
    }

    triangles_.resize(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const ScreenTriangle& tri = triangles[t];
        TriangleModel& tm = triangles_[t];
        const ScreenPolygon* polygon = polygons.empty() ? nullptr : ScannedPolygonOf(world_, polygons, tri.source);
        auto magnitude = [&](auto value) {
            if (polygon) {  // step 2b: M = the largest |vertex value| of the polygon
                double m = 0;
                for (const ScreenVertex& v : polygon->v) m = std::max(m, std::abs(value(v)));
                return m;
            }
            const double a0 = value(tri.v[0]);  // M = |a0| + |a1 - a0| + |a2 - a0|
            return std::abs(a0) + std::abs(value(tri.v[1]) - a0) + std::abs(value(tri.v[2]) - a0);
        };
        auto triangleMagnitude = [&](auto value) {
            const double a0 = value(tri.v[0]);
            return std::abs(a0) + std::abs(value(tri.v[1]) - a0) + std::abs(value(tri.v[2]) - a0);
        };
        auto weight = [&](const ScreenVertex& v) { return perspectiveInterpolation_ ? v.q : 1.0; };
        // (A polygon piece's depth is its own triangle's plane, stepped from the span's start:
        // step 2b's bound with M_z <= 4.04 of the triangle's M, below the 10 of step 2.)
        tm.zError = kInterpolationRoundoffs * u * triangleMagnitude([](const ScreenVertex& v) { return v.zWin; });
        tm.qMagnitude = magnitude([](const ScreenVertex& v) { return v.q; });
        for (int k = 0; k < 3; ++k) {
            tm.positionM[k] =
                magnitude([&](const ScreenVertex& v) { return v.varyings[kVaryingPosition + k] * weight(v); });
            tm.normalM[k] =
                magnitude([&](const ScreenVertex& v) { return v.varyings[kVaryingNormal + k] * weight(v); });
            tm.colourM[k] =
                magnitude([&](const ScreenVertex& v) { return v.varyings[kVaryingColour + k] * weight(v); });
        }
        if (gouraud) {
            const auto& source = world_.triangles[tri.source];
            // A scanned polygon's colour mixes all its vertices' (step 2b).
            const std::vector<std::uint32_t> corners =
                polygon ? world_.polygons[std::size_t(source.polygon)].v
                        : std::vector<std::uint32_t>(source.v.begin(), source.v.end());
            for (auto v : corners) {
                // With shadows the colour slot holds the ambient term alone (step 8's 2u).
                const Vec3 b = gouraudLightTerms_
                                   ? 2 * u * scene.ambient * scene.materials[std::size_t(world_.vertexMaterial[v])].ka
                               : tri.backFacing && scene.render.twoSided ? vertexBoundBack[v]
                                                                         : vertexBoundFront[v];
                for (int c = 0; c < 3; ++c) tm.gouraudVertexBound[c] = std::max(tm.gouraudVertexBound[c], b[c]);
                tm.gouraudAmbiguous |= vertexAmbiguous[v] != 0;
            }
        }
    }
    if (gouraudLightTerms_) ModelGouraudLightTerms(polygons);
}

ErrorBudget::TermBound ErrorBudget::LightTermBound(const KernelArithmetic& arithmetic, const LightSample& light,
                                                   const Vec3& p, const Vec3& n, const Vec3& v, double pErr,
                                                   double nErr, double vErr, const Material& material) const {
    TermBound out;
    const double normalizeRoundoffs = arithmetic.NormalizeRoundoffs();
    const double nDotV = glm::dot(n, v);
    const double nvErr = nErr + vErr + 4 * u;
    Vec3 toLight = light.toLight;
    double lErr = 2 * u, att = 1, attErr = 0;
    if (!light.directional) {
        const Vec3 d = light.position - p;
        const double r = glm::length(d);
        if (r == 0) return out;
        toLight = d / r;
        const double dErr = pErr + u * (2 * glm::length(light.position) + glm::length(p));
        lErr = std::min(2.0, 2 * dErr / r + normalizeRoundoffs * u);
        if (light.attenuation > 0) {
            const double rErr = dErr + normalizeRoundoffs * u * r;
            att = 1 / (r + light.attenuation);
            attErr = att * att * (rErr + u * (r + light.attenuation)) + arithmetic.divisionError * u * att;
        }
    }
    const double nDotL = glm::dot(n, toLight);
    const double nlErr = nErr + lErr + 4 * u;
    double base, baseErr;
    if (scene_.render.specular == SpecularModel::kPhong) {
        base = 2 * nDotL * nDotV - glm::dot(toLight, v);
        baseErr = 2 * nlErr + 2 * nvErr + (lErr + vErr + 4 * u) + 9 * u;
    } else {
        const Vec3 h = toLight + v;
        const double len = glm::length(h);
        base = len > 0 ? glm::dot(n, h) / len : 0.0;
        // (E + 6)u: the inverse square root of |L + V|^2 within E u, its dot product and sum 6u.
        baseErr = len > 1e-6 ? nErr + 2 * (lErr + vErr + 2 * u) / len + (arithmetic.invSqrtError + 6) * u : 2.0;
    }
    // The kernel's base is made of vectors each within lambda = normalizeRoundoffs u of unit
    // length (step 4): R.V = (1 + l)(1 + v)((1 + n)^2 2 (N.L)(N.V) - L.V) <= 1 + 6 lambda to
    // first order (|2 (N.L)(N.V)| <= 2), N.H <= 1 + 2 lambda, and their roundings (step 5) below
    // 16u: at most that however large the base's error, so the highlight at most that to the n,
    // times pow's own error.
    const double baseMax = 1 + 6 * normalizeRoundoffs * u + 16 * u;
    const double powRel = arithmetic.PowRelative(base, float(material.n));
    const double specCap = std::pow(baseMax, material.n) * (1 + arithmetic.PowRelative(1, float(material.n)));
    const double spec = PowUpper(base, material.n, specCap);
    const double specUpper = PowUpper(std::max(base, 0.0) + baseErr, material.n, specCap);
    // Results below float's smallest normal (2^-126): within 2^-125 (step 6).
    const double specErr = std::min(specUpper - spec + powRel * spec + 0x1p-125, specCap);
    out.counted = nDotL > 0 || std::abs(nDotL) <= nlErr;
    out.signAmbiguous = std::abs(nDotL) <= nlErr;
    for (int c = 0; c < 3; ++c) {
        const double ip = light.intensity[c], kd = material.kd[c], ks = material.ks[c];
        if (out.signAmbiguous) {
            // Step 9: the light may be on or off; allow the whole term.
            if (ip > 0 && (kd > 0 || ks > 0)) out.ambiguous = true;
            out.whole[c] = ip * (att + attErr) * (kd * (std::abs(nDotL) + nlErr) + ks * specUpper);
        } else if (nDotL > 0) {
            out.term[c] = att * ip * (kd * nDotL + ks * spec);
            out.termErr[c] =
                ip * (attErr * (kd * nDotL + ks * spec) + att * (kd * nlErr + ks * specErr)) + 8 * u * out.term[c];
        }
    }
    return out;
}

Vec3 ErrorBudget::LightingBound(const KernelArithmetic& arithmetic, const Vec3& p, const Vec3& n, const Vec3& v,
                                double pErr, double nErr, double vErr, const Material& material, bool* ambiguous,
                                const double* vis, const double* visAmbiguity, Vec3* shadowFlip,
                                Vec3* lightingFlip) const {
    Vec3 bound = 2 * u * scene_.ambient * material.ka;
    // Step 8: every light's fma rounds the running sum, which only grows (all terms >= 0), so
    // each lit light adds u of the final colour.
    Vec3 total = scene_.ambient * material.ka;
    int accumulated = 0;
    for (std::size_t li = 0; li < lights_.size(); ++li) {
        const double visible = vis ? vis[li] : 1.0, uncertain = visAmbiguity ? visAmbiguity[li] : 0.0;
        const TermBound t = LightTermBound(arithmetic, lights_[li], p, n, v, pErr, nErr, vErr, material);
        if (t.counted) ++accumulated;
        *ambiguous |= t.ambiguous;
        bound += t.whole;
        if (lightingFlip) *lightingFlip += t.whole;
        total += t.whole;
        // Step 13: the term scaled by the visibility, plus its uncertain fraction whole.
        bound += visible * t.termErr + uncertain * (t.term + t.termErr);
        if (shadowFlip) *shadowFlip += uncertain * (t.term + t.termErr);
        total += visible * t.term + uncertain * t.term;
    }
    for (int c = 0; c < 3; ++c) bound[c] += accumulated * u * total[c];
    return bound;
}

double ErrorBudget::SlotError(const TriangleModel& tm, double m, double value, double q) const {
    if (!perspectiveInterpolation_) return kInterpolationRoundoffs * u * m;
    return kInterpolationRoundoffs * u * m / q +
           std::abs(value) * (kInterpolationRoundoffs * u * tm.qMagnitude / q + (arithmetic_.divisionError + 1) * u);
}

void ErrorBudget::Visibility(std::uint32_t t, const ref::SampleVaryings& s, int i, int j, double pErr, const Vec3& n,
                             const Vec3& v, std::vector<double>& vis, std::vector<double>& visAmbiguity,
                             SampleBudget& out) const {
    const auto& source = world_.triangles[screen_[t].source];
    // Step 13's tolerance: a world distance for segment tests, a relative one for maps.
    double tolerance = kMapTolerance + (arithmetic_.divisionError - 1) * u;
    if (shadows_->method() != ShadowMethod::kMap) {
        const double footprint =
            camera_.perspective ? s.viewDepth * 2 * std::tan(glm::radians(scene_.camera.fovYDeg) / 2) / scene_.height
                                : scene_.camera.height / scene_.height;
        // The slant is the surface's own (its face normal): a boundary moved on screen moves
        // along the triangle's plane, whatever the interpolated normal says.
        tolerance = kShadowSnapPixels * footprint / std::max(std::abs(glm::dot(source.faceNormal, v)), 1e-3) + 2 * pErr;
        if (shadows_->method() == ShadowMethod::kVolume) {
            // Stencil counting compares a volume face's float depth with the scene's: both
            // errors, as a distance along the view ray.
            const double spread = ViewDepthSpread(s.viewDepth, triangles_[t].zError + volumeZError_);
            tolerance += camera_.perspective ? spread * glm::length(s.position - camera_.eye) / s.viewDepth : spread;
        }
    }
    vis.resize(lights_.size());
    visAmbiguity.resize(lights_.size());
    const Vec3 surface = ref::SurfacePoint(s, scene_.render.interpolation, camera_, i, j);
    shadows_->EvaluateWithAmbiguity({s.position, surface, n, screen_[t].source, source.receiver, i, j}, tolerance,
                                    vis.data(), visAmbiguity.data(), pErr);
    for (double a : visAmbiguity) out.shadowAmbiguous |= a > 0;
}

SampleBudget ErrorBudget::Colour(std::uint32_t t, const ref::SampleVaryings& s, int i, int j,
                                 const std::vector<double>* decided, Vec3* expected) const {
    const TriangleModel& tm = triangles_[t];
    SampleBudget out;
    const double q = camera_.perspective ? 1.0 / s.viewDepth : 1.0;
    auto slotError = [&](double m, double value) { return SlotError(tm, m, value, q); };
    Vec3 pErrV;
    for (int k = 0; k < 3; ++k) pErrV[k] = slotError(tm.positionM[k], s.position[k]);
    const double pErr = glm::length(pErrV);
    Vec3 v = camera_.ViewVector(s.position);
    double vErr = 2 * u;
    if (camera_.perspective) {
        const double dist = glm::length(camera_.eye - s.position);
        vErr = 2 * (pErr + u * (glm::length(camera_.eye) + glm::length(s.position))) / dist +
               arithmetic_.NormalizeRoundoffs() * u;
    }
    if (scene_.render.shading == Shading::kGouraud) {
        if (!gouraudLightTerms_) {
            for (int c = 0; c < 3; ++c)
                out.colour[c] =
                    tm.gouraudVertexBound[c] + slotError(tm.colourM[c], s.colour[c]) + u * std::abs(s.colour[c]);
            out.ambiguous = tm.gouraudAmbiguous;
            out.colourWithoutFlips = out.colour;
            return out;
        }
        std::vector<double> vis, visAmbiguity;
        if (decided) {
            vis = *decided, visAmbiguity.assign(vis.size(), 0.0);
            if (expected) {
                *expected = s.colour;
                for (std::size_t l = 0; l < vis.size(); ++l) *expected += vis[l] * s.lightColours[l];
            }
        } else {
            Visibility(t, s, i, j, pErr, s.normal, v, vis, visAmbiguity, out);
        }
        return GouraudWithShadows(t, s, q, vis, visAmbiguity, out);
    }
    const auto& source = world_.triangles[screen_[t].source];
    const Material& material = scene_.materials[std::size_t(source.material)];

    // Two-sided "facing": a back face's normals are negated (its interpolated normal already is).
    Vec3 n = screen_[t].backFacing && FlipsBackFaces(scene_.render) ? -source.faceNormal : source.faceNormal;
    double nErr = 2 * u;
    if (scene_.render.shading == Shading::kPhong) {
        Vec3 niErrV;
        for (int k = 0; k < 3; ++k) niErrV[k] = slotError(tm.normalM[k], s.normal[k]);
        const double niErr = glm::length(niErrV), len = glm::length(s.normal);
        if (len > 2 * niErr) {
            n = s.normal / len;
            nErr = 2 * niErr / len + arithmetic_.NormalizeRoundoffs() * u;
        } else {
            nErr = 2.0;  // the interpolated normal is lost in rounding: any direction
            out.ambiguous = true;
        }
    }
    bool ambiguous = false;
    if (FlipsPerSample(scene_.render) && glm::dot(n, v) < 0) n = -n;
    std::vector<double> vis, visAmbiguity;
    if (decided) {
        vis = *decided, visAmbiguity.assign(vis.size(), 0.0);
        if (expected) *expected = ref::Illuminate(lighting_, material, s.position, n, v, vis.data());
    } else if (shadows_) {
        Visibility(t, s, i, j, pErr, n, v, vis, visAmbiguity, out);
    }
    Vec3 shadowFlip(0), lightingFlip(0);
    Vec3 bound = LightingBound(arithmetic_, s.position, n, v, pErr, nErr, vErr, material, &ambiguous,
                               shadows_ ? vis.data() : nullptr, shadows_ ? visAmbiguity.data() : nullptr, &shadowFlip,
                               &lightingFlip);
    // Without the allowances for a decision taken the other way: a light's visibility (step
    // 13), its N.L sign or the lit side (step 9).
    const Vec3 withoutFlip = bound - shadowFlip - lightingFlip;
    if (FlipsPerSample(scene_.render) && std::abs(glm::dot(n, v)) <= nErr + vErr + 4 * u) {
        // Step 9: either side may be lit. Both sides see the same visibility (the segment to
        // the light starts at the point, whatever its normal), so the sides differ by their
        // lit terms; the other side's bound allows its uncertain visibility.
        ambiguous = true;
        const double* visibility = shadows_ ? vis.data() : nullptr;
        const Vec3 here = ref::Illuminate(lighting_, material, s.position, n, v, visibility);
        const Vec3 other = ref::Illuminate(lighting_, material, s.position, -n, v, visibility);
        const Vec3 otherBound =
            LightingBound(arithmetic_, s.position, -n, v, pErr, nErr, vErr, material, &ambiguous,
                          shadows_ ? vis.data() : nullptr, shadows_ ? visAmbiguity.data() : nullptr);
        for (int c = 0; c < 3; ++c) bound[c] = std::max(bound[c], std::abs(other[c] - here[c]) + otherBound[c]);
    }
    out.ambiguous |= ambiguous;
    for (int c = 0; c < 3; ++c) out.colour[c] = bound[c];
    out.colourWithoutFlips = withoutFlip;
    return out;
}

double ErrorBudget::ViewDepthSpread(double depth, double zErr) const {
    // Perspective d = B / (z_ndc - A) with B = -2fn/(f-n), so |d_err| <= 2 d^2 z_err / |B|;
    // orthographic d = n + (f - n) z, so |d_err| <= (f - n) z_err.
    const double n = scene_.camera.nearPlane, f = scene_.camera.farPlane;
    if (camera_.perspective) return 2 * depth * depth * zErr / (2 * f * n / (f - n));
    return (f - n) * zErr;
}

double ErrorBudget::ViewDepth(std::uint32_t t, double depth) const {
    // Step 12: the SIMD view depth comes from its window depth z (error zError).
    return ViewDepthSpread(depth, triangles_[t].zError) + 4 * u * depth;
}

double ErrorBudget::ExactWindowDepth(std::uint32_t t, int i, int j) const {
    ref::ScanlineWalker walker(screen_[t], Interpolation::kScreen, scene_.width, scene_.height);
    return walker.DirectValue(kInterpZWin, i, j);
}

ReferenceBounds::ReferenceBounds(const Scene& scene, const std::vector<ScreenTriangle>& triangles,
                                 std::shared_ptr<const ref::ShadowModel> shadows, KernelArithmetic arithmetic)
    : budget_(scene, triangles, std::move(shadows), std::move(arithmetic)),
      colour_(std::size_t(scene.width) * std::size_t(scene.height)),
      known_(colour_.size(), 0) {}

ReferenceBounds& BoundsByArithmetic::For(const KernelArithmetic& arithmetic) {
    for (auto& [a, b] : bounds_)
        if (a == arithmetic) return *b;
    bounds_.emplace_back(arithmetic, std::make_unique<ReferenceBounds>(scene_, triangles_, shadows_, arithmetic));
    return *bounds_.back().second;
}

KernelArithmetic ArithmeticOf(Target target) { return KernelArithmetic::Declared(Info(target).arithmetic); }

const SampleBudget& ReferenceBounds::Colour(std::size_t idx, std::uint32_t t, const ref::SampleVaryings& s, int i,
                                            int j) {
    if (!known_[idx]) {
        colour_[idx] = budget_.Colour(t, s, i, j);
        known_[idx] = 1;
    }
    return colour_[idx];
}

}  // namespace slr::simd
