// SPDX-License-Identifier: MIT
// Tessellation, vertex normals (hand-computed values) and transforms.
#include "core/geometry.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "tests/common/scene_builders.h"

namespace slr::test {
namespace {

void ExpectVec(const Vec3& got, const Vec3& want, double tol = 1e-14) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], tol) << "component " << k;
}

// Vertex 0 is shared by a unit-area triangle in z = 0 and an area-4 triangle in x = 0.
TriangleMesh TwoFacesAtOrigin() {
    TriangleMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, -4}, {0, 2, 0}};
    // cross((1,0,0), (0,2,0)) = (0,0,2): normal +z, area 1.
    // cross((0,0,-4), (0,2,0)) = (8,0,0): normal +x, area 4.
    m.indices = {{0, 1, 2}, {0, 3, 4}};
    return m;
}

TEST(VertexNormals, UnweightedAverageOfTheAdjacentFaces) {
    const auto n = AverageVertexNormals(TwoFacesAtOrigin(), /*areaWeighted=*/false);
    ExpectVec(n[0], Vec3(1, 0, 1) / std::sqrt(2.0));  // (+z + +x) / |...|
    ExpectVec(n[1], Vec3(0, 0, 1));
    ExpectVec(n[3], Vec3(1, 0, 0));
}

TEST(VertexNormals, AreaWeightedAverage) {
    const auto n = AverageVertexNormals(TwoFacesAtOrigin(), /*areaWeighted=*/true);
    ExpectVec(n[0], Vec3(4, 0, 1) / std::sqrt(17.0));  // 4 * (+x) + 1 * (+z)
}

TEST(VertexNormals, PyramidApexAveragesToTheAxis) {
    TriangleMesh m;
    m.positions = {{0, 1, 0}, {1, 0, 1}, {1, 0, -1}, {-1, 0, -1}, {-1, 0, 1}};
    m.indices = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
    const auto n = AverageVertexNormals(m, false);
    ExpectVec(n[0], Vec3(0, 1, 0));
    // Base corner (1,0,1) touches faces with normals (1,1,0)/sqrt2 and (0,1,1)/sqrt2.
    ExpectVec(n[1], glm::normalize(Vec3(1, 2, 1)));
}

TEST(VertexNormals, DegenerateFacesTakeNoPart) {
    TriangleMesh m = TwoFacesAtOrigin();
    m.positions.push_back({2, 0, 0});
    m.indices.push_back({0, 1, 5});  // collinear: zero area
    const auto n = AverageVertexNormals(m, false);
    ExpectVec(n[0], Vec3(1, 0, 1) / std::sqrt(2.0));
}

TEST(WorldGeometry, ZeroNormalSumFallsBackToTheFaceNormal) {
    Scene s;
    s.materials = {MakeMaterial(Vec3(0), Vec3(1), 0, 1)};
    // A sheet and its reverse share vertices: every vertex sum is zero.
    s.objects = {TrianglesObject({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 1}}, NormalMode::kAverage)};
    const WorldGeometry w = BuildWorldGeometry(s);
    ASSERT_EQ(w.triangles.size(), 2u);
    for (const auto& t : w.triangles)
        for (auto v : t.v) ExpectVec(w.normals[v], t.faceNormal);
    EXPECT_EQ(w.triangles[0].faceNormal, Vec3(0, 0, 1));
    EXPECT_EQ(w.triangles[1].faceNormal, Vec3(0, 0, -1));
}

TEST(WorldGeometry, NormalsTransformByTheInverseTranspose) {
    Scene s;
    s.materials = {MakeMaterial(Vec3(0), Vec3(1), 0, 1)};
    const Vec3 n = glm::normalize(Vec3(1, 1, 0));
    s.objects = {TrianglesObject({{0, 0, 0}, {0, 0, 1}, {1, -1, 0}}, {{0, 1, 2}}, NormalMode::kFile, {n, n, n})};
    s.objects[0].transform = Mat4(1.0);
    s.objects[0].transform[0][0] = 2;  // scale x by 2
    const WorldGeometry w = BuildWorldGeometry(s);
    // The plane x + y = 0 becomes x/2 + y = 0: normal (1/2, 1, 0).
    ExpectVec(w.normals[0], glm::normalize(Vec3(0.5, 1, 0)));
    ExpectVec(w.triangles[0].faceNormal, glm::normalize(Vec3(0.5, 1, 0)));
}

TEST(WorldGeometry, FaceModeSplitsVertices) {
    Scene s;
    s.materials = {MakeMaterial(Vec3(0), Vec3(1), 0, 1)};
    s.objects = {
        TrianglesObject({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 1, 2}, {0, 3, 1}}, NormalMode::kFace)};
    const WorldGeometry w = BuildWorldGeometry(s);
    EXPECT_EQ(w.positions.size(), 6u);
    for (const auto& t : w.triangles)
        for (auto v : t.v) EXPECT_EQ(w.normals[v], t.faceNormal);
}

TEST(Sphere, TessellationIsClosedAndFacesOutwards) {
    const Vec3 c(1, 2, 3);
    const TriangleMesh m = TessellateSphere(c, 2.0, 12, 7);
    EXPECT_EQ(m.indices.size(), std::size_t(2 * 12 * (7 - 1)));
    EXPECT_EQ(m.positions.size(), std::size_t(2 + 12 * (7 - 1)));
    for (const auto& p : m.positions) EXPECT_NEAR(glm::length(p - c), 2.0, 1e-14);
    for (const auto& t : m.indices) {
        const Vec3 n = FaceNormal(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]);
        const Vec3 centroid = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0;
        EXPECT_GT(glm::dot(n, centroid - c), 0);
    }
    // Closed: every directed edge appears once and its reverse once.
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    for (const auto& t : m.indices)
        for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
    for (const auto& [e, count] : edges) {
        EXPECT_EQ(count, 1);
        EXPECT_EQ(edges.count({e.second, e.first}), 1u);
    }
}

TEST(Lights, AreaLightExpandsToCellCentres) {
    Light area;
    area.type = LightType::kArea;
    area.center = {0, 5, 0};
    area.u = {2, 0, 0};
    area.v = {0, 0, 1};
    area.samplesU = 2;
    area.samplesV = 3;
    area.intensity = {6, 12, 18};
    const auto samples = ExpandLights({area});
    ASSERT_EQ(samples.size(), 6u);
    ExpectVec(samples[0].position, {-0.5, 5, -1.0 / 3});  // ((0.5/2 - 0.5) * 2, 5, (0.5/3 - 0.5))
    ExpectVec(samples[5].position, {0.5, 5, 1.0 / 3});
    for (const auto& s : samples) ExpectVec(s.intensity, {1, 2, 3});
}

}  // namespace
}  // namespace slr::test
