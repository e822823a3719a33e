// SPDX-License-Identifier: MIT
// The error budget's steps (oracle/error_budget.h) against bounds computed by hand from the
// derivation, on scenes where every input of a step is known exactly.
#include "oracle/error_budget.h"

#include <vector>

#include <gtest/gtest.h>

#include "../common/scene_builders.h"
#include "core/vertex_stage.h"
#include "harness/io/scene_io.h"
#include "reference/renderer.h"
#include "reference/shadows.h"

namespace slr::simd {
namespace {

constexpr double u = 0x1p-24;

// An orthographic camera looking down -z at a triangle in the plane z = 0, facing it, so that
// the face normal N and the view vector V are both +z, exactly. One directional light.
Scene FacingTriangle(Vec3 lightTravels, SpecularModel specular, double exponent) {
    Scene scene;
    scene.width = scene.height = 32;
    scene.camera.projection = Projection::kOrthographic;
    scene.camera.eye = {0, 0, 5};
    scene.camera.height = 4;
    scene.ambient = {1, 0.5, 0.25};
    Light light;
    light.type = LightType::kDirectional;
    light.direction = lightTravels;
    light.intensity = {0.8, 0.6, 0.4};
    scene.lights = {light};
    scene.materials = {test::MakeMaterial({0.1, 0.2, 0.3}, {0.5, 0.4, 0.3}, 0.2, exponent)};
    scene.objects = {test::TrianglesObject({{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}}, {{0, 1, 2}})};
    scene.render.shading = Shading::kFlat;
    scene.render.specular = specular;
    return scene;
}

std::vector<ScreenTriangle> Screen(const Scene& scene) {
    return RunVertexStage(MakeCameraTransform(scene.camera, scene.width, scene.height), BuildWorldGeometry(scene),
                          Cull::kNone, {});
}

ref::SampleVaryings CentreSample() { return {Vec3(0, -0.25, 0), Vec3(0, 0, 1), Vec3(0), 5, {}}; }

// Steps 4-8 with L = N = V: every dot product is 1 and every input's error is known.
//   errors of the unit vectors (step 4): flat N and directional L rounded once, 2u each;
//   orthographic V = -forward, 2u.
//   N.L and N.V (step 5): 2u + 2u + 4u = 8u each.
//   Phong's R.V = 2 (N.L)(N.V) - L.V = 1: 2 (8u) + 2 (8u) + (2u + 2u + 4u) + 9u = 49u.
//   Blinn's N.H = 1 with |L + V| = 2: 2u + 2 (2u + 2u + 2u) / 2 + 15u = 23u.
//   pow with n = 1 (step 6): relative error 0; the base's error passes through, plus the
//   2^-125 allowed below float's normal range.
//   the light's term Ip (kd N.L + ks spec) (step 8): Ip (kd 8u + ks specErr) + 8u of the term;
//   the ambient term Ia ka, rounded once: 2u of it; one lit light's accumulation: u of the total.
Vec3 HandBound(const Scene& scene, double specBaseErr) {
    const Material& m = scene.materials[0];
    const Vec3 ip = scene.lights[0].intensity;
    Vec3 bound;
    for (int c = 0; c < 3; ++c) {
        const double ambient = scene.ambient[c] * m.ka[c];
        const double term = ip[c] * (m.kd[c] * 1 + m.ks[c] * 1);
        const double specErr = specBaseErr + 0x1p-125;
        bound[c] =
            2 * u * ambient + ip[c] * (m.kd[c] * 8 * u + m.ks[c] * specErr) + 8 * u * term + u * (ambient + term);
    }
    return bound;
}

TEST(ErrorBudget, LitHeadOnPhongMatchesTheHandDerivation) {
    const Scene scene = FacingTriangle({0, 0, -1}, SpecularModel::kPhong, 1);
    const std::vector<ScreenTriangle> screen = Screen(scene);
    ASSERT_EQ(screen.size(), 1u);
    const ErrorBudget budget(scene, screen);
    const SampleBudget b = budget.Colour(0, CentreSample(), 16, 16);
    const Vec3 expected = HandBound(scene, 49 * u);
    EXPECT_FALSE(b.ambiguous);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.colour[c], expected[c], 1e-6 * expected[c]) << "channel " << c;
}

TEST(ErrorBudget, LitHeadOnBlinnMatchesTheHandDerivation) {
    const Scene scene = FacingTriangle({0, 0, -1}, SpecularModel::kBlinn, 1);
    const std::vector<ScreenTriangle> screen = Screen(scene);
    ASSERT_EQ(screen.size(), 1u);
    const SampleBudget b = ErrorBudget(scene, screen).Colour(0, CentreSample(), 16, 16);
    const Vec3 expected = HandBound(scene, 23 * u);
    EXPECT_FALSE(b.ambiguous);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.colour[c], expected[c], 1e-6 * expected[c]) << "channel " << c;
}

