// SPDX-License-Identifier: MIT
// Tessellation of the scene's primitives and the world-space triangles every renderer receives.
#pragma once

#include <cstdint>
#include <vector>

#include "core/scene.h"

namespace slr {

// UV sphere: `stacks` rings from pole to pole, `slices` segments around the y axis; the poles
// are single vertices. Counter-clockwise seen from outside, so face normals point outwards.
TriangleMesh TessellateSphere(const Vec3& center, double radius, int slices, int stacks);

// Quad a-b-c-d (coplanar, convex, in order) as the triangles (a,b,c) and (a,c,d).
TriangleMesh TessellateQuad(const std::array<Vec3, 4>& corners);

// Unit face normal of triangle (a, b, c), counter-clockwise front; zero for a degenerate one.
Vec3 FaceNormal(const Vec3& a, const Vec3& b, const Vec3& c);

// Vertex normals by mode (kFace is handled by WorldGeometry, which splits the vertices):
//  kAverage: the textbook's unweighted mean of the unit normals of the faces around the vertex;
//  kArea: the mean weighted by face area. Degenerate faces take no part. A vertex whose sum is
//  zero (e.g. a sheet and its reverse sharing vertices) gets a zero normal; the caller then
//  falls back to the face normal at that corner.
std::vector<Vec3> AverageVertexNormals(const TriangleMesh& mesh, bool areaWeighted);

// Scope: the scene's triangles in world space, with their final vertex normals, ready for the
// vertex stage. Does: tessellated objects, transforms (normals by the inverse transpose),
// normal modes. Does not: anything camera-dependent. Degenerate triangles (zero area in world
// space) are dropped here and counted.
struct WorldGeometry {
    struct Triangle {
        std::array<std::uint32_t, 3> v;  // indices into positions/normals
        Vec3 faceNormal;                 // unit, from the counter-clockwise winding
        int material = 0;
        int object = 0;
        bool receiver = false;
    };
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;        // unit, one per position
    std::vector<int> vertexMaterial;  // the material of the object a vertex belongs to
    std::vector<Triangle> triangles;
    std::size_t droppedDegenerate = 0;
};

WorldGeometry BuildWorldGeometry(const Scene& scene);

}  // namespace slr
