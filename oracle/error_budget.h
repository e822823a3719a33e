// SPDX-License-Identifier: MIT
// How far the float32 SIMD renderer may be from the double-precision reference, and the check.
//
// The bound is derived, not fitted: it follows the kernel's operation sequence
// (simd/span_kernel_impl.h) and float32 rounding (unit roundoff u = 2^-24), evaluated per sample
// with the reference's exact values at that sample. The derivation, step by step:
//
//  1. Barycentrics. b = fma(t, db, b0) with b0, db computed in double over the interpolation
//     positions and rounded once; at covered samples |b0|, |t db|, |b| <= 1.01 (vertex_stage.h,
//     kMinExactAltitude), so |b_err| <= 3.03u with FMA and 4.04u without (sse2/sse4.2 evaluate
//     xsimd::fma as a multiply and an add).
//  2. Slots. A = fma(b1, d1, fma(b2, d2, a0)) with a0, d1, d2 rounded once: with
//     M = |a0| + |d1| + |d2|, |A_err| <= 4.04u (|d1| + |d2|) + 5.05u M <= kInterpolationRoundoffs u
//     M.
// 2b. Scanned polygons (core/polygon_scan.h): a span's slots are A = fma(k, d1, a0) at its k-th
//     sample (b1 = k exactly, b2 = 0), with a0 = I_s at its first sample and d1 = dI per pixel
//     made in double by the same rows as the reference's and rounded once. Covered samples lie
//     in the snapped convex outline, so between the row's crossings: a0 and A are convex
//     combinations of the polygon's vertex values, and k |d1| <= |I_b - I_a|. With
//     M = max |vertex value|: |A_err| <= u |a0| + u k |d1| (d1's rounding) + u |A| (the fma)
//     <= 4u M, 6u M where the multiply and add round apart (sse2): within kInterpolationRoundoffs
//     u M. Depth stays the fan triangle's plane (a0 = z at the first sample, d1 = dz/dx):
//     |a0| <= 1.01 M, k |d1| <= 2.02 M of the triangle's M, so <= 6.1u M (sse2) as well.
//     Gouraud: the colour mixes every vertex of the polygon, so its worst vertex bound.
//  3. Perspective. w = 1/q (q itself a slot, division within D u: correctly rounded, D = 1, in
//     slr's kernel), A = slot * w: |A_err| <= 10u M_A / q + |A| (10u M_q / q + (D + 1) u).
//  4. Unit vectors. normalize(x) = x * invsqrt(x.x), invsqrt by the hardware estimate and one
//     Newton step (<= 9u; neon64's coarser estimate gets a frsqrts step first: simd/kernel/
//     lanes.h), the dot product 3u (halved by the square root),
//     the product u: |err| <= 2 |x_err| / |x| + kNormalizeRoundoffs u (12 = 9 + 1.5 + 1,
//     rounded up; a kernel that declares its invsqrt within E u: E + 2.5 rounded up).
//     N (Phong) from the interpolated normal, L from light position - P, V from eye - P;
//     r = r^2 * invsqrt(r^2) has relative error <= kNormalizeRoundoffs u as well.
//  5. Dot products of unit vectors: |err(a.b)| <= |a_err| + |b_err| + 4u.
//     R.V = 2 (N.L)(N.V) - L.V: 2 err(N.L) + 2 err(N.V) + err(L.V) + 9u.
//     N.H = N.(L+V) * invsqrt(|L+V|^2): err(N) + 2 (err(L) + err(V) + 2u) / |L+V| + (E + 6)u
//     (the inverse square root's E u, 15u in all for slr's E = 9).
//  6. pow(x, n), 0 for x <= 0 (slr's kernel; another declares its own slope and constant,
//     KernelArithmetic). Integer n (PowIntegerExponent) by binary exponentiation: each
//     product adds u to its factors' relative errors and x^n expands to n - 1 products, so
//     the relative error is <= (1 + u)^(n-1) - 1 <= (n - 1) u (1 + n u). Other n by
//     exp2(n log2 x) with the kernel's own log2 (|err| <= 6u |log2 x|) and exp2 (relative
//     3.5u + ln 2 |y_err|): relative error <= (5 |n log2 x| + 6) u. Both asserted by
//     tests/simd/pow_test.cpp on every target (PowRelativeBound); the base error dx adds
//     (x + dx)^n - x^n (n >= 1, convex); results below 2^-126 are within 2^-125 absolute
//     (flushed to 0 by exp2, gradual underflow in the products).
//  7. Attenuation 1/(r + l): att^2 (r_err + u (r + l)) + D u att (the division, step 3's D);
//     r_err <= P_err + 6u r.
//  8. Accumulation: each lit light's fma rounds the running sum, which only grows (every term
//     is >= 0), so it adds u of the final colour; inputs (kd, ks, Ip) are rounded once: 8u of
//     a light's term itself; the ambient term Ia ka, made in double and rounded once, is
//     allowed 2u of itself.
//  9. Discontinuities: where |N.L| <= its error, the light may be on or off in either renderer,
//     so its whole term is allowed; where two-sided lighting flips N and |N.V| <= its error,
//     either side is allowed (each at the sample's visibility, step 13: the segment to a light
//     does not depend on the normal). Such samples are counted as ambiguous (and still checked against
//     the widened bound).
// 10. Gouraud: the vertex colours are lit by the kernel's own lighting function
//     (simd/kernel/lighting.h, through VertexLightingKernel: the arithmetic of a Phong sample)
//     from exact inputs rounded once to float (position u |P|, normal 2u, V as step 4), so
//     each vertex's bound is steps 4-9 at that vertex; the pixel bound is the worst of the
//     source triangle's vertex bounds plus step 2/3 for the interpolated colour.
// 10b. Gouraud with shadows: the ambient term and each light sample's term are slots of their
//     own (each lit at the vertices by slr's vertex lighting given that light alone: steps 4-9
//     for the one light, plus u for the fma that adds it to 0). A sample's colour is
//     A_ambient + sum over l of vis_l A_l, each A within its worst vertex bound plus step 2/3;
//     vis_l the reference's where certain (a plane's 0 or 1 exactly, a PCF fraction within the
//     division's D u) and the whole term for its uncertain fraction (step 13); each fma into
//     the running sum adds u of the final colour (step 8). oracle/gouraud_budget.cpp.
// 11. Depth: window depth z is a slot (step 2); two triangles whose exact depths at a sample
//     differ by less than the sum of their bounds may win in either order: ambiguous, counted.
// 12. View depth (EXR Z) is derived from the stored window depth, inverting the projection's
//     depth mapping (ViewDepth).
// 13. Shadows: each light's term is scaled by the reference's visibility at the sample; where
//     the reference finds that visibility within float32 reach of flipping (ref::ShadowModel::
//     EvaluateWithAmbiguity, with the tolerance below), the whole term is allowed for that
//     fraction: ambiguous, counted. Segment methods (volume, projected): the SIMD renderer
//     rasterises volume faces and projected polygons over vertices snapped by <= 1/512 px, so a
//     shadow boundary moves by <= 1/256 px on screen: kShadowSnapPixels pixel footprints at the
//     sample, divided by |F.V| for a receiver seen at a slant (F its face normal: the boundary
//     moves along the triangle's plane; an interpolated normal may face the eye where the
//     triangle is edge-on), plus the position error. Volumes
//     also compare depths: the scene's and a volume face's window-depth errors (a slot over
//     window depths up to the deepest volume vertex's) as a distance along the view ray; a
//     point that close to another triangle may count as in its volume or not (NearPoint). Maps:
//     the lookup's texel coordinate and depth are float32 (64u relative, kMapTolerance, plus
//     the division's D - 1 beyond a correctly rounded one), and
//     the kernel's shading position is off by the position error (steps 2-3), which moves the
//     texel coordinate by its texels per world unit and the depth by itself; near a cube
//     face's edge, the face may differ.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/geometry.h"
#include "core/image.h"
#include "core/polygon_scan.h"
#include "core/vertex_stage.h"
#include "reference/renderer.h"
#include "reference/shadows.h"
#include "simd/dispatch.h"
#include "simd/span_kernel.h"
#include "slr/kernel_abi.h"

