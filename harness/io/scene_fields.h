// SPDX-License-Identifier: MIT
// The scene loader's field readers: each checks one JSON value's type and range and names its
// JSON path in the error (InputError "<path>: <reason>"); the names of the enumerated fields.
// Internal to harness/io/ (scene_io.cpp reads with them, scene_write.cpp writes the names).
#pragma once

#include <array>
#include <initializer_list>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/scene.h"

namespace slr::scene_fields {

using json = nlohmann::json;

[[noreturn]] void Fail(const std::string& path, const std::string& reason);
std::string Key(const std::string& path, const std::string& key);
std::string At(const std::string& path, std::size_t i);
void ExpectObject(const json& v, const std::string& path);
void ExpectArray(const json& v, const std::string& path);
void CheckKeys(const json& obj, const std::string& path, std::initializer_list<const char*> allowed);
const json* Find(const json& obj, const char* key);
const json& Require(const json& obj, const char* key, const std::string& path);
double Number(const json& v, const std::string& path);
double Positive(const json& v, const std::string& path);
int Integer(const json& v, const std::string& path, long long lo, long long hi);
bool Boolean(const json& v, const std::string& path);
std::string String(const json& v, const std::string& path);
Vec3 Vector(const json& v, const std::string& path);
Vec3 Point(const json& v, const std::string& path);
Vec3 NonZero(const json& v, const std::string& path);
Vec3 Colour(const json& v, const std::string& path);
Vec3 ColourOrScalar(const json& v, const std::string& path);

// An object's transform: a 4x4 matrix (rows) or translate / rotate / scale, each checked.
Mat4 ParseTransform(const json& v, const std::string& path);
// A mesh given inline: positions, triangles or polygons (faces), optional normals.
TriangleMesh ParseInlineTriangles(const json& v, const std::string& path);
// All vertices within 1e-9 (relative) of the plane of the first non-degenerate triangle.
bool IsPlanar(const TriangleMesh& mesh);

// The whole document parsed, with duplicate keys refused (nlohmann would keep the last one) and
// the place of a number out of range named.
json ParseJsonStrict(const std::string& text, const std::string& name);

template <class Enum, std::size_t N>
Enum Choice(const json& v, const std::string& path, const std::array<std::pair<const char*, Enum>, N>& choices) {
    const std::string s = String(v, path);
    std::string list;
    for (const auto& [name, value] : choices) {
        if (s == name) return value;
        list += (list.empty() ? "" : " | ") + std::string(name);
    }
    Fail(path, "'" + s + "' is not one of " + list);
}

inline const std::array<std::pair<const char*, Shading>, 3> kShadings{
    {{"flat", Shading::kFlat}, {"gouraud", Shading::kGouraud}, {"phong", Shading::kPhong}}};
inline const std::array<std::pair<const char*, SpecularModel>, 2> kSpeculars{
    {{"phong", SpecularModel::kPhong}, {"blinn", SpecularModel::kBlinn}}};
inline const std::array<std::pair<const char*, Interpolation>, 2> kInterpolations{
    {{"screen", Interpolation::kScreen}, {"perspective", Interpolation::kPerspective}}};
inline const std::array<std::pair<const char*, Cull>, 2> kCulls{{{"none", Cull::kNone}, {"back", Cull::kBack}}};
inline const std::array<std::pair<const char*, PolygonMode>, 2> kPolygonModes{
    {{"scan", PolygonMode::kScan}, {"triangulate", PolygonMode::kTriangulate}}};
inline const std::array<std::pair<const char*, ShadowMethod>, 4> kShadowMethods{
    {{"none", ShadowMethod::kNone},
     {"projected", ShadowMethod::kProjected},
     {"map", ShadowMethod::kMap},
     {"volume", ShadowMethod::kVolume}}};
inline const std::array<std::pair<const char*, NormalMode>, 4> kNormalModes{{{"face", NormalMode::kFace},
                                                                             {"average", NormalMode::kAverage},
                                                                             {"area", NormalMode::kArea},
                                                                             {"file", NormalMode::kFile}}};

template <class Enum, std::size_t N>
const char* NameOf(Enum v, const std::array<std::pair<const char*, Enum>, N>& choices) {
    for (const auto& [name, value] : choices)
        if (value == v) return name;
    return "?";
}

}  // namespace slr::scene_fields
