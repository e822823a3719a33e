// SPDX-License-Identifier: MIT
// Shadow-map acne: a ground quad and a tetrahedron under one point light, the map against the
// exact (volume) shadows of the same scene. Away from the exact shadow's boundary, no pixel may
// be darker with the map than without it; without the slope bias, some are.
#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "harness/io/scene_io.h"
#include "reference/renderer.h"
#include "tests/common/scene_builders.h"

namespace slr::test {
namespace {

Scene GroundAndTetrahedron(ShadowMethod method, double slopeBias) {
    Scene s = PerspectiveScene(160, 120, {0, 3, 6}, 60, {0.1, 0.1, 0.1});
    Light light;
    light.position = {1.5, 2, 1};
    s.lights = {light};
    s.materials = {MakeMaterial({1, 1, 1}, {0.8, 0.8, 0.8}, 0, 1)};
    s.objects = {
        TrianglesObject({{-6, 0, -6}, {6, 0, -6}, {6, 0, 6}, {-6, 0, 6}}, {{0, 2, 1}, {0, 3, 2}}, NormalMode::kFace),
        TrianglesObject({{-0.5, 0.4, -0.4}, {0.5, 0.4, -0.4}, {0, 0.4, 0.5}, {0, 1.1, 0}},
                        {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}}, NormalMode::kFace)};
    s.render.shading = Shading::kFlat;
    s.render.shadows.method = method;
    s.render.shadows.mapSize = 2048;
    s.render.shadows.slopeBias = slopeBias;
    return s;
}

// Pixels of a map-shadowed scene that the exact shadows light (with every pixel within 2 of
// them lit too) and the map darkens.
int AcnePixels(const Scene& mapScene) {
    Scene exactScene = mapScene, unshadowedScene = mapScene;
    exactScene.render.shadows.method = ShadowMethod::kVolume;
    unshadowedScene.render.shadows.method = ShadowMethod::kNone;
    const Image exact = ref::Render(exactScene);
    const Image unshadowed = ref::Render(unshadowedScene);
    const Image map = ref::Render(mapScene);
    auto lit = [&](int i, int j) {
        const std::size_t k = 3 * exact.Index(i, j);
        return exact.rgb[k] == unshadowed.rgb[k];
    };
    int acne = 0;
    for (int j = 2; j < exact.height - 2; ++j)
        for (int i = 2; i < exact.width - 2; ++i) {
            bool clear = true;
            for (int dj = -2; dj <= 2 && clear; ++dj)
                for (int di = -2; di <= 2 && clear; ++di) clear = lit(i + di, j + dj);
            const std::size_t k = 3 * exact.Index(i, j);
            acne += clear && map.rgb[k] < exact.rgb[k] - 1e-9;
        }
    return acne;
}

int AcnePixels(double slopeBias) { return AcnePixels(GroundAndTetrahedron(ShadowMethod::kMap, slopeBias)); }

TEST(ShadowMapAcne, TheDefaultSlopeBiasLeavesAPlainSceneClean) { EXPECT_EQ(AcnePixels(ShadowSettings{}.slopeBias), 0); }

// The bundled map scenes, with and without the slope bias: without it shadows_map.json (a
// sphere and boxes on a ground, map 1024, pcf 1) has 1325 acne pixels and the cow 2; with the
// default, the cow none and shadows_map.json 43 (when written), never more. Those 43 are not
// the ground's acne: 6 are ground just past the shadow of the box's far top edge, whose
// boundary the box itself hides from the camera (the PCF tap a texel over is rightly blocked;
// this test's "lit within 2 pixels" cannot see the hidden boundary); 37 lie on the box's front
// face, lit at 4 degrees (N.L 0.07), next to its top face: taps a texel over read the top face,
// nearer the light (PCF across a convex edge at a grazing angle; each darkens by under 0.0032,
// a third of that light's small term). A slope clamp of 16 in place of 8 leaves all 43.
TEST(ShadowMapAcne, TheDefaultSlopeBiasRemovesMostOfTheBundledScenesAcne) {
    int scenes = 0;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(SLR_SOURCE_DIR) + "/scenes")) {
        if (entry.path().extension() != ".json") continue;
        const Scene scene = LoadSceneFile(entry.path().string());
        if (scene.render.shadows.method != ShadowMethod::kMap) continue;
        Scene without = scene;
        without.render.shadows.slopeBias = 0;
        const int before = AcnePixels(without), after = AcnePixels(scene);
        EXPECT_LE(after, before) << entry.path().filename();
        if (before > 0) {
            EXPECT_LT(after, before) << entry.path().filename();
        }
        if (entry.path().filename() == "shadows_cow_one_light_map.json") {
            EXPECT_EQ(after, 0);
        }
        RecordProperty(entry.path().stem().string(), std::to_string(before) + " -> " + std::to_string(after));
        ++scenes;
    }
    EXPECT_EQ(scenes, 2);
}

// The test's teeth: the constant bias alone leaves acne where the ground is oblique to the map.
TEST(ShadowMapAcne, WithoutTheSlopeBiasTheGroundHasAcne) { EXPECT_GT(AcnePixels(0.0), 0); }

}  // namespace
}  // namespace slr::test
