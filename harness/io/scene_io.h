// SPDX-License-Identifier: MIT
// Scene format v1 (docs/design.md section 3): strict JSON loading into the scene model, and writing back.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/scene.h"

namespace slr {

// Limits beyond those of core/scene.h.
inline constexpr double kMaxCoordinate = 1e9;  // world units, after transforms
inline constexpr std::size_t kMaxSceneTriangles = std::size_t{1} << 25;

// Parses and validates a scene. Mesh paths are relative to baseDir. Every problem throws
// InputError naming the JSON path, e.g. "objects[2].sphere.radius: must be > 0".
Scene ParseScene(const nlohmann::json& document, const std::string& baseDir);
Scene ParseSceneText(const std::string& text, const std::string& baseDir);
Scene LoadSceneFile(const std::string& path);
// What the loader decided for the user that the image shows (e.g. a mesh file's faces drawn as
// fans because they are not planar): one line each, for the CLI to print as notes.
std::vector<std::string> SceneNotes(const Scene& scene);

// Writes a scene in format v1 with every object inline (`triangles` with world-independent
// object-space data, normals, and the transform as a matrix), so that it reloads identically.
nlohmann::json SceneToJson(const Scene& scene);
void SaveSceneFile(const Scene& scene, const std::string& path);

// One-run overrides of render.* and image.* from the command line (README.md).
struct SceneOverrides {
    std::optional<std::string> shading, specular, interpolation, cull, shadows, polygons;
    std::optional<std::string> twoSided;  // facing | normal | false
    std::optional<int> width, height, tileSize;
};
void ApplyOverrides(Scene& scene, const SceneOverrides& overrides);

// Names of enumerations, as in the scene format.
const char* Name(Shading v);
const char* Name(SpecularModel v);
const char* Name(Interpolation v);
const char* Name(ShadowMethod v);
const char* Name(Cull v);
const char* Name(PolygonMode v);

}  // namespace slr
