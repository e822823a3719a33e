// SPDX-License-Identifier: MIT
// Tessellation of the scene's primitives and the world-space triangles every renderer receives.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/scene.h"

namespace slr {

// UV sphere: `stacks` rings from pole to pole, `slices` segments around the y axis; the poles
// are single vertices. Counter-clockwise seen from outside, so face normals point outwards.
// quads: the cells between two rings are kept as quadrilaterals (MeshPolygon) with the same
// fans as the triangulated sphere's; the caps stay triangles.
TriangleMesh TessellateSphere(const Vec3& center, double radius, int slices, int stacks, bool quads = false);

// Appends polygon v (3 or more vertex indices, in order) to the mesh: a MeshPolygon of more
// than three vertices and its fan, or a triangle.
void AddFace(TriangleMesh& mesh, const std::vector<std::uint32_t>& v);

// The mesh's faces in order: its triangles and its polygons (each where its fan begins).
std::vector<std::vector<std::uint32_t>> MeshFaces(const TriangleMesh& mesh);
// Replaces the mesh's triangles and polygons by these faces (AddFace, in order).
void SetMeshFaces(TriangleMesh& mesh, const std::vector<std::vector<std::uint32_t>>& faces);

// Newell's normal of a polygon: twice its area times its unit normal (zero if degenerate).
Vec3 NewellNormal(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& v);

// Why polygon v is not one slr scans: "" when planar (kPolygonPlanarity), strictly convex
// (every corner turns the same way about its normal, no two vertices at one point, total
// turn once around) and of 3 to kMaxPolygonVertices vertices; else the defect, for the
// loader's message.
std::string PolygonDefect(const std::vector<Vec3>& positions, const std::vector<std::uint32_t>& v);

// Quad a-b-c-d (coplanar, convex, in order) as the triangles (a,b,c) and (a,c,d).
TriangleMesh TessellateQuad(const std::array<Vec3, 4>& corners);

// Unit face normal of triangle (a, b, c), counter-clockwise front; zero for a degenerate one.
Vec3 FaceNormal(const Vec3& a, const Vec3& b, const Vec3& c);

// Vertex normals by mode (kFace is handled by WorldGeometry, which splits the vertices):
//  kAverage: the textbook's unweighted mean of the unit normals of the faces around the vertex;
//  kArea: the mean weighted by face area. A polygon counts as one face (its Newell normal), not
//  as its fan's triangles. Degenerate faces take no part. A vertex whose sum is
//  zero (e.g. a sheet and its reverse sharing vertices) gets a zero normal; the caller then
//  falls back to the face normal at that corner.
std::vector<Vec3> AverageVertexNormals(const TriangleMesh& mesh, bool areaWeighted);

// Scope: the scene's triangles in world space, with their final vertex normals, ready for the
// vertex stage. Does: tessellated objects, transforms (normals by the inverse transpose),
// normal modes. Does not: anything camera-dependent. Degenerate triangles (zero area in world
// space) are dropped here and counted.
// With render.polygons "scan", each polygon face is kept (polygons) beside its fan triangles,
// which name it (Triangle::polygon): coverage is the fan's, interpolation the polygon's.
struct WorldGeometry {
    static constexpr std::int32_t kNoPolygon = -1;
    struct Triangle {
        std::array<std::uint32_t, 3> v;  // indices into positions/normals
        Vec3 faceNormal;                 // unit, from the counter-clockwise winding
        int material = 0;
        int object = 0;
        bool receiver = false;
        std::int32_t polygon = kNoPolygon;  // the scanned polygon it is a fan triangle of
    };
    struct Polygon {
        std::vector<std::uint32_t> v;  // indices into positions/normals, in order
        int object = 0;
    };
    std::vector<Polygon> polygons;
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;        // unit, one per position
    std::vector<int> vertexMaterial;  // the material of the object a vertex belongs to
    std::vector<Triangle> triangles;
    std::size_t droppedDegenerate = 0;
};

WorldGeometry BuildWorldGeometry(const Scene& scene);

}  // namespace slr
