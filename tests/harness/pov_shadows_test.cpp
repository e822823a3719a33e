// SPDX-License-Identifier: MIT
// POV-Ray's shadow rule (PovRayShadows) at points with known answers, and the per-sample
// comparison of a scene's shadow method with it (CompareShadowMasks), which must explain every
// difference on the bundled scenes and fail when the rule is given the wrong light.
#include "harness/povray/pov_shadows.h"

#include <string>

#include <gtest/gtest.h>

#include "harness/io/scene_io.h"
#include "reference/renderer.h"
#include "tests/common/scene_builders.h"

namespace slr::test {
namespace {

// A unit square occluder in the plane y = h over the origin, lit by a point light at y = 4.
WorldGeometry SquareAt(double h) {
    Scene scene;
    scene.materials.push_back(MakeMaterial(Vec3(0.1), Vec3(0.5), 0, 1));
    scene.objects.push_back(
        TrianglesObject({{-0.5, h, -0.5}, {0.5, h, -0.5}, {0.5, h, 0.5}, {-0.5, h, 0.5}}, {{0, 2, 1}, {0, 3, 2}}));
    return BuildWorldGeometry(scene);
}

LightSample PointLightAt(Vec3 p) {
    LightSample l;
    l.position = p;
    l.intensity = Vec3(1);
    return l;
}

TEST(PovRayShadowRule, KnownPoints) {
    const PovRayShadows pov(SquareAt(1), {PointLightAt({0, 4, 0})});
    EXPECT_EQ(pov.Visibility({0, 0, 0}, 0), 0.0);  // straight under the square
    // The shadow's edge on y = 0 is at x = 0.5 * 4 / 3 (similar triangles from the light).
    EXPECT_EQ(pov.Visibility({0.5 * 4 / 3 - 1e-3, 0, 0}, 0), 0.0);
    EXPECT_EQ(pov.Visibility({0.5 * 4 / 3 + 1e-3, 0, 0}, 0), 1.0);
    bool ambiguous = false;
    pov.Visibility({0.5 * 4 / 3 + 1e-3, 0, 0}, 0, 1e-2, &ambiguous);
    EXPECT_TRUE(ambiguous) << "an edge 1e-3 * 3/4 from the ray is within a 1e-2 tolerance";
    pov.Visibility({1.5, 0, 0}, 0, 1e-2, &ambiguous);
    EXPECT_FALSE(ambiguous);
}

TEST(PovRayShadowRule, IgnoresOccludersWithinTheRayTolerance) {
    const double t = PovRayShadows::kRayTolerance;
    // An occluder half the tolerance above the point does not count; twice the tolerance does.
    EXPECT_EQ(PovRayShadows(SquareAt(0.5 * t), {PointLightAt({0, 4, 0})}).Visibility({0, 0, 0}, 0), 1.0);
    EXPECT_EQ(PovRayShadows(SquareAt(2 * t), {PointLightAt({0, 4, 0})}).Visibility({0, 0, 0}, 0), 0.0);
    // Nor does one that close to the light.
    EXPECT_EQ(PovRayShadows(SquareAt(1), {PointLightAt({0, 1 + 0.5 * t, 0})}).Visibility({0, 0, 0}, 0), 1.0);
}

// The explanation "within POV-Ray's ray tolerance" counts what the reference counts: a hit
// beyond the reference's touching distance (1e-9 world units here), however long the ray. A
// directional light's ray here is about 13 units, so a cut-off at 1e-9 of the ray (as it was)
// took this occluder at 5e-9 for a touching surface, and the reference's shadow there went
// unexplained (the real-mesh suite's cow, a crease lit at a grazing angle).
TEST(PovRayShadowRule, HitsBeyondTheReferencesTouchingDistanceCountWhateverTheRaysLength) {
    LightSample sun;
    sun.directional = true;
    sun.toLight = {0, 1, 0};
    sun.intensity = Vec3(1);
    const PovRayShadows pov(SquareAt(5e-9), {sun});
    ASSERT_GT(pov.RayLength({0, 0, 0}, 0), 5e-9 / 1e-9);
    EXPECT_TRUE(pov.HitBetween({0, 0, 0}, 0, 0, PovRayShadows::kRayTolerance, 0xFFFFFFFFu));
    const PovRayShadows touching(SquareAt(0.5e-9), {sun});
    EXPECT_FALSE(touching.HitBetween({0, 0, 0}, 0, 0, PovRayShadows::kRayTolerance, 0xFFFFFFFFu));
}

struct Masks {
    ShadowMaskAgreement right, wrongLight;
};

// The scene's method against POV-Ray's rule, and against the rule given lights moved by 0.3.
Masks Compare(const Scene& scene) {
    ref::RenderOutputs out;
    out.wantSamples = true;
    const Image image = ref::Render(scene, &out);
    const WorldGeometry world = BuildWorldGeometry(scene);
    std::vector<LightSample> lights = ExpandLights(scene.lights);
    Masks m;
    m.right = CompareShadowMasks(scene, out, image, PovRayShadows(world, lights));
    for (LightSample& l : lights) {
        l.position += Vec3(0.3, 0, 0.3);
        l.toLight = glm::normalize(l.toLight + Vec3(0.3, 0, 0));
    }
    m.wrongLight = CompareShadowMasks(scene, out, image, PovRayShadows(world, lights));
    return m;
}

Scene Bundled(const std::string& name) { return LoadSceneFile(std::string(SLR_SOURCE_DIR) + "/scenes/" + name); }

Masks CompareBundled(const std::string& name, double bias = -1) {
    Scene scene = Bundled(name);
    if (bias >= 0) {  // that constant bias alone
        scene.render.shadows.bias = bias;
        scene.render.shadows.slopeBias = 0;
    }
    return Compare(scene);
}

TEST(ShadowMasks, VolumesAgreeWithPovRay) {
    const Masks m = CompareBundled("shadows_volume.json");
    EXPECT_TRUE(m.right.Passed()) << m.right.Summary();
    EXPECT_GT(m.right.samples, 10000u);
    // Volumes are exact: differences only where POV-Ray's tolerances decide.
    EXPECT_EQ(m.right.differ, m.right.boundary + m.right.window) << m.right.Summary();
    EXPECT_GT(m.wrongLight.unexplained, 100u) << m.wrongLight.Summary();
}

TEST(ShadowMasks, MapDifferencesLieInTheMapsUncertainty) {
    const Masks m = CompareBundled("shadows_map.json");
    EXPECT_TRUE(m.right.Passed()) << m.right.Summary();
    EXPECT_LT(m.right.mapBand, m.right.samples / 2) << "a band over most samples explains nothing";
    EXPECT_GT(m.wrongLight.unexplained, 100u) << m.wrongLight.Summary();
}

TEST(ShadowMasks, AcneIsExplainedByTheBiasBand) {
    // No bias: the ground shadows itself wherever the surface is tilted to the light (acne),
    // and every such difference lies where bias <= tan(theta) * reach.
    const Masks m = CompareBundled("shadows_map.json", 0);
    EXPECT_TRUE(m.right.Passed()) << m.right.Summary();
    EXPECT_GT(m.right.map, m.right.samples / 20) << "expected widespread acne: " << m.right.Summary();
}

TEST(ShadowMasks, PeterPanningOfTheSlopeBiasIsExplained) {
    // The largest slope bias with a wide filter: occluders' stored depths move back by up to
    // slope_bias (2 pcf + 1) kMaxShadowSlope texels, and ground just behind their feet is lit
    // where POV-Ray's ray is blocked, beyond what the constant bias and the filter explain.
    Scene scene = Bundled("shadows_map.json");
    scene.render.shadows.slopeBias = 16;
    scene.render.shadows.pcf = 2;
    const Masks m = Compare(scene);
    EXPECT_TRUE(m.right.Passed()) << m.right.Summary();
    EXPECT_GT(m.right.map, 0u) << m.right.Summary();
    EXPECT_LT(m.right.mapBand, m.right.samples / 2) << "a band over most samples explains nothing";
}

}  // namespace
}  // namespace slr::test
