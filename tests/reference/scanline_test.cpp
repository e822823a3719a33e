// SPDX-License-Identifier: MIT
// The incremental scanline walk against direct plane evaluation; screen vs perspective modes.
#include "reference/scanline.h"

#include <random>

#include <gtest/gtest.h>

#include "reference/renderer.h"
#include "tests/common/scene_builders.h"

namespace slr::test {
namespace {

// A tilted, lit triangle under a perspective camera, with distinct vertex normals.
Scene TiltedTriangleScene(Projection projection) {
    Scene s;
    s.width = 96;
    s.height = 64;
    s.camera.projection = projection;
    s.camera.eye = {0.5, 1.0, 4.0};
    s.camera.target = {0, 0, -2};
    s.camera.fovYDeg = 55;
    s.camera.height = 6;
    s.ambient = Vec3(0.1);
    Light light;
    light.position = {1, 3, 2};
    s.lights = {light};
    s.materials = {MakeMaterial({0.07, 0.06, 0.05}, {0.7, 0.6, 0.5}, 0.4, 15)};
    s.objects = {TrianglesObject({{-2.5, -1.5, -1.0}, {2.0, -1.0, -4.0}, {-0.5, 2.0, -3.0}}, {{0, 1, 2}},
                                 NormalMode::kFile,
                                 {glm::normalize(Vec3(-0.4, -0.2, 1.0)), glm::normalize(Vec3(0.5, -0.3, 0.8)),
                                  glm::normalize(Vec3(0.0, 0.6, 0.7))})};
    return s;
}

// The incremental walk accumulates one rounding per step: after k steps of values bounded by
// M the error is below k * M * 2^-52. Spans here are < 100 pixels and rows < 64, so
// (100 + 64) * 2^-52 * M < 4e-14 * M; the bound below leaves a factor 25 for the division-free
// start values.
constexpr double kIncrementalRelativeTolerance = 1e-12;

TEST(ScanlineWalk, IncrementalAgreesWithDirectEvaluation) {
    for (Interpolation interp : {Interpolation::kScreen, Interpolation::kPerspective}) {
        const Scene s = TiltedTriangleScene(Projection::kPerspective);
        const auto tris =
            RunVertexStage(MakeCameraTransform(s.camera, s.width, s.height), BuildWorldGeometry(s), Cull::kNone, {});
        ASSERT_EQ(tris.size(), 1u);
        ref::ScanlineWalker walker(tris[0], interp, s.width, s.height);
        ref::ScanlineWalker direct(tris[0], interp, s.width, s.height);
        ScanSpan span;
        std::size_t samples = 0;
        while (walker.Next(span)) {
            std::array<double, kNumInterpolants> v = span.start;
            for (int x = span.x0; x < span.x1; ++x, ++samples) {
                for (int k = 0; k < kNumInterpolants; ++k) {
                    const double want = direct.DirectValue(k, x, span.y);
                    const double scale = std::max({1.0, std::abs(want)});
                    ASSERT_NEAR(v[k], want, kIncrementalRelativeTolerance * scale)
                        << "interpolant " << k << " at " << x << "," << span.y;
                }
                for (int k = 0; k < kNumInterpolants; ++k) v[k] += span.step[k];
            }
        }
        EXPECT_GT(samples, 500u);
    }
}

TEST(Interpolation, ScreenAndPerspectiveDifferOnATiltedTriangle) {
    Scene s = TiltedTriangleScene(Projection::kPerspective);
    s.render.interpolation = Interpolation::kScreen;
    const Image screen = ref::Render(s);
    s.render.interpolation = Interpolation::kPerspective;
    const Image persp = ref::Render(s);
    double maxDiff = 0;
    for (std::size_t i = 0; i < screen.rgb.size(); ++i)
        maxDiff = std::max(maxDiff, std::abs(screen.rgb[i] - persp.rgb[i]));
    EXPECT_GT(maxDiff, 0.01);                    // the affine error of a strongly tilted triangle is visible
    EXPECT_EQ(screen.triangle, persp.triangle);  // coverage does not depend on the mode
    // The view depth is perspective-correct in both modes.
    for (std::size_t i = 0; i < screen.depth.size(); ++i) {
        if (!std::isfinite(screen.depth[i])) continue;
        EXPECT_NEAR(screen.depth[i], persp.depth[i], 1e-12 * persp.depth[i]);
    }
}

TEST(Interpolation, ScreenAndPerspectiveAgreeUnderAnOrthographicCamera) {
    for (Shading shading : {Shading::kFlat, Shading::kGouraud, Shading::kPhong}) {
        Scene s = TiltedTriangleScene(Projection::kOrthographic);
        s.render.shading = shading;
        s.render.interpolation = Interpolation::kScreen;
        const Image screen = ref::Render(s);
        s.render.interpolation = Interpolation::kPerspective;
        const Image persp = ref::Render(s);
        std::size_t covered = 0;
        for (std::size_t i = 0; i < screen.rgb.size(); ++i) EXPECT_NEAR(screen.rgb[i], persp.rgb[i], 1e-12);
        for (auto id : screen.triangle) covered += id != kNoTriangle;
        EXPECT_GT(covered, 500u);
    }
}

TEST(Interpolation, PerspectiveCorrectPositionsLieOnTheTriangle) {
    // The recovered world position at a pixel centre is the ray's hit on the triangle's plane.
    Scene s = TiltedTriangleScene(Projection::kPerspective);
    const auto world = BuildWorldGeometry(s);
    const auto tris = RunVertexStage(MakeCameraTransform(s.camera, s.width, s.height), world, Cull::kNone, {});
    ref::ScanlineWalker walker(tris[0], Interpolation::kPerspective, s.width, s.height);
    const Vec3 n = world.triangles[0].faceNormal;
    const double d = glm::dot(n, world.positions[0]);
    ScanSpan span;
    double worst = 0;
    while (walker.Next(span)) {
        std::array<double, kNumInterpolants> v = span.start;
        for (int x = span.x0; x < span.x1; ++x) {
            const auto sv = ref::RecoverVaryings(v, Interpolation::kPerspective);
            const Vec3 hit = Intersect(PixelRay(s.camera, s.width, s.height, x + 0.5, span.y + 0.5), n, d);
            worst = std::max(worst, glm::length(sv.position - hit));
            for (int k = 0; k < kNumInterpolants; ++k) v[k] += span.step[k];
        }
    }
    // Attributes are interpolated over the exact projected positions, so the recovered point is
    // the ray's hit up to double rounding: positions of magnitude < 5 carry ~100 roundings of
    // 1.1e-16 (projection, plane set-up, the incremental walk over < 100 steps): < 1e-12.
    EXPECT_LT(worst, 1e-12);
}

}  // namespace
}  // namespace slr::test
