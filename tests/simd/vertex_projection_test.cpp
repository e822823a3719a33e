// SPDX-License-Identifier: MIT
// The vectorised vertex stage (VertexProjectionKernel) on every target against the shared
// scalar stage's projection of the same vertex (ProjectWorldVertex), bit for bit: random
// vertices in and around the view volume (behind the eye, beyond the guard band, near the near
// plane), and the snapping grid's ties, which round half to even as worked by hand. Each planted
// fault of the kernel changes what these vertices give.
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/camera.h"
#include "core/vertex_stage.h"
#include "harness/fuzz/planted_faults.h"
#include "simd/renderer.h"
#include "tests/common/scene_builders.h"
#include "tests/simd/target_param.h"

namespace slr::test {
namespace {

WorldGeometry WorldOf(const std::vector<Vec3>& positions) {
    WorldGeometry w;
    w.positions = positions;
    w.normals.assign(positions.size(), Vec3(0, 0, 1));
    w.vertexMaterial.assign(positions.size(), 0);
    return w;
}

std::vector<simd::ProjectedVertex> Project(simd::VertexProjectionFunction project, const CameraTransform& camera,
                                           const std::vector<Vec3>& positions) {
    std::vector<double> x(positions.size() + simd::kRowPadding), y(x.size()), z(x.size());
    for (std::size_t i = 0; i < positions.size(); ++i)
        x[i] = positions[i].x, y[i] = positions[i].y, z[i] = positions[i].z;
    std::vector<simd::ProjectedVertex> out(positions.size());
    simd::VertexProjectionInput in = simd::VertexProjectionFor(camera);
    in.x = x.data(), in.y = y.data(), in.z = z.data();
    in.count = int(positions.size());
    in.out = out.data();
    project(in);
    return out;
}

std::vector<simd::ProjectedVertex> Project(simd::Target target, const CameraTransform& camera,
                                           const std::vector<Vec3>& positions) {
    return Project(simd::GetVertexProjectionFunction(target), camera, positions);
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The first vertex whose projection differs from the shared stage's (as a message), or empty.
std::string FirstDifference(const CameraTransform& camera, const std::vector<Vec3>& positions,
                            const std::vector<simd::ProjectedVertex>& got, std::size_t* inside = nullptr) {
    const WorldGeometry world = WorldOf(positions);
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const std::optional<ScreenVertex> s = ProjectWorldVertex(camera, world, {}, std::uint32_t(i), false);
        const simd::ProjectedVertex& v = got[i];
        const std::string where = "vertex " + std::to_string(i);
        if (bool(v.needsClipping) != !s) return where + ": needs clipping " + std::to_string(v.needsClipping);
        if (!s) continue;
        if (inside) ++*inside;
        if (v.x != s->x || v.y != s->y)
            return where + ": snapped (" + std::to_string(v.x) + ", " + std::to_string(v.y) + "), the stage (" +
                   std::to_string(s->x) + ", " + std::to_string(s->y) + ")";
        if (!SameBits(v.sx, s->sx) || !SameBits(v.sy, s->sy) || !SameBits(v.zWin, s->zWin) || !SameBits(v.q, s->q) ||
            !SameBits(v.viewDepth, s->viewDepth))
            return where + ": exact projection, depth or 1/w differs";
    }
    return {};
}

CameraTransform OrthoCamera() { return OrthoCameraOnto8x8(); }

// Points where x lands on subpixel k + 1/2: (x + 1) 1024 = k + 0.5.
Vec3 AtHalfSubpixel(double k) { return {(k + 0.5) / 1024.0 - 1.0, 0.0, 0.0}; }

class VertexProjection : public TargetTest {};

TEST_P(VertexProjection, RoundsTheGridsTiesHalfToEven) {
    const std::vector<Vec3> p = {AtHalfSubpixel(2), AtHalfSubpixel(3), AtHalfSubpixel(-3), AtHalfSubpixel(1000)};
    const auto got = Project(GetParam(), OrthoCamera(), p);
    // 2.5 -> 2, 3.5 -> 4, -2.5 -> -2 (a vertex left of the image, inside the guard band), 1000.5 -> 1000.
    const std::int64_t expected[] = {2, 4, -2, 1000};
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_EQ(got[i].needsClipping, 0);
        EXPECT_EQ(got[i].sx, (p[i].x + 1) * 4) << i;
        EXPECT_EQ(got[i].x, expected[i]) << i;
        EXPECT_EQ(got[i].y, 4 * 256) << i;  // y = 0: pixel 4
    }
    EXPECT_EQ(FirstDifference(OrthoCamera(), p, got), "");
}

TEST_P(VertexProjection, IsTheSharedStagesProjectionBitForBit) {
    Camera c;
    c.eye = {0.3, 1.1, 4};
    c.target = {0, 0, 0};
    c.fovYDeg = 50;
    c.nearPlane = 0.5;
    const CameraTransform camera = MakeCameraTransform(c, 97, 61);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> box(-12, 12), near(-0.2, 0.2);
    std::vector<Vec3> p;
    for (int i = 0; i < 4000; ++i) p.push_back({box(rng), box(rng), box(rng)});
    // Near the near plane (0.5 in front of the eye, along -z roughly) and far off to the side
    // (beyond the guard band at a small depth).
    for (int i = 0; i < 500; ++i)
        p.push_back(camera.eye + camera.forward * (0.5 + near(rng)) + Vec3(near(rng), near(rng), 0));
    for (int i = 0; i < 500; ++i) p.push_back(camera.eye + camera.forward * 0.6 + Vec3(box(rng) * 1e5, box(rng), 0));
    std::size_t inside = 0;
    const auto got = Project(GetParam(), camera, p);
    EXPECT_EQ(FirstDifference(camera, p, got, &inside), "");
    EXPECT_GT(inside, 1000u);            // most of the box is in view
    EXPECT_LT(inside, p.size() - 500u);  // and the rest is clipped: both kinds were compared
}

// The planted faults of the vertex stage (harness/fuzz/planted_faults.h) change what this file's
// comparison checks: otherwise the fuzzer's proof with them would prove nothing.
TEST(VertexProjectionFaults, EachPlantedFaultChangesTheResult) {
    const std::vector<Vec3> p = {AtHalfSubpixel(3), AtHalfSubpixel(6), AtHalfSubpixel(9), AtHalfSubpixel(12)};
    const auto truncated = Project(planted::TruncatingProjection, OrthoCamera(), p);
    EXPECT_EQ(truncated[0].x, 3);  // 3.5 truncated, not rounded to 4
    EXPECT_NE(FirstDifference(OrthoCamera(), p, truncated), "");
    const auto swapped = Project(planted::LaneSwappedProjection, OrthoCamera(), p);
    EXPECT_EQ(swapped[0].x, 6);  // vertex 1's
    EXPECT_NE(FirstDifference(OrthoCamera(), p, swapped), "");
}

SLR_INSTANTIATE_FOR_ALL_TARGETS(VertexProjection);

}  // namespace
}  // namespace slr::test
