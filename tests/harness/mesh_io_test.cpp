// SPDX-License-Identifier: MIT
// OFF and OBJ readers: valid variants load, each malformed file gives its file:line error.
#include "harness/io/mesh_io.h"

#include <gtest/gtest.h>

#include "harness/errors.h"

namespace slr::test {
namespace {

std::string MeshPath(const std::string& name) { return std::string(SLR_SOURCE_DIR) + "/tests/data/meshes/" + name; }

std::string ErrorOf(const std::string& name) {
    try {
        ReadMeshFile(MeshPath(name));
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(MeshPath(name), 0), 0u) << msg;  // starts with the file name
        return msg.substr(MeshPath(name).size());
    }
    ADD_FAILURE() << name << " loaded without an error";
    return {};
}

TEST(OffReader, CommentsBeforeTheKeywordAndPolygonFans) {
    const TriangleMesh m = ReadMeshFile(MeshPath("quad_with_comments.off"));
    EXPECT_EQ(m.positions.size(), 4u);
    ASSERT_EQ(m.indices.size(), 2u);  // the quad's fan
    EXPECT_EQ(m.indices[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
    EXPECT_EQ(m.indices[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
    ASSERT_EQ(m.polygons.size(), 1u);  // and the quad itself, for the scan
    EXPECT_EQ(m.polygons[0].v, (std::vector<std::uint32_t>{0, 1, 2, 3}));
    EXPECT_EQ(m.polygons[0].firstTriangle, 0u);
    EXPECT_EQ(ReadMeshFile(MeshPath("header_one_line.off")).indices.size(), 1u);
}

TEST(OffReader, BundledCowLoads) {
    const TriangleMesh m = ReadMeshFile(std::string(SLR_SOURCE_DIR) + "/scenes/meshes/cow.off");
    EXPECT_EQ(m.positions.size(), 2904u);
    EXPECT_EQ(m.indices.size(), 5804u);
}

TEST(OffReader, MalformedFilesNameTheLine) {
    EXPECT_EQ(ErrorOf("bad_face_index.off"), ":6: vertex index 7 out of range (3 vertices)");
    EXPECT_EQ(ErrorOf("huge_count.off"), ":2: vertex count 99999999999 exceeds the limit of 33554432");
    EXPECT_EQ(ErrorOf("short_vertex.off"), ":5: expected 3 coordinates");
    EXPECT_EQ(ErrorOf("truncated_faces.off"), ":6: file ends after 1 of 2 faces");
    EXPECT_EQ(ErrorOf("two_vertex_face.off"), ":6: a face needs at least 3 vertices, found 2");
    EXPECT_EQ(ErrorOf("nan_vertex.off"), ":4: 'nan' is not finite");
    EXPECT_EQ(ErrorOf("wrong_keyword.off"), ":1: expected 'OFF', 'COFF' or 'NOFF', found 'PLY'");
    EXPECT_EQ(ErrorOf("not_a_mesh.txt"), ": unknown mesh format (expected .off or .obj)");
    EXPECT_EQ(ErrorOf("does_not_exist.off"), ": cannot open the file");
}

TEST(ObjReader, KeepsPerCornerNormals) {
    const TriangleMesh m = ReadMeshFile(MeshPath("quad_normals.obj"));
    ASSERT_EQ(m.indices.size(), 2u);
    ASSERT_EQ(m.polygons.size(), 1u);  // the face kept whole, its corners in order
    EXPECT_EQ(m.polygons[0].v.size(), 4u);
    EXPECT_EQ(m.positions[m.polygons[0].v[2]], Vec3(1, 1, 0));
    ASSERT_EQ(m.normals.size(), m.positions.size());
    EXPECT_EQ(m.positions.size(), 4u);  // each position has one normal here
    EXPECT_EQ(m.normals[m.indices[0][0]], Vec3(0, 0, 1));
    // tinyobjloader's own number parser may be 1 ulp off strtod.
    EXPECT_NEAR(glm::length(m.normals[m.indices[1][2]] - Vec3(0, 0.6, 0.8)), 0, 1e-15);
}

TEST(ObjReader, MalformedFiles) {
    EXPECT_EQ(ErrorOf("empty.obj"), ": the mesh has no faces");
    EXPECT_EQ(ErrorOf("no_faces.obj"), ": the mesh has no faces");
    EXPECT_FALSE(ErrorOf("bad_index.obj").empty());
}

}  // namespace
}  // namespace slr::test