// Step 9: a light grazing the surface (N.L = 0 exactly, within its 8u error) may be on or off in
// either renderer, so its whole term is allowed: Ip (kd (0 + 8u) + ks specUpper), where Phong's
// base 2 (N.L)(N.V) - L.V = 0 has error 49u and pow(49u, 1) = 49u; it counts as lit for the
// accumulation, and the sample is ambiguous.
TEST(ErrorBudget, AGrazingLightAllowsItsWholeTermAndIsAmbiguous) {
    const Scene scene = FacingTriangle({1, 0, 0}, SpecularModel::kPhong, 1);
    const std::vector<ScreenTriangle> screen = Screen(scene);
    const SampleBudget b = ErrorBudget(scene, screen).Colour(0, CentreSample(), 16, 16);
    EXPECT_TRUE(b.ambiguous);
    const Material& m = scene.materials[0];
    for (int c = 0; c < 3; ++c) {
        const double ambient = scene.ambient[c] * m.ka[c];
        const double whole = scene.lights[0].intensity[c] * (m.kd[c] * 8 * u + m.ks[c] * 49 * u);
        const double expected = 2 * u * ambient + whole + u * (ambient + whole);
        EXPECT_NEAR(b.colour[c], expected, 1e-6 * expected) << "channel " << c;
    }
}

// Step 9 with shadows: where two-sided lighting may light either side (N.V = 0 here: the
// sample's Phong normal is +x, V is +z), the other side's colour is allowed at the point's
// visibility, which is the same for both sides. Light A (from +x) lights this side and is
// shadowed by a wall at x = 2; light B (from -x, the same intensity) lights the other side,
// unshadowed. The reference's colour is the ambient term; the other side's is the ambient term
// plus B's Lambert term (its specular is pow(R.V = 0, 1) = 0), so the bound must allow
// Ip kd, plus rounding. Without the visibility both sides would be lit alike and the bound
// would be rounding only (found by the fuzzer: seed 45, case 42772).
TEST(ErrorBudget, AnEdgeOnTwoSidedSampleAllowsTheOtherSideAtItsVisibility) {
    Scene scene = FacingTriangle({-1, 0, 0}, SpecularModel::kPhong, 1);
    scene.render.shading = Shading::kPhong;
    scene.render.twoSided = true;
    scene.render.twoSidedByNormal = true;  // the per-sample rule (step 9's other side)
    scene.render.shadows.method = ShadowMethod::kVolume;
    Light fromMinusX = scene.lights[0];
    fromMinusX.direction = {1, 0, 0};
    scene.lights.push_back(fromMinusX);
    scene.objects.push_back(test::TrianglesObject({{2, -10, -10}, {2, 10, -10}, {2, 0, 10}}, {{0, 1, 2}}));
    const WorldGeometry world = BuildWorldGeometry(scene);
    const std::vector<LightSample> lights = ExpandLights(scene.lights);
    const std::shared_ptr<const ref::ShadowModel> shadows = ref::ShadowModel::Create(scene, world, lights);
    const std::vector<ScreenTriangle> screen = Screen(scene);
    ASSERT_EQ(screen.size(), 1u);  // the wall is seen edge-on: degenerate on screen
    ref::SampleVaryings sample = CentreSample();
    sample.normal = {1, 0, 0};
    const SampleBudget b = ErrorBudget(scene, screen, shadows).Colour(0, sample, 16, 16);
    EXPECT_TRUE(b.ambiguous);
    const Material& m = scene.materials[0];
    for (int c = 0; c < 3; ++c) {
        const double otherSide = lights[1].intensity[c] * m.kd[c];
        EXPECT_GE(b.colour[c], otherSide) << "channel " << c;
        EXPECT_LE(b.colour[c], otherSide * (1 + 1e-5)) << "channel " << c;
    }
}

