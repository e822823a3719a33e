// SPDX-License-Identifier: MIT
// Mesh files: OFF (own reader) and OBJ (tinyobjloader), as triangle meshes.
#pragma once

#include <istream>
#include <string>

#include "core/scene.h"

namespace slr {

// Largest mesh the readers accept, per count; beyond it a header is taken to be corrupt.
inline constexpr std::size_t kMaxMeshElements = std::size_t{1} << 25;

// OFF, COFF, NOFF (optional '#' comments, also before the keyword); polygons are fan-
// triangulated. `name` prefixes error messages as "name:line: reason". Throws InputError.
TriangleMesh ReadOff(std::istream& in, const std::string& name);

// Wavefront OBJ; polygons triangulated by tinyobjloader; normals kept when every face corner
// has one (vertices are then split per position/normal pair). Throws InputError.
TriangleMesh ReadObj(std::istream& in, const std::string& name);

// By extension (.off / .obj, any case). Throws InputError naming the file.
TriangleMesh ReadMeshFile(const std::string& path);

}  // namespace slr