namespace slr::simd {

inline constexpr double kFloatUnitRoundoff = 0x1p-24;
inline constexpr double kInterpolationRoundoffs = 10;  // step 2 (9.09, rounded up)
inline constexpr double kNormalizeRoundoffs = 12;      // step 4
// Step 6: pow's relative error at x > 0 (results >= 2^-126): (n - 1) u (1 + n u) for an integer
// n, (kPowSlope |n log2 x| + kPowConstant) u for any other.
inline constexpr double kPowSlope = 5, kPowConstant = 6;
inline double PowRelativeBound(double x, float n) {
    if (const unsigned e = PowIntegerExponent(n); e != 0)
        return (e - 1.0) * kFloatUnitRoundoff * (1 + e * kFloatUnitRoundoff);
    return (kPowSlope * std::abs(double(n) * std::log2(std::max(x, 1e-300))) + kPowConstant) * kFloatUnitRoundoff;
}
inline constexpr double kShadowSnapPixels = 2.0 / 256;  // step 13 (twice the 1/256: both renderers' margins)
inline constexpr double kMapTolerance = 64 * 0x1p-24;   // step 13

// The kernel's arithmetic where the bound depends on it (steps 3, 4, 6, 13), in units of u: by
// default slr's own kernel's; a kernel library's as it declares it (slr_kernel_arithmetic,
// include/slr/kernel_abi.h), with the ABI's conservative fallback for what it leaves
// undeclared: 2^-11 relative (x86's unrefined estimates are within 1.5 2^-12), = 2^13 u.
inline constexpr double kUndeclaredArithmeticError = 0x1p-11 / 0x1p-24;
struct KernelArithmetic {
    double divisionError = 1;                                    // step 3 (D)
    double invSqrtError = 9;                                     // step 4 (E)
    double powLogSlope = kPowSlope, powConstant = kPowConstant;  // step 6, non-integer n
    bool powIntegerProducts = true;                              // step 6: integer n by binary exponentiation
    std::vector<std::string> fallbacks;                          // what the kernel left undeclared (for the report)

