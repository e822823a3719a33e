// SPDX-License-Identifier: MIT
// The reference's segment queries (ref::TriangleBvh): the textbook's shadow test and the
// cross-check's question whether its answer is within a tolerance of flipping.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "../common/scene_builders.h"
#include "reference/shadows.h"

namespace slr::ref {
namespace {

// Unit squares in planes z = const, each of two triangles split along the diagonal y - x = 0
// (relative to its corner): lower-right (0,0)-(1,0)-(1,1), upper-left (0,0)-(1,1)-(0,1).
void AddSquare(WorldGeometry& w, double x0, double y0, double z) {
    const auto base = std::uint32_t(w.positions.size());
    for (const auto& [dx, dy] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}}) {
        w.positions.push_back({x0 + dx, y0 + dy, z});
        w.normals.push_back({0, 0, 1});
        w.vertexMaterial.push_back(0);
    }
    w.triangles.push_back({{base, base + 1, base + 2}, Vec3(0, 0, 1)});
    w.triangles.push_back({{base, base + 2, base + 3}, Vec3(0, 0, 1)});
}

std::vector<std::uint32_t> All(const WorldGeometry& w) {
    std::vector<std::uint32_t> all(w.triangles.size());
    for (std::uint32_t t = 0; t < all.size(); ++t) all[t] = t;
    return all;
}

// Segment ab against one triangle, by the signs of volumes (no shared code with the tree's test):
// a and b on opposite sides of the plane and the crossing inside or on each edge.
bool CrossesTriangle(const Vec3& a, const Vec3& b, const WorldGeometry& w, const WorldGeometry::Triangle& tri) {
    const Vec3& p = w.positions[tri.v[0]];
    const Vec3& q = w.positions[tri.v[1]];
    const Vec3& r = w.positions[tri.v[2]];
    auto volume = [](const Vec3& o, const Vec3& x, const Vec3& y, const Vec3& z) {
        return glm::dot(glm::cross(x - o, y - o), z - o);
    };
    const double sa = volume(p, q, r, a), sb = volume(p, q, r, b);
    if (!((sa > 0 && sb < 0) || (sa < 0 && sb > 0))) return false;
    const double e0 = volume(a, b, p, q), e1 = volume(a, b, q, r), e2 = volume(a, b, r, p);
    return (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
}

// A vertical segment from (x, y, 1) down to (x, y, -1): t = 0.5 meets the plane z = 0.
constexpr double kTop = 1;
const Vec3 kDown(0, 0, -2);

TEST(TriangleBvh, BlocksThroughInteriorsAndSharedEdgesOnly) {
    WorldGeometry w;
    AddSquare(w, 0, 0, 0);
    const TriangleBvh bvh(w, All(w));
    EXPECT_TRUE(bvh.Occluded({0.7, 0.2, kTop}, kDown, 0, 1));
    EXPECT_TRUE(bvh.Occluded({0.5, 0.5, kTop}, kDown, 0, 1));  // the diagonal both triangles share
    EXPECT_TRUE(bvh.Occluded({1.0, 1.0, kTop}, kDown, 0, 1));  // a corner: edges are inclusive
    EXPECT_FALSE(bvh.Occluded({1.5, 0.5, kTop}, kDown, 0, 1));
    EXPECT_FALSE(bvh.Occluded({0.7, 0.2, kTop}, kDown, 0, 0.49));  // ends before the plane
    EXPECT_FALSE(bvh.Occluded({0.7, 0.2, kTop}, kDown, 0.51, 1));  // starts beyond it
    EXPECT_FALSE(bvh.Occluded({0.7, 0.2, kTop}, kDown, 0, 1, /*exclude=*/0));
    EXPECT_TRUE(bvh.Occluded({0.2, 0.7, kTop}, kDown, 0, 1, /*exclude=*/0));
}

// The tree's answer is the one a test of every triangle gives, over random segments through a
// grid of squares at several depths (a deep tree).
TEST(TriangleBvh, AgreesWithTestingEveryTriangle) {
    WorldGeometry w;
    for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j)
            if ((i * 7 + j * 3) % 5 != 0) AddSquare(w, 1.1 * i, 1.1 * j, 0.25 * ((i + j) % 4));
    const TriangleBvh bvh(w, All(w));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> xy(-1, 14), z(-1, 2);
    int blocked = 0;
    for (int k = 0; k < 2000; ++k) {
        const Vec3 a(xy(rng), xy(rng), z(rng)), b(xy(rng), xy(rng), z(rng));
        bool any = false;
        for (const auto& tri : w.triangles) any |= CrossesTriangle(a, b, w, tri);
        EXPECT_EQ(bvh.Occluded(a, b - a, 0, 1), any) << "segment " << k;
        blocked += any;
    }
    EXPECT_GT(blocked, 200);  // both answers are exercised
    EXPECT_LT(blocked, 1800);
}

