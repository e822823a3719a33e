// SPDX-License-Identifier: MIT
// The shared vertex stage on triangles whose screen positions are known by hand: snapping,
// facing and culling, near-plane and guard-band clipping, off-screen rejection, and the
// chunked overloads' agreement with the whole.
#include "core/vertex_stage.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/camera.h"
#include "tests/common/scene_builders.h"

namespace slr {
namespace {

CameraTransform OrthoCamera() { return test::OrthoCameraOnto8x8(); }

WorldGeometry World(std::vector<Vec3> positions, std::vector<std::array<std::uint32_t, 3>> triangles) {
    WorldGeometry w;
    w.positions = std::move(positions);
    w.normals.assign(w.positions.size(), Vec3(0, 0, 1));
    w.vertexMaterial.assign(w.positions.size(), 0);
    for (const auto& t : triangles) w.triangles.push_back({t, Vec3(0, 0, 1)});
    return w;
}

TEST(VertexStage, SnapsToTheSubpixelGridRoundingHalfToEven) {
    EXPECT_EQ(SnapToSubpixel(1.0), 256);
    EXPECT_EQ(SnapToSubpixel(0.5 / 256), 0);  // half a subpixel: to the even 0
    EXPECT_EQ(SnapToSubpixel(1.5 / 256), 2);  // to the even 2
    EXPECT_EQ(SnapToSubpixel(-0.5 / 256), 0);
    EXPECT_EQ(SnapToSubpixel(0.6 / 256), 1);
    EXPECT_EQ(SnapToSubpixel(-3.0), -768);
}

TEST(VertexStage, ProjectsSnapsAndOrdersAFrontFacingTriangle) {
    const WorldGeometry w = World({{0, 0, 0}, {0.5, 0, 0}, {0, 0.25, 0}}, {{0, 1, 2}});
    VertexStageStats stats;
    const auto tris = RunVertexStage(OrthoCamera(), w, Cull::kBack, {}, &stats);
    ASSERT_EQ(tris.size(), 1u);
    EXPECT_FALSE(tris[0].backFacing);  // counter-clockwise as seen
    std::vector<std::array<std::int64_t, 2>> got;
    for (const ScreenVertex& v : tris[0].v) got.push_back({v.x, v.y});
    // (4, 4), (6, 4), (4, 3) pixels in some order that makes the signed area positive (y down).
    for (const auto& expected : std::vector<std::array<std::int64_t, 2>>{{1024, 1024}, {1536, 1024}, {1024, 768}})
        EXPECT_NE(std::find(got.begin(), got.end(), expected), got.end()) << expected[0] << "," << expected[1];
    const auto& v = tris[0].v;
    EXPECT_GT((v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (v[1].y - v[0].y), 0);
    EXPECT_EQ(stats.culledBack + stats.clippedNear + stats.clippedGuard + stats.degenerate + stats.outside, 0u);
}

TEST(VertexStage, CullsTheBackFaceOnlyWhenAsked) {
    const WorldGeometry w = World({{0, 0, 0}, {0, 0.25, 0}, {0.5, 0, 0}}, {{0, 1, 2}});  // clockwise
    VertexStageStats stats;
    EXPECT_TRUE(RunVertexStage(OrthoCamera(), w, Cull::kBack, {}, &stats).empty());
    EXPECT_EQ(stats.culledBack, 1u);
    const auto kept = RunVertexStage(OrthoCamera(), w, Cull::kNone, {});
    ASSERT_EQ(kept.size(), 1u);
    EXPECT_TRUE(kept[0].backFacing);
}

TEST(VertexStage, ClipsAtTheNearPlaneAndDropsWhatIsBehind) {
    Camera c;  // perspective, eye at z = 5, near 0.1: the near plane at z = 4.9
    const CameraTransform cam = MakeCameraTransform(c, 64, 64);
    const WorldGeometry crossing = World({{-1, -1, 0}, {1, -1, 0}, {0, 1, 8}}, {{0, 1, 2}});
    VertexStageStats stats;
    const auto clipped = RunVertexStage(cam, crossing, Cull::kNone, {}, &stats);
    EXPECT_EQ(stats.clippedNear, 1u);
    ASSERT_FALSE(clipped.empty());
    for (const auto& t : clipped)
        for (const ScreenVertex& v : t.v) EXPECT_GE(v.zWin, -1e-12);
    const WorldGeometry behind = World({{-1, -1, 6}, {1, -1, 6}, {0, 1, 6}}, {{0, 1, 2}});
    VertexStageStats behindStats;
    EXPECT_TRUE(RunVertexStage(cam, behind, Cull::kNone, {}, &behindStats).empty());
}

TEST(VertexStage, ClipsToTheGuardBandSoCoordinatesStayExact) {
    // A vertex 10^8 pixels to the right (world x 2.5e7 at 4 px per unit).
    const WorldGeometry w = World({{0, 0, 0}, {2.5e7, 0, 0}, {0, 0.5, 0}}, {{0, 1, 2}});
    VertexStageStats stats;
    const auto tris = RunVertexStage(OrthoCamera(), w, Cull::kNone, {}, &stats);
    EXPECT_EQ(stats.clippedGuard, 1u);
    ASSERT_FALSE(tris.empty());
    for (const auto& t : tris)
        for (const ScreenVertex& v : t.v) {
            EXPECT_LT(std::abs(v.x), std::int64_t(1) << 29);
            EXPECT_LT(std::abs(v.y), std::int64_t(1) << 29);
        }
}

TEST(VertexStage, RejectsTrianglesEntirelyOffScreen) {
    const WorldGeometry w = World({{3, 3, 0}, {4, 3, 0}, {3, 4, 0}}, {{0, 1, 2}});
    VertexStageStats stats;
    EXPECT_TRUE(RunVertexStage(OrthoCamera(), w, Cull::kNone, {}, &stats).empty());
    EXPECT_EQ(stats.outside, 1u);
}

// Ranges of triangles run one after another (the SIMD renderer's threads) give the same
// triangles, in the same order, as one run over the whole mesh.
TEST(VertexStage, RangesConcatenateToTheWhole) {
    std::vector<Vec3> positions;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    for (int k = 0; k < 40; ++k) {  // a fan, some triangles crossing the guard band
        const double a = 0.157 * k, b = 0.157 * (k + 1), r = k % 7 == 0 ? 1e7 : 0.9;
        positions.push_back({0, 0, 0});
        positions.push_back({r * std::cos(a), r * std::sin(a), 0});
        positions.push_back({r * std::cos(b), r * std::sin(b), 0});
        triangles.push_back({std::uint32_t(3 * k), std::uint32_t(3 * k + 1), std::uint32_t(3 * k + 2)});
    }
    const WorldGeometry w = World(positions, triangles);
    const CameraTransform cam = OrthoCamera();
    const ScreenGeometry whole = RunVertexStageIndexed(cam, w, Cull::kNone, {});
    VertexStageRunner runner;
    ScreenGeometry parts;
    runner.Start({cam, w, Cull::kNone}, parts);
    for (std::size_t begin = 0; begin < w.triangles.size(); begin += 13) runner.Append(begin, begin + 13);
    ASSERT_EQ(parts.size(), whole.size());
    for (std::size_t t = 0; t < whole.size(); ++t) {
        const ScreenTriangle a = whole.Get(t), b = parts.Get(t);
        EXPECT_EQ(a.source, b.source);
        for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(a.v[std::size_t(k)].x, b.v[std::size_t(k)].x);
            EXPECT_EQ(a.v[std::size_t(k)].y, b.v[std::size_t(k)].y);
            EXPECT_EQ(a.v[std::size_t(k)].zWin, b.v[std::size_t(k)].zWin);
        }
    }
    // The runner's memory reused for a whole run gives the whole again.
    ScreenGeometry again;
    runner.Run({cam, w, Cull::kNone}, again);
    ASSERT_EQ(again.size(), whole.size());
    for (std::size_t t = 0; t < whole.size(); ++t) EXPECT_EQ(again.Get(t).v[0].x, whole.Get(t).v[0].x);
}

TEST(VertexStage, AppendWithoutStartIsAnError) {
    VertexStageRunner runner;
    EXPECT_THROW(runner.Append(0, 1), std::logic_error);
}

}  // namespace
}  // namespace slr