    // From a declaration; fields left 0 take kUndeclaredArithmeticError and are named in fallbacks.
    static KernelArithmetic Declared(const slr_kernel_arithmetic& declared);
    double NormalizeRoundoffs() const { return std::ceil(invSqrtError + 2.5); }  // step 4
    // "division 1u, 1/sqrt 9u, pow 5u |n log2 x| + 6u, integer n by products", and the
    // undeclared fields that took the fallback: what reports say of a library's budget.
    std::string Description() const;
    double PowRelative(double x, float n) const;  // step 6
    bool operator==(const KernelArithmetic& o) const {
        return divisionError == o.divisionError && invSqrtError == o.invSqrtError && powLogSlope == o.powLogSlope &&
               powConstant == o.powConstant && powIntegerProducts == o.powIntegerProducts;
    }
};
// A target's, as it declares it (TargetInfo::arithmetic: slr's own targets' too).
KernelArithmetic ArithmeticOf(Target target);

struct SampleBudget {
    Vec3 colour{0};                // bound on |simd - reference| per channel, linear units
    bool ambiguous = false;        // a discontinuity lies within the error (step 9)
    bool shadowAmbiguous = false;  // a light's visibility lies within the error (step 13)
    // The bound without the allowances for a decision taken the other way (a light's
    // visibility, step 13; its N.L sign or the lit side, step 9): a sample whose error is
    // beyond it (and within colour) took a different decision than the reference's, since
    // nothing else the budget allows explains that error. = colour where nothing is ambiguous.
    Vec3 colourWithoutFlips{0};
};

// Scope: the per-sample bound for one scene and one set of screen triangles.
class ErrorBudget {
public:
    // shadows: the reference's shadow model (ref::RenderOutputs::shadows), for scenes with them.
    // arithmetic: the span kernel's (Gouraud's vertex colours are lit by slr's own, always).
    ErrorBudget(const Scene& scene, const std::vector<ScreenTriangle>& triangles,
                std::shared_ptr<const ref::ShadowModel> shadows = nullptr, KernelArithmetic arithmetic = {});

