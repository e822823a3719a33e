// SPDX-License-Identifier: MIT
// Two-sided lighting's rules (render.two_sided): "facing" (the default, GL's) decides a
// sample's side by its triangle's facing, so a front face is lit exactly as a one-sided
// renderer lights it; "normal" (POV-Ray's) flips each sample's interpolated normal toward the
// viewer, which near a smooth mesh's silhouette (where a front face's interpolated normal
// points slightly away from the eye) lights the sample from behind.
#include <string>

#include <gtest/gtest.h>

#include "harness/io/scene_io.h"
#include "reference/renderer.h"

namespace slr::test {
namespace {

TEST(TwoSided, TheFacingRuleLightsFrontFacesAsOneSidedLightingDoes) {
    Scene scene = LoadSceneFile(std::string(SLR_SOURCE_DIR) + "/scenes/cow_phong.json");
    ASSERT_TRUE(FlipsBackFaces(scene.render)) << "the bundled cow uses the default rule";
    ref::RenderOutputs out;
    const Image facing = ref::Render(scene, &out);
    Scene perSample = scene, oneSided = scene;
    perSample.render.twoSidedByNormal = true;
    oneSided.render.twoSided = false;
    const Image byNormal = ref::Render(perSample), single = ref::Render(oneSided);
    std::size_t front = 0, differFromOneSided = 0, flippedPerSample = 0;
    for (std::size_t k = 0; k < facing.triangle.size(); ++k) {
        if (facing.triangle[k] == kNoTriangle || out.triangles[facing.triangle[k]].backFacing) continue;
        ++front;
        for (int c = 0; c < 3; ++c) {
            differFromOneSided += facing.rgb[3 * k + c] != single.rgb[3 * k + c];
            flippedPerSample += facing.rgb[3 * k + c] != byNormal.rgb[3 * k + c];
        }
    }
    EXPECT_GT(front, 5000u);
    EXPECT_EQ(differFromOneSided, 0u);
    // The per-sample rule lights the cow's outline from behind at tens of samples (38 on
    // 2026-12-22); the facing rule none of them.
    EXPECT_GT(flippedPerSample, 20u);
}

}  // namespace
}  // namespace slr::test