TEST(TriangleBvh, AnAnswerWithinTheToleranceOfAnEdgeIsAmbiguous) {
    WorldGeometry w;
    AddSquare(w, 0, 0, 0);
    const TriangleBvh bvh(w, All(w));
    const double tol = 0.01;
    auto query = [&](double x, double y) { return bvh.OccludedWithin({x, y, kTop}, kDown, 0, 1, tol); };
    // 0.1 from the edge y = 0 and 0.2 / sqrt 2 from the diagonal: a robust hit.
    EXPECT_TRUE(query(0.3, 0.1).blocked);
    EXPECT_FALSE(query(0.3, 0.1).ambiguous);
    // 0.005 inside the edge y = 0: blocked, but within the tolerance.
    EXPECT_TRUE(query(0.3, 0.005).blocked);
    EXPECT_TRUE(query(0.3, 0.005).ambiguous);
    // 0.005 outside it: a near miss.
    EXPECT_FALSE(query(0.3, -0.005).blocked);
    EXPECT_TRUE(query(0.3, -0.005).ambiguous);
    // 0.05 outside it: a clear miss.
    EXPECT_FALSE(query(0.3, -0.05).blocked);
    EXPECT_FALSE(query(0.3, -0.05).ambiguous);
    // On the diagonal the two triangles share: each hit is within 0 of an edge.
    EXPECT_TRUE(query(0.5, 0.5).ambiguous);
}

TEST(TriangleBvh, AnOriginWithinTheToleranceOfTheBlockingPlaneIsAmbiguous) {
    WorldGeometry w;
    AddSquare(w, 0, 0, 0);
    const TriangleBvh bvh(w, All(w));
    const auto near = bvh.OccludedWithin({0.3, 0.1, 0.005}, {0, 0, -1}, 0, 1, 0.01);
    EXPECT_TRUE(near.blocked);
    EXPECT_TRUE(near.ambiguous);  // the point may lie on the plane's other side
    const auto far = bvh.OccludedWithin({0.3, 0.1, 0.05}, {0, 0, -1}, 0, 1, 0.01);
    EXPECT_TRUE(far.blocked);
    EXPECT_FALSE(far.ambiguous);
}

TEST(TriangleBvh, EveryBoundaryCountsEdgesBehindARobustHit) {
    WorldGeometry w;
    AddSquare(w, 0, 0, 0.5);          // robustly blocks the segment at (0.3, 0.1)
    AddSquare(w, 0.305, -0.5, -0.5);  // its edge x = 0.305 passes 0.005 from the segment
    const TriangleBvh bvh(w, All(w));
    const Vec3 origin(0.3, 0.1, kTop);
    const auto first = bvh.OccludedWithin(origin, kDown, 0, 1, 0.01);
    EXPECT_TRUE(first.blocked);
    EXPECT_FALSE(first.ambiguous);  // one robust hit decides a single test
    const auto every = bvh.OccludedWithin(origin, kDown, 0, 1, 0.01, ~0u, /*everyBoundary=*/true);
    EXPECT_TRUE(every.blocked);
    EXPECT_TRUE(every.ambiguous);  // a stencil count would still see the other volume's side
}

// The shadow test ignores surfaces touching the point (kTouchingDistance): a world distance at
// the point's magnitude. As a fraction of the segment to the light it grew with a directional
// light's segment, i.e. with the scene: a triangle 10^6 away made it 3.5e-3, and an occluder
// 10^-3 above the point no longer shadowed it (found by the fuzzer: seed 45, case 95334).
TEST(ShadowModel, TouchingIsAWorldDistanceAtThePointWhateverTheScenesSize) {
    for (const double height : {1e-3, 1e-6, 1e-10}) {
        Scene scene;
        scene.render.shadows.method = ShadowMethod::kVolume;
        Light light;
        light.type = LightType::kDirectional;
        light.direction = {0, 0, -1};  // travels down: the light is straight up
        scene.lights = {light};
        scene.materials = {test::MakeMaterial({0.1, 0.1, 0.1}, {0.5, 0.5, 0.5}, 0.2, 1)};
        scene.objects = {
            test::TrianglesObject({{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}}, {{0, 1, 2}}),  // the receiver
            test::TrianglesObject({{-0.5, -0.75, height}, {0.5, -0.75, height}, {0, 0.5, height}}, {{0, 1, 2}}),
            test::TrianglesObject({{1e6, 1e6, 1e6}, {1e6 + 1, 1e6, 1e6}, {1e6, 1e6 + 1, 1e6}}, {{0, 1, 2}})};
        const WorldGeometry world = BuildWorldGeometry(scene);
        const std::vector<LightSample> lights = ExpandLights(scene.lights);
        const auto model = ShadowModel::Create(scene, world, lights);
        const Vec3 p(0, -0.25, 0);
        const ShadowQuery query{p, p, {0, 0, 1}, 0, false, 0, 0};
        double vis = -1, ambiguity = -1;
        model->Evaluate(query, &vis);
        const bool touching = height <= kTouchingDistance * (glm::length(p) + 1);
        EXPECT_EQ(vis, touching ? 1.0 : 0.0) << "occluder at " << height;
        // With no tolerance, only a touching surface makes the answer uncertain: it is ignored,
        // and another renderer may well count it.
        model->EvaluateWithAmbiguity(query, 0, &vis, &ambiguity);
        EXPECT_EQ(vis, touching ? 1.0 : 0.0) << "occluder at " << height;
        EXPECT_EQ(ambiguity, touching ? 1.0 : 0.0) << "occluder at " << height;
    }
}

}  // namespace
}  // namespace slr::ref