    // Bound for the sample of triangle `t` at pixel (i, j), where the reference computed `s`.
    // decided: each light sample's visibility (ExpandLights' order) as the SIMD renderer must
    // have taken it, instead of the reference's with its uncertainty (the stencil oracle);
    // expected then receives the reference's colour at the sample under those visibilities.
    SampleBudget Colour(std::uint32_t t, const ref::SampleVaryings& s, int i = 0, int j = 0,
                        const std::vector<double>* decided = nullptr, Vec3* expected = nullptr) const;
    // Bound on |z_simd - z| of triangle t's window depth at any of its samples.
    double WindowDepth(std::uint32_t t) const { return triangles_[t].zError; }
    // Bound on the view depth error (EXR Z) at a sample of triangle t with view depth d.
    double ViewDepth(std::uint32_t t, double depth) const;
    double ViewDepthSpread(double depth, double windowDepthError) const;  // step 12
    // Exact window depth of triangle t at the centre of pixel (i, j): the plane through its
    // snapped vertices.
    double ExactWindowDepth(std::uint32_t t, int i, int j) const;

private:
    struct TriangleModel {
        double zError = 0;
        double qMagnitude = 0;                                    // M_q
        std::array<double, 3> positionM{}, normalM{}, colourM{};  // M per component (premultiplied)
        double gouraudVertexBound[3] = {0, 0, 0};                 // worst vertex colour bound, per channel
        bool gouraudAmbiguous = false;
    };
    // Step 2/3's bound on a slot of magnitude m (premultiplied) whose value is `value`, at q.
    double SlotError(const TriangleModel& tm, double m, double value, double q) const;
    // Step 13: the reference's visibility of each light sample at the sample, and the fraction
    // of it within float32 reach of flipping (sets out.shadowAmbiguous).
    void Visibility(std::uint32_t t, const ref::SampleVaryings& s, int i, int j, double pErr, const Vec3& n,
                    const Vec3& v, std::vector<double>& vis, std::vector<double>& visAmbiguity,
                    SampleBudget& out) const;
    // Gouraud with shadows (step 10b, oracle/gouraud_budget.cpp): the model of each light's
    // interpolated term, made once, and a sample's bound.
    void ModelGouraudLightTerms(const std::vector<ScreenPolygon>& polygons);
    SampleBudget GouraudWithShadows(std::uint32_t t, const ref::SampleVaryings& s, double q,
                                    const std::vector<double>& vis, const std::vector<double>& visAmbiguity,
                                    SampleBudget out) const;
    // One light sample's term at a point (steps 4-7, 9): its value and bound where N.L is
    // surely > 0; where the sign of N.L is within its error, the whole term the light may add.
    struct TermBound {
        Vec3 term{0}, termErr{0}, whole{0};
        bool counted = false;        // it may add to the sum (step 8's count)
        bool signAmbiguous = false;  // N.L within its error (step 9)
        bool ambiguous = false;      // ... and the term is not 0
    };
    TermBound LightTermBound(const KernelArithmetic& arithmetic, const LightSample& light, const Vec3& p, const Vec3& n,
                             const Vec3& v, double pErr, double nErr, double vErr, const Material& material) const;
    // vis and visAmbiguity: per light sample (null: all visible, certain).
    // shadowFlip and lightingFlip (both or neither), if given, receive the parts of the bound
    // that allow an uncertain visibility (step 13) and an uncertain N.L sign (step 9) their
    // whole terms.
    Vec3 LightingBound(const KernelArithmetic& arithmetic, const Vec3& p, const Vec3& n, const Vec3& v, double pErr,
                       double nErr, double vErr, const Material& material, bool* ambiguous, const double* vis = nullptr,
                       const double* visAmbiguity = nullptr, Vec3* shadowFlip = nullptr,
                       Vec3* lightingFlip = nullptr) const;