// Step 13's slant is the triangle's own. The fuzzer's case (seed 53, case 42672): two
// coincident triangles, a sliver seen almost edge-on (F.V = 0.014) whose vertex normals face
// the eye; at pixel (31, 65) the stencil volume of one twin starts on the other's surface, so
// its decision there is within float reach. Divided by the interpolated N.V the tolerance
// was 4e-4, short of the 9e-4 from the sample's point to the twins; by F.V it reaches them.
TEST(ErrorBudget, AnEdgeOnSliversShadowToleranceIsItsFacesNotItsNormals) {
    const Scene scene = LoadSceneFile(std::string(SLR_SOURCE_DIR) +
                                      "/tests/data/fuzz_regressions/coincident_pair_edge_under_volumes.json");
    ref::RenderOutputs out;
    out.wantSamples = true;
    const Image image = ref::Render(scene, &out);
    const WorldGeometry world = BuildWorldGeometry(scene);
    const std::shared_ptr<const ref::ShadowModel> shadows =
        ref::ShadowModel::Create(scene, world, ExpandLights(scene.lights));
    const std::size_t idx = image.Index(31, 65);
    ASSERT_NE(image.triangle[idx], kNoTriangle);
    const SampleBudget b =
        ErrorBudget(scene, out.triangles, shadows).Colour(image.triangle[idx], out.samples[idx], 31, 65);
    EXPECT_TRUE(b.shadowAmbiguous);
    // The light's whole term is allowed there: the reference lights the sample, and the SIMD
    // renderer's ambient-only colour (0.0291 in red) must be within the bound.
    EXPECT_GE(b.colour[0], image.rgb[3 * idx] - 0.0291022);
}

// A light behind the surface (N.L = -1, far beyond its error) adds nothing: the bound is the
// ambient term's alone.
TEST(ErrorBudget, ALightBehindTheSurfaceAddsNothing) {
    const Scene scene = FacingTriangle({0, 0, 1}, SpecularModel::kPhong, 1);
    Scene oneSided = scene;
    oneSided.render.twoSided = false;  // (two-sided lighting would not flip N: N.V = 1)
    const SampleBudget b = ErrorBudget(oneSided, Screen(oneSided)).Colour(0, CentreSample(), 16, 16);
    EXPECT_FALSE(b.ambiguous);
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(b.colour[c], 2 * u * scene.ambient[c] * scene.materials[0].ka[c]);
}

// Steps 2 and 11: window depth is a slot, |z_err| <= 10u (|z0| + |z1 - z0| + |z2 - z0|).
TEST(ErrorBudget, WindowDepthIsBoundedAsASlot) {
    Scene scene = FacingTriangle({0, 0, -1}, SpecularModel::kPhong, 1);
    scene.objects = {test::TrianglesObject({{-1, -1, 0.5}, {1, -1, -1}, {0, 1, 2}}, {{0, 1, 2}})};
    const std::vector<ScreenTriangle> screen = Screen(scene);
    ASSERT_EQ(screen.size(), 1u);
    const auto& v = screen[0].v;
    const double m = std::abs(v[0].zWin) + std::abs(v[1].zWin - v[0].zWin) + std::abs(v[2].zWin - v[0].zWin);
    EXPECT_GT(std::abs(v[1].zWin - v[0].zWin), 0.01);  // a tilted triangle: all three terms count
    EXPECT_DOUBLE_EQ(ErrorBudget(scene, screen).WindowDepth(0), 10 * u * m);
}

// Step 12: view depth from window depth. Perspective d = B / (z_ndc - A), B = -2fn / (f - n),
// z_ndc = 2 z - 1: |d_err| <= 2 d^2 z_err / |B|. With n = 1, f = 3: |B| = 3. Orthographic
// d = n + (f - n) z: (f - n) z_err.
TEST(ErrorBudget, ViewDepthSpreadFollowsTheProjection) {
    Scene scene = FacingTriangle({0, 0, -1}, SpecularModel::kPhong, 1);
    scene.camera.nearPlane = 1, scene.camera.farPlane = 3;
    EXPECT_DOUBLE_EQ(ErrorBudget(scene, Screen(scene)).ViewDepthSpread(2, 1e-6), 2 * 1e-6);
    scene.camera.projection = Projection::kPerspective;
    EXPECT_DOUBLE_EQ(ErrorBudget(scene, Screen(scene)).ViewDepthSpread(2, 1e-6), 2 * 4 * 1e-6 / 3);
}

// Step 6: pow's relative error.
TEST(ErrorBudget, PowBoundsFollowTheExponent) {
    EXPECT_EQ(PowRelativeBound(0.5, 1), 0);                           // x^1: no product
    EXPECT_DOUBLE_EQ(PowRelativeBound(0.5, 8), 7 * u * (1 + 8 * u));  // seven products
    // exp2(n log2 x), n = 2.5, log2 0.5 = -1: (5 |n log2 x| + 6) u.
    EXPECT_DOUBLE_EQ(PowRelativeBound(0.5, 2.5f), (5 * 2.5 + 6) * u);
}

}  // namespace
}  // namespace slr::simd