    const Scene& scene_;
    const std::vector<ScreenTriangle>& screen_;
    WorldGeometry world_;
    CameraTransform camera_;
    std::vector<LightSample> lights_;
    ref::LightingModel lighting_;
    bool perspectiveInterpolation_;
    std::vector<TriangleModel> triangles_;
    std::shared_ptr<const ref::ShadowModel> shadows_;
    KernelArithmetic arithmetic_;
    double volumeZError_ = 0;  // window-depth error of a shadow-volume face (step 13)
    // Gouraud with shadows: per triangle and light sample (ExpandLights' order), per channel,
    // the worst vertex bound of the light's term and the term's slot magnitude.
    bool gouraudLightTerms_ = false;
    std::vector<double> lightVertexBound_, lightM_;
};

// The outcome of comparing a SIMD frame with the reference frame of the same scene.
struct Agreement {
    std::size_t pixels = 0, covered = 0;
    std::size_t coverageMismatches = 0;  // covered in one, not in the other, beyond ambiguity
    std::size_t depthAmbiguous = 0;      // different winners within the depth error
    // Where (pixel indices): a caller with the SIMD renderer's own depths there decides them
    // exactly (the fuzzer's depth-test oracle).
    std::vector<std::size_t> depthAmbiguousPixels;
    std::vector<std::size_t> shadowAmbiguousPixels;  // likewise, for the stencil oracle
    std::size_t depthMismatches = 0;                 // different winners beyond it
    std::size_t colourAmbiguous = 0;                 // step 9 samples (checked with the widened bound)
    std::size_t shadowAmbiguous = 0;                 // step 13 samples (likewise)
    // Decision flips: ambiguous samples whose error is beyond the bound without the flip
    // allowances (SampleBudget::colourWithoutFlips): the SIMD renderer took a light's
    // visibility (shadow, step 13) or its N.L sign or lit side (lighting, step 9) the other way
    // from the reference. Within the budget, yet their own class: maxErrorOverBound leaves them
    // out, so that it reads as the colour budget's use, not as a light switched.
    std::size_t shadowFlips = 0, lightingFlips = 0;
    double maxFlipError = 0;         // largest |simd - reference| at a flip
    std::size_t colourFailures = 0;  // a channel beyond its bound
    std::size_t viewDepthFailures = 0;
    double maxAbsError = 0;        // largest |simd - reference| over compared channels
    double maxErrorOverBound = 0;  // largest |simd - reference| / bound
    // The first failure, for messages and reducers.
    int failX = -1, failY = -1, failChannel = -1;
    double failSimd = 0, failReference = 0, failBound = 0;
    std::string failKind;

    bool Passed() const {
        return coverageMismatches == 0 && depthMismatches == 0 && colourFailures == 0 && viewDepthFailures == 0;
    }
    std::string Summary() const;
};

// The target-independent half of the comparison, built once per reference frame and shared by
// every target's: the error budget and each covered sample's bound (computed on first use).
class ReferenceBounds {
public:
    ReferenceBounds(const Scene& scene, const std::vector<ScreenTriangle>& triangles,
                    std::shared_ptr<const ref::ShadowModel> shadows = nullptr, KernelArithmetic arithmetic = {});
    const ErrorBudget& Budget() const { return budget_; }
    // The bound of the reference's sample at pixel index idx = (i, j), lying on triangle t.
    const SampleBudget& Colour(std::size_t idx, std::uint32_t t, const ref::SampleVaryings& s, int i, int j);

private:
    ErrorBudget budget_;
    std::vector<SampleBudget> colour_;
    std::vector<char> known_;
};

// ReferenceBounds per kernel arithmetic, each made on first use: the targets of one reference
// frame that declare the same arithmetic share one (slr's own targets all do).
class BoundsByArithmetic {
public:
    BoundsByArithmetic(const Scene& scene, const std::vector<ScreenTriangle>& triangles,
                       std::shared_ptr<const ref::ShadowModel> shadows)
        : scene_(scene), triangles_(triangles), shadows_(std::move(shadows)) {}
    ReferenceBounds& For(const KernelArithmetic& arithmetic);

private:
    const Scene& scene_;
    const std::vector<ScreenTriangle>& triangles_;
    std::shared_ptr<const ref::ShadowModel> shadows_;
    std::vector<std::pair<KernelArithmetic, std::unique_ptr<ReferenceBounds>>> bounds_;
};

// Compares the frames pixel by pixel. `samples` is the reference's per-pixel record (from
// ref::Render's sample output); `triangles` the shared vertex stage's output both used.
// ratio, if given, receives per pixel the largest |simd - reference| / bound over its channels
// (2 where coverage or the depth outcome differs beyond ambiguity), for the report's heat map.
Agreement CompareToReference(const Scene& scene, const std::vector<ScreenTriangle>& triangles, const Image& reference,
                             const std::vector<ref::SampleVaryings>& samples, const Image& simd,
                             std::vector<double>* ratio = nullptr,
                             std::shared_ptr<const ref::ShadowModel> shadows = nullptr);
// The same with the bounds shared across targets (bounds: of this reference frame).
Agreement CompareToReference(const Scene& scene, const std::vector<ScreenTriangle>& triangles, const Image& reference,
                             const std::vector<ref::SampleVaryings>& samples, const Image& simd,
                             ReferenceBounds& bounds, std::vector<double>* ratio = nullptr);

}  // namespace slr::simd
