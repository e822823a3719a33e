// SPDX-License-Identifier: MIT
// Scene format v1: validation with JSON paths, loading of meshes, and serialisation.
#include "harness/io/scene_io.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "core/geometry.h"
#include "harness/errors.h"
#include "harness/io/mesh_io.h"

namespace slr {
namespace {

using json = nlohmann::json;

[[noreturn]] void Fail(const std::string& path, const std::string& reason) { throw InputError(path + ": " + reason); }

std::string Key(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string At(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

void ExpectObject(const json& v, const std::string& path) {
    if (!v.is_object()) Fail(path, std::string("expected an object, found ") + v.type_name());
}
void ExpectArray(const json& v, const std::string& path) {
    if (!v.is_array()) Fail(path, std::string("expected an array, found ") + v.type_name());
}

// Unknown keys are errors: a misspelt key must not silently fall back to a default.
void CheckKeys(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
        const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* k) { return it.key() == k; });
        if (!known) Fail(Key(path, it.key()), "unknown key");
    }
}

const json* Find(const json& obj, const char* key) {
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
}
const json& Require(const json& obj, const char* key, const std::string& path) {
    const json* v = Find(obj, key);
    if (!v) Fail(Key(path, key), "required key is missing");
    return *v;
}

double Number(const json& v, const std::string& path) {
    if (!v.is_number()) Fail(path, std::string("expected a number, found ") + v.type_name());
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(path, "must be finite");
    return d;
}
double Positive(const json& v, const std::string& path) {
    const double d = Number(v, path);
    if (!(d > 0)) Fail(path, "must be > 0");
    return d;
}
int Integer(const json& v, const std::string& path, long long lo, long long hi) {
    const double d = Number(v, path);
    if (d != std::floor(d)) Fail(path, "must be an integer");
    if (d < double(lo) || d > double(hi)) Fail(path, "must be in " + std::to_string(lo) + ".." + std::to_string(hi));
    return int(d);
}
bool Boolean(const json& v, const std::string& path) {
    if (!v.is_boolean()) Fail(path, std::string("expected true or false, found ") + v.type_name());
    return v.get<bool>();
}
std::string String(const json& v, const std::string& path) {
    if (!v.is_string()) Fail(path, std::string("expected a string, found ") + v.type_name());
    return v.get<std::string>();
}
Vec3 Vector(const json& v, const std::string& path) {
    ExpectArray(v, path);
    if (v.size() != 3) Fail(path, "expected 3 numbers, found " + std::to_string(v.size()));
    Vec3 r;
    for (int k = 0; k < 3; ++k) r[k] = Number(v[k], At(path, k));
    return r;
}
Vec3 Point(const json& v, const std::string& path) {
    const Vec3 p = Vector(v, path);
    for (int k = 0; k < 3; ++k)
        if (std::abs(p[k]) > kMaxCoordinate) Fail(At(path, k), "magnitude exceeds the limit of 1e9 world units");
    return p;
}
Vec3 NonZero(const json& v, const std::string& path) {
    const Vec3 d = Point(v, path);
    if (!(glm::length(d) > 1e-12)) Fail(path, "must be a non-zero vector");
    return d;
}
Vec3 Colour(const json& v, const std::string& path) {
    const Vec3 c = Vector(v, path);
    for (int k = 0; k < 3; ++k)
        if (c[k] < 0) Fail(At(path, k), "must be >= 0");
    return c;
}
Vec3 ColourOrScalar(const json& v, const std::string& path) {
    if (v.is_number()) {
        const double s = Number(v, path);
        if (s < 0) Fail(path, "must be >= 0");
        return Vec3(s);
    }
    return Colour(v, path);
}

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

const std::array<std::pair<const char*, Shading>, 3> kShadings{
    {{"flat", Shading::kFlat}, {"gouraud", Shading::kGouraud}, {"phong", Shading::kPhong}}};
const std::array<std::pair<const char*, SpecularModel>, 2> kSpeculars{
    {{"phong", SpecularModel::kPhong}, {"blinn", SpecularModel::kBlinn}}};
const std::array<std::pair<const char*, Interpolation>, 2> kInterpolations{
    {{"screen", Interpolation::kScreen}, {"perspective", Interpolation::kPerspective}}};
const std::array<std::pair<const char*, Cull>, 2> kCulls{{{"none", Cull::kNone}, {"back", Cull::kBack}}};
const std::array<std::pair<const char*, PolygonMode>, 2> kPolygonModes{
    {{"scan", PolygonMode::kScan}, {"triangulate", PolygonMode::kTriangulate}}};
const std::array<std::pair<const char*, ShadowMethod>, 4> kShadowMethods{{{"none", ShadowMethod::kNone},
                                                                          {"projected", ShadowMethod::kProjected},
                                                                          {"map", ShadowMethod::kMap},
                                                                          {"volume", ShadowMethod::kVolume}}};
const std::array<std::pair<const char*, NormalMode>, 4> kNormalModes{{{"face", NormalMode::kFace},
                                                                      {"average", NormalMode::kAverage},
                                                                      {"area", NormalMode::kArea},
                                                                      {"file", NormalMode::kFile}}};

template <class Enum, std::size_t N>
const char* NameOf(Enum v, const std::array<std::pair<const char*, Enum>, N>& choices) {
    for (const auto& [name, value] : choices)
        if (value == v) return name;
    return "?";
}

void ParseImage(const json& v, Scene& scene) {
    const std::string path = "image";
    ExpectObject(v, path);
    CheckKeys(v, path, {"width", "height"});
    scene.width = Integer(Require(v, "width", path), Key(path, "width"), 1, kMaxImageSide);
    scene.height = Integer(Require(v, "height", path), Key(path, "height"), 1, kMaxImageSide);
    if (std::int64_t(scene.width) * scene.height > kMaxImagePixels)
        Fail(path, "width*height exceeds the limit of " + std::to_string(kMaxImagePixels) + " pixels");
}

void ParseCamera(const json& v, Scene& scene) {
    const std::string path = "camera";
    ExpectObject(v, path);
    Camera& cam = scene.camera;
    cam.projection = Projection::kPerspective;
    if (const json* p = Find(v, "projection")) {
        const std::string s = String(*p, Key(path, "projection"));
        if (s == "orthographic")
            cam.projection = Projection::kOrthographic;
        else if (s != "perspective")
            Fail(Key(path, "projection"), "'" + s + "' is not one of perspective | orthographic");
    }
    const bool perspective = cam.projection == Projection::kPerspective;
    if (perspective)
        CheckKeys(v, path, {"projection", "eye", "target", "up", "fov_y_deg", "near", "far"});
    else
        CheckKeys(v, path, {"projection", "eye", "target", "up", "height", "near", "far"});
    cam.eye = Point(Require(v, "eye", path), Key(path, "eye"));
    cam.target = Point(Require(v, "target", path), Key(path, "target"));
    cam.up = Find(v, "up") ? NonZero(v["up"], Key(path, "up")) : Vec3(0, 1, 0);
    const Vec3 forward = cam.target - cam.eye;
    if (!(glm::length(forward) > 1e-9)) Fail(Key(path, "target"), "must differ from camera.eye");
    if (!(glm::length(glm::cross(glm::normalize(forward), glm::normalize(cam.up))) > 1e-6))
        Fail(Key(path, "up"), "must not be parallel to the view direction");
    if (perspective) {
        if (const json* f = Find(v, "fov_y_deg")) {
            cam.fovYDeg = Number(*f, Key(path, "fov_y_deg"));
            if (!(cam.fovYDeg > 0 && cam.fovYDeg < 180)) Fail(Key(path, "fov_y_deg"), "must be in (0, 180)");
        }
    } else if (const json* h = Find(v, "height")) {
        cam.height = Positive(*h, Key(path, "height"));
    }
    if (const json* n = Find(v, "near")) {
        cam.nearPlane = Number(*n, Key(path, "near"));
        if (perspective && !(cam.nearPlane > 0)) Fail(Key(path, "near"), "must be > 0");
        if (!perspective && cam.nearPlane < 0) Fail(Key(path, "near"), "must be >= 0");
    }
    if (const json* f = Find(v, "far")) cam.farPlane = Number(*f, Key(path, "far"));
    if (!(cam.farPlane > cam.nearPlane)) Fail(Key(path, "far"), "must be > camera.near");
    if (perspective && cam.farPlane / cam.nearPlane > 1e7)
        Fail(Key(path, "far"), "far/near exceeds 1e7 (no depth precision would be left)");
}

Light ParseLight(const json& v, const std::string& path) {
    ExpectObject(v, path);
    Light light;
    const std::string type = String(Require(v, "type", path), Key(path, "type"));
    if (type == "point") {
        CheckKeys(v, path, {"type", "position", "intensity", "attenuation"});
        light.type = LightType::kPoint;
        light.position = Point(Require(v, "position", path), Key(path, "position"));
    } else if (type == "directional") {
        CheckKeys(v, path, {"type", "direction", "intensity"});
        light.type = LightType::kDirectional;
        light.direction = NonZero(Require(v, "direction", path), Key(path, "direction"));
    } else if (type == "area") {
        CheckKeys(v, path, {"type", "center", "u", "v", "samples", "intensity", "attenuation"});
        light.type = LightType::kArea;
        light.center = Point(Require(v, "center", path), Key(path, "center"));
        light.u = NonZero(Require(v, "u", path), Key(path, "u"));
        light.v = NonZero(Require(v, "v", path), Key(path, "v"));
        const json& s = Require(v, "samples", path);
        const std::string sp = Key(path, "samples");
        ExpectArray(s, sp);
        if (s.size() != 2) Fail(sp, "expected [n, m]");
        light.samplesU = Integer(s[0], At(sp, 0), 1, kMaxAreaSamples);
        light.samplesV = Integer(s[1], At(sp, 1), 1, kMaxAreaSamples);
    } else {
        Fail(Key(path, "type"), "'" + type + "' is not one of point | directional | area");
    }
    light.intensity = Colour(Require(v, "intensity", path), Key(path, "intensity"));
    if (const json* a = Find(v, "attenuation")) light.attenuation = Positive(*a, Key(path, "attenuation"));
    return light;
}

Material ParseMaterial(const std::string& name, const json& v, const std::string& path) {
    ExpectObject(v, path);
    CheckKeys(v, path, {"ka", "kd", "ks", "n"});
    Material m;
    m.name = name;
    m.ka = Colour(Require(v, "ka", path), Key(path, "ka"));
    m.kd = Colour(Require(v, "kd", path), Key(path, "kd"));
    m.ks = ColourOrScalar(Require(v, "ks", path), Key(path, "ks"));
    m.n = Number(Require(v, "n", path), Key(path, "n"));
    if (!(m.n >= 1 && m.n <= kMaxSpecularExponent)) Fail(Key(path, "n"), "must be in 1..10000");
    return m;
}

Mat4 ParseTransform(const json& v, const std::string& path) {
    ExpectObject(v, path);
    if (const json* m = Find(v, "matrix")) {
        CheckKeys(v, path, {"matrix"});
        const std::string mp = Key(path, "matrix");
        ExpectArray(*m, mp);
        if (m->size() != 4) Fail(mp, "expected 4 rows");
        Mat4 r(1.0);
        for (int row = 0; row < 4; ++row) {
            const json& rv = (*m)[row];
            ExpectArray(rv, At(mp, row));
            if (rv.size() != 4) Fail(At(mp, row), "expected 4 numbers");
            for (int col = 0; col < 4; ++col) r[col][row] = Number(rv[col], At(At(mp, row), col));
        }
        if (r[0][3] != 0 || r[1][3] != 0 || r[2][3] != 0 || r[3][3] != 1)
            Fail(mp, "the last row must be [0, 0, 0, 1] (affine transforms only)");
        if (!(std::abs(glm::determinant(glm::dmat3(r))) > 1e-12)) Fail(mp, "is singular");
        return r;
    }
    CheckKeys(v, path, {"scale", "rotate", "translate"});
    Mat4 s(1.0), rot(1.0), t(1.0);
    if (const json* sv = Find(v, "scale")) {
        const Vec3 scale = sv->is_number() ? Vec3(Number(*sv, Key(path, "scale"))) : Vector(*sv, Key(path, "scale"));
        for (int k = 0; k < 3; ++k)
            if (!(std::abs(scale[k]) > 1e-9) || std::abs(scale[k]) > kMaxCoordinate)
                Fail(Key(path, "scale"), "components must be non-zero and below 1e9 in magnitude");
        s = glm::scale(Mat4(1.0), scale);
    }
    if (const json* rv = Find(v, "rotate")) {
        const std::string rp = Key(path, "rotate");
        ExpectObject(*rv, rp);
        CheckKeys(*rv, rp, {"axis", "deg"});
        const Vec3 axis = NonZero(Require(*rv, "axis", rp), Key(rp, "axis"));
        const double deg = Number(Require(*rv, "deg", rp), Key(rp, "deg"));
        rot = glm::rotate(Mat4(1.0), glm::radians(deg), glm::normalize(axis));
    }
    if (const json* tv = Find(v, "translate")) t = glm::translate(Mat4(1.0), Point(*tv, Key(path, "translate")));
    return t * rot * s;  // scale, then rotate, then translate
}

TriangleMesh ParseInlineTriangles(const json& v, const std::string& path) {
    ExpectObject(v, path);
    CheckKeys(v, path, {"positions", "normals", "indices", "polygons"});
    TriangleMesh mesh;
    const json& pos = Require(v, "positions", path);
    const std::string pp = Key(path, "positions");
    ExpectArray(pos, pp);
    if (pos.empty()) Fail(pp, "must not be empty");
    if (pos.size() > kMaxMeshElements) Fail(pp, "too many vertices");
    for (std::size_t i = 0; i < pos.size(); ++i) mesh.positions.push_back(Point(pos[i], At(pp, i)));
    if (const json* nv = Find(v, "normals")) {
        const std::string np = Key(path, "normals");
        ExpectArray(*nv, np);
        if (nv->size() != pos.size()) Fail(np, "expected one normal per position (" + std::to_string(pos.size()) + ")");
        for (std::size_t i = 0; i < nv->size(); ++i) mesh.normals.push_back(NonZero((*nv)[i], At(np, i)));
    }
    const long long last = static_cast<long long>(pos.size()) - 1;
    const json* polys = Find(v, "polygons");
    const json* idxp = Find(v, "indices");
    if (!polys && !idxp) Fail(path, "needs indices (triangles) or polygons, or both");
    if (idxp) {
        const json& idx = *idxp;
        const std::string ip = Key(path, "indices");
        ExpectArray(idx, ip);
        if (idx.empty() && !polys) Fail(ip, "must not be empty");
        if (idx.size() > kMaxMeshElements) Fail(ip, "too many triangles");
        for (std::size_t i = 0; i < idx.size(); ++i) {
            const std::string tp = At(ip, i);
            ExpectArray(idx[i], tp);
            if (idx[i].size() != 3) Fail(tp, "expected 3 vertex indices");
            std::array<std::uint32_t, 3> t{};
            for (int k = 0; k < 3; ++k) t[k] = std::uint32_t(Integer(idx[i][k], At(tp, k), 0, last));
            mesh.indices.push_back(t);
        }
    }
    if (polys) {  // faces of 3 or more vertices, after the triangles
        const std::string pp2 = Key(path, "polygons");
        ExpectArray(*polys, pp2);
        if (polys->empty() && mesh.indices.empty()) Fail(pp2, "must not be empty");
        if (polys->size() > kMaxMeshElements) Fail(pp2, "too many polygons");
        for (std::size_t i = 0; i < polys->size(); ++i) {
            const std::string fp = At(pp2, i);
            ExpectArray((*polys)[i], fp);
            const std::size_t n = (*polys)[i].size();
            if (n < 3 || n > std::size_t(kMaxPolygonVertices))
                Fail(fp, "expected 3 to " + std::to_string(kMaxPolygonVertices) + " vertex indices");
            std::vector<std::uint32_t> face(n);
            for (std::size_t k = 0; k < n; ++k) face[k] = std::uint32_t(Integer((*polys)[i][k], At(fp, k), 0, last));
            AddFace(mesh, face);
            if (mesh.indices.size() > kMaxMeshElements) Fail(fp, "too many triangles");
        }
    }
    return mesh;
}

// All vertices within 1e-9 (relative) of the plane of the first non-degenerate triangle.
bool IsPlanar(const TriangleMesh& mesh) {
    for (const auto& t : mesh.indices) {
        const Vec3 n = FaceNormal(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]);
        if (n == Vec3(0)) continue;
        double size = 0;
        for (const auto& p : mesh.positions) size = std::max(size, glm::length(p - mesh.positions[t[0]]));
        for (const auto& p : mesh.positions)
            if (std::abs(glm::dot(p - mesh.positions[t[0]], n)) > 1e-9 * size) return false;
        return true;
    }
    return false;
}

Object ParseObject(const json& v, const std::string& path, const Scene& scene,
                   const std::vector<std::string>& materialNames, const std::string& baseDir) {
    ExpectObject(v, path);
    CheckKeys(v, path,
              {"mesh", "sphere", "quad", "polygon", "triangles", "material", "normals", "transform", "receiver"});
    Object obj;
    obj.label = path;
    int geometryKeys = 0;
    for (const char* k : {"mesh", "sphere", "quad", "polygon", "triangles"}) geometryKeys += Find(v, k) != nullptr;
    if (geometryKeys != 1) Fail(path, "needs exactly one of mesh | sphere | quad | polygon | triangles");

    bool isQuad = false;
    if (const json* m = Find(v, "mesh")) {
        const std::string file = String(*m, Key(path, "mesh"));
        const std::filesystem::path full = std::filesystem::path(baseDir) / file;
        std::error_code ec;
        if (!std::filesystem::is_regular_file(full, ec)) Fail(Key(path, "mesh"), "cannot open '" + full.string() + "'");
        obj.mesh = ReadMeshFile(full.string());
        obj.label = file;
    } else if (const json* s = Find(v, "sphere")) {
        const std::string sp = Key(path, "sphere");
        ExpectObject(*s, sp);
        CheckKeys(*s, sp, {"center", "radius", "slices", "stacks", "quads"});
        const Vec3 c = Point(Require(*s, "center", sp), Key(sp, "center"));
        const double r = Positive(Require(*s, "radius", sp), Key(sp, "radius"));
        if (r > kMaxCoordinate) Fail(Key(sp, "radius"), "exceeds the limit of 1e9 world units");
        const int slices = Find(*s, "slices") ? Integer((*s)["slices"], Key(sp, "slices"), 3, kMaxSphereSegments) : 32;
        const int stacks = Find(*s, "stacks") ? Integer((*s)["stacks"], Key(sp, "stacks"), 2, kMaxSphereSegments) : 16;
        const bool quads = Find(*s, "quads") && Boolean((*s)["quads"], Key(sp, "quads"));
        obj.mesh = TessellateSphere(c, r, slices, stacks, quads);
    } else if (const json* q = Find(v, "quad")) {
        const std::string qp = Key(path, "quad");
        ExpectArray(*q, qp);
        if (q->size() != 4) Fail(qp, "expected 4 corners");
        std::array<Vec3, 4> c;
        for (int k = 0; k < 4; ++k) c[k] = Point((*q)[k], At(qp, k));
        const Vec3 n = FaceNormal(c[0], c[1], c[2]);
        if (n == Vec3(0)) Fail(qp, "corners 0, 1, 2 are collinear");
        const double size = std::max(glm::length(c[2] - c[0]), glm::length(c[3] - c[1]));
        if (std::abs(glm::dot(c[3] - c[0], n)) > 1e-9 * size) Fail(qp, "corners are not coplanar");
        // Convex and in order: each corner turns the same way about n.
        for (int k = 0; k < 4; ++k) {
            const Vec3 turn = glm::cross(c[(k + 1) % 4] - c[k], c[(k + 2) % 4] - c[(k + 1) % 4]);
            if (!(glm::dot(turn, n) > 0)) Fail(qp, "corners must form a convex quad, in order");
        }
        obj.mesh = TessellateQuad(c);
        isQuad = true;
    } else if (const json* pg = Find(v, "polygon")) {
        const std::string pp = Key(path, "polygon");
        ExpectObject(*pg, pp);
        CheckKeys(*pg, pp, {"vertices", "normals"});
        const json& verts = Require(*pg, "vertices", pp);
        const std::string vp = Key(pp, "vertices");
        ExpectArray(verts, vp);
        if (verts.size() < 3 || verts.size() > std::size_t(kMaxPolygonVertices))
            Fail(vp, "expected 3 to " + std::to_string(kMaxPolygonVertices) + " vertices");
        std::vector<std::uint32_t> face;
        for (std::size_t i = 0; i < verts.size(); ++i) {
            obj.mesh.positions.push_back(Point(verts[i], At(vp, i)));
            face.push_back(std::uint32_t(i));
        }
        if (const json* nv = Find(*pg, "normals")) {
            const std::string np = Key(pp, "normals");
            ExpectArray(*nv, np);
            if (nv->size() != verts.size())
                Fail(np, "expected one normal per vertex (" + std::to_string(verts.size()) + ")");
            for (std::size_t i = 0; i < nv->size(); ++i) obj.mesh.normals.push_back(NonZero((*nv)[i], At(np, i)));
        }
        AddFace(obj.mesh, face);
    } else {
        obj.mesh = ParseInlineTriangles(v["triangles"], Key(path, "triangles"));
    }
    // Polygon faces must be what the scan assumes (docs/design.md section 3). A face written
    // inline is the author's and is refused; a mesh file's face that is not planar or not convex
    // (scanned quad meshes rarely are planar) or that is degenerate is drawn as its fan, as
    // every OBJ reader does, and counted.
    const bool fromFile = Find(v, "mesh") != nullptr;
    std::vector<MeshPolygon> scanned;
    for (std::size_t i = 0; i < obj.mesh.polygons.size(); ++i) {
        const std::string defect = PolygonDefect(obj.mesh.positions, obj.mesh.polygons[i].v);
        if (defect.empty())
            scanned.push_back(std::move(obj.mesh.polygons[i]));
        else if (fromFile && obj.mesh.polygons[i].v.size() <= std::size_t(kMaxPolygonVertices))
            ++obj.facesFanned;
        else
            Fail(obj.label, "polygon " + std::to_string(i) + " " + defect);
    }
    obj.mesh.polygons = std::move(scanned);

    const std::string mp = Key(path, "material");
    const std::string material = String(Require(v, "material", path), mp);
    const auto it = std::find(materialNames.begin(), materialNames.end(), material);
    if (it == materialNames.end()) Fail(mp, "no material named '" + material + "'");
    obj.material = int(it - materialNames.begin());

    obj.normals = obj.mesh.normals.empty() ? NormalMode::kAverage : NormalMode::kFile;
    if (const json* n = Find(v, "normals")) {
        obj.normals = Choice(*n, Key(path, "normals"), kNormalModes);
        if (obj.normals == NormalMode::kFile && obj.mesh.normals.empty())
            Fail(Key(path, "normals"), "'file' needs normals in the geometry, and it has none");
    }
    if (const json* t = Find(v, "transform")) obj.transform = ParseTransform(*t, Key(path, "transform"));
    if (const json* r = Find(v, "receiver")) {
        obj.receiver = Boolean(*r, Key(path, "receiver"));
        if (obj.receiver && !isQuad && !IsPlanar(obj.mesh))
            Fail(Key(path, "receiver"), "only planar objects (quads) can be receivers");
    }
    // World-space magnitude after the transform.
    for (std::size_t i = 0; i < obj.mesh.positions.size(); ++i) {
        const Vec3 w = Vec3(obj.transform * Vec4(obj.mesh.positions[i], 1.0));
        if (!(std::abs(w.x) <= kMaxCoordinate && std::abs(w.y) <= kMaxCoordinate && std::abs(w.z) <= kMaxCoordinate))
            Fail(path, "vertex " + std::to_string(i) + " lies beyond 1e9 world units after the transform");
    }
    (void)scene;
    return obj;
}

// render.two_sided: "facing" (or true) | "normal" | false.
void ParseTwoSided(const json& v, const std::string& path, RenderSettings& r) {
    if (v.is_boolean()) {
        r.twoSided = v.get<bool>(), r.twoSidedByNormal = false;
        return;
    }
    if (v.is_string() && (v.get<std::string>() == "facing" || v.get<std::string>() == "normal")) {
        r.twoSided = true, r.twoSidedByNormal = v.get<std::string>() == "normal";
        return;
    }
    Fail(path, std::string("expected \"facing\", \"normal\" or false, found ") +
                   (v.is_string() ? "'" + v.get<std::string>() + "'" : std::string(v.type_name())));
}

void ParseRender(const json& v, RenderSettings& r) {
    const std::string path = "render";
    ExpectObject(v, path);
    CheckKeys(v, path,
              {"shading", "specular", "interpolation", "two_sided", "cull", "polygons", "shadows", "tile_size"});
    if (const json* s = Find(v, "polygons")) r.polygons = Choice(*s, Key(path, "polygons"), kPolygonModes);
    if (const json* s = Find(v, "tile_size")) r.tileSize = Integer(*s, Key(path, "tile_size"), 8, 1024);
    if (const json* s = Find(v, "shading")) r.shading = Choice(*s, Key(path, "shading"), kShadings);
    if (const json* s = Find(v, "specular")) r.specular = Choice(*s, Key(path, "specular"), kSpeculars);
    if (const json* s = Find(v, "interpolation"))
        r.interpolation = Choice(*s, Key(path, "interpolation"), kInterpolations);
    if (const json* s = Find(v, "two_sided")) ParseTwoSided(*s, Key(path, "two_sided"), r);
    if (const json* s = Find(v, "cull")) r.cull = Choice(*s, Key(path, "cull"), kCulls);
    if (const json* s = Find(v, "shadows")) {
        const std::string sp = Key(path, "shadows");
        ExpectObject(*s, sp);
        r.shadows.method = Choice(Require(*s, "method", sp), Key(sp, "method"), kShadowMethods);
        if (r.shadows.method == ShadowMethod::kMap) {
            CheckKeys(*s, sp, {"method", "map_size", "bias", "slope_bias", "pcf"});
            if (const json* m = Find(*s, "map_size")) r.shadows.mapSize = Integer(*m, Key(sp, "map_size"), 16, 16384);
            if (const json* b = Find(*s, "bias")) {
                r.shadows.bias = Number(*b, Key(sp, "bias"));
                if (r.shadows.bias < 0 || r.shadows.bias > 1) Fail(Key(sp, "bias"), "must be in [0, 1]");
            }
            if (const json* b = Find(*s, "slope_bias")) {
                r.shadows.slopeBias = Number(*b, Key(sp, "slope_bias"));
                if (r.shadows.slopeBias < 0 || r.shadows.slopeBias > 16)
                    Fail(Key(sp, "slope_bias"), "must be in [0, 16]");
            }
            if (const json* p = Find(*s, "pcf")) r.shadows.pcf = Integer(*p, Key(sp, "pcf"), 0, 16);
        } else {
            CheckKeys(*s, sp, {"method"});
        }
    }
}

// Rejects duplicate keys while parsing: nlohmann would silently keep the last one.
// Where a SAX parse stops (bytes read): what nlohmann-json's DOM parser knows but does not say
// for a number out of range (its parse errors carry their place; that one does not).
struct StopPlace : json::json_sax_t {
    std::size_t offset = 0;
    bool null() override { return true; }
    bool boolean(bool) override { return true; }
    bool number_integer(number_integer_t) override { return true; }
    bool number_unsigned(number_unsigned_t) override { return true; }
    bool number_float(number_float_t, const string_t&) override { return true; }
    bool string(string_t&) override { return true; }
    bool binary(binary_t&) override { return true; }
    bool start_object(std::size_t) override { return true; }
    bool key(string_t&) override { return true; }
    bool end_object() override { return true; }
    bool start_array(std::size_t) override { return true; }
    bool end_array() override { return true; }
    bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception&) override {
        offset = position;
        return false;
    }
};

json ParseJsonStrict(const std::string& text, const std::string& name) {
    std::vector<std::set<std::string>> keys;
    std::vector<std::string> where;
    std::string duplicate;
    auto callback = [&](int, json::parse_event_t event, json& parsed) {
        if (event == json::parse_event_t::object_start)
            keys.emplace_back();
        else if (event == json::parse_event_t::object_end && !keys.empty())
            keys.pop_back();
        else if (event == json::parse_event_t::key && !keys.empty() && duplicate.empty()) {
            const std::string k = parsed.get<std::string>();
            if (!keys.back().insert(k).second) duplicate = k;
        }
        return true;
    };
    try {
        json doc = json::parse(text, callback, /*allow_exceptions=*/true, /*ignore_comments=*/false);
        if (!duplicate.empty()) throw InputError(name + ": duplicate key '" + duplicate + "'");
        return doc;
    } catch (const json::exception& e) {  // parse_error, or out_of_range on number overflow
        std::string msg = e.what();
        if (const auto p = msg.find("] "); p != std::string::npos) msg = msg.substr(p + 2);
        if (e.id == 406) {  // placed as parse errors are: line, and characters read on it
            StopPlace stop;
            json::sax_parse(text, &stop);
            const std::size_t end = std::min(stop.offset, text.size());
            const auto first = text.begin(), at = text.begin() + std::ptrdiff_t(end);
            const std::size_t line = 1 + std::size_t(std::count(first, at, '\n'));
            const std::size_t lineStart = text.rfind('\n', end == 0 ? 0 : end - 1);
            const std::size_t column = lineStart == std::string::npos ? end : end - lineStart - 1;
            msg = "parse error at line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + msg;
        }
        throw InputError(name + ": " + msg);
    }
}

}  // namespace

// Combinations of shadows and the rest of the scene that cannot work, with the reason.
void CheckShadows(const Scene& scene, const std::string& where) {
    const ShadowSettings& sh = scene.render.shadows;
    if (sh.method == ShadowMethod::kNone) return;
    if (sh.method == ShadowMethod::kProjected &&
        std::none_of(scene.objects.begin(), scene.objects.end(), [](const Object& o) { return o.receiver; }))
        Fail(where, "'projected' needs at least one quad with \"receiver\": true");
    if (sh.method == ShadowMethod::kMap) {
        // Memory: one map face per directional sample, six (a cube) per point sample.
        std::uint64_t faces = 0;
        for (const Light& l : scene.lights)
            faces += l.type == LightType::kDirectional ? 1 : 6 * std::uint64_t(l.samplesU) * std::uint64_t(l.samplesV);
        const std::uint64_t texels = faces * std::uint64_t(sh.mapSize) * std::uint64_t(sh.mapSize);
        if (texels > (std::uint64_t{1} << 28))
            Fail("render.shadows.map_size",
                 std::to_string(faces) + " map faces of " + std::to_string(sh.mapSize) +
                     "^2 texels exceed the limit of 2^28 texels (1 GiB); lower map_size or the light samples");
    }
}

Scene ParseScene(const json& doc, const std::string& baseDir) {
    if (!doc.is_object()) Fail("(top level)", std::string("expected an object, found ") + doc.type_name());
    CheckKeys(doc, "",
              {"version", "image", "background", "camera", "ambient", "lights", "materials", "objects", "render"});
    Scene scene;
    const int version = Integer(Require(doc, "version", ""), "version", 0, 1 << 30);
    if (version != 1) Fail("version", "unsupported version " + std::to_string(version) + " (expected 1)");
    ParseImage(Require(doc, "image", ""), scene);
    if (const json* b = Find(doc, "background")) scene.background = Colour(*b, "background");
    ParseCamera(Require(doc, "camera", ""), scene);
    if (const json* a = Find(doc, "ambient")) scene.ambient = Colour(*a, "ambient");
    if (const json* l = Find(doc, "lights")) {
        ExpectArray(*l, "lights");
        for (std::size_t i = 0; i < l->size(); ++i) scene.lights.push_back(ParseLight((*l)[i], At("lights", i)));
    }
    const json& mats = Require(doc, "materials", "");
    ExpectObject(mats, "materials");
    std::vector<std::string> names;
    for (auto it = mats.begin(); it != mats.end(); ++it) {
        names.push_back(it.key());
        scene.materials.push_back(ParseMaterial(it.key(), it.value(), Key("materials", it.key())));
    }
    const json& objs = Require(doc, "objects", "");
    ExpectArray(objs, "objects");
    std::size_t triangles = 0;
    for (std::size_t i = 0; i < objs.size(); ++i) {
        scene.objects.push_back(ParseObject(objs[i], At("objects", i), scene, names, baseDir));
        triangles += scene.objects.back().mesh.indices.size();
        if (triangles > kMaxSceneTriangles)
            Fail(At("objects", i),
                 "the scene exceeds the limit of " + std::to_string(kMaxSceneTriangles) + " triangles");
    }
    if (const json* r = Find(doc, "render")) ParseRender(*r, scene.render);
    CheckShadows(scene, "render.shadows.method");
    return scene;
}

Scene ParseSceneText(const std::string& text, const std::string& baseDir) {
    return ParseScene(ParseJsonStrict(text, "(scene)"), baseDir);
}

std::vector<std::string> SceneNotes(const Scene& scene) {
    std::vector<std::string> notes;
    for (const Object& o : scene.objects)
        if (o.facesFanned > 0)
            notes.push_back(o.label + ": " + std::to_string(o.facesFanned) +
                            " faces are not planar or not convex, drawn as their fans of triangles");
    return notes;
}

Scene LoadSceneFile(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": cannot open the scene file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open the scene file");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string base = std::filesystem::path(path).parent_path().string();
    try {
        return ParseScene(ParseJsonStrict(ss.str(), path), base.empty() ? "." : base);
    } catch (const InputError& e) {
        const std::string msg = e.what();
        // Prefix the scene file unless the message already names a file.
        if (msg.rfind(path, 0) == 0) throw;
        throw InputError(path + ": " + msg);
    }
}

namespace {
json ToJson(const Vec3& v) { return json::array({v.x, v.y, v.z}); }
}  // namespace

json SceneToJson(const Scene& scene) {
    json doc;
    doc["version"] = 1;
    doc["image"] = {{"width", scene.width}, {"height", scene.height}};
    doc["background"] = ToJson(scene.background);
    const Camera& c = scene.camera;
    json cam = {{"eye", ToJson(c.eye)},
                {"target", ToJson(c.target)},
                {"up", ToJson(c.up)},
                {"near", c.nearPlane},
                {"far", c.farPlane}};
    if (c.projection == Projection::kPerspective) {
        cam["projection"] = "perspective";
        cam["fov_y_deg"] = c.fovYDeg;
    } else {
        cam["projection"] = "orthographic";
        cam["height"] = c.height;
    }
    doc["camera"] = cam;
    doc["ambient"] = ToJson(scene.ambient);
    doc["lights"] = json::array();
    for (const Light& l : scene.lights) {
        json j;
        switch (l.type) {
            case LightType::kPoint:
                j = {{"type", "point"}, {"position", ToJson(l.position)}};
                break;
            case LightType::kDirectional:
                j = {{"type", "directional"}, {"direction", ToJson(l.direction)}};
                break;
            case LightType::kArea:
                j = {{"type", "area"},
                     {"center", ToJson(l.center)},
                     {"u", ToJson(l.u)},
                     {"v", ToJson(l.v)},
                     {"samples", {l.samplesU, l.samplesV}}};
                break;
        }
        j["intensity"] = ToJson(l.intensity);
        if (l.attenuation && l.type != LightType::kDirectional) j["attenuation"] = *l.attenuation;
        doc["lights"].push_back(j);
    }
    doc["materials"] = json::object();
    for (const Material& m : scene.materials)
        doc["materials"][m.name] = {{"ka", ToJson(m.ka)}, {"kd", ToJson(m.kd)}, {"ks", ToJson(m.ks)}, {"n", m.n}};
    doc["objects"] = json::array();
    for (const Object& o : scene.objects) {
        json tri;
        tri["positions"] = json::array();
        for (const auto& p : o.mesh.positions) tri["positions"].push_back(ToJson(p));
        if (!o.mesh.normals.empty()) {
            tri["normals"] = json::array();
            for (const auto& n : o.mesh.normals) tri["normals"].push_back(ToJson(n));
        }
        if (o.mesh.polygons.empty()) {
            tri["indices"] = json::array();
            for (const auto& t : o.mesh.indices) tri["indices"].push_back({t[0], t[1], t[2]});
        } else {  // every face, in order (the triangles' order among the polygons decides depth ties)
            tri["polygons"] = MeshFaces(o.mesh);
        }
        json j = {{"triangles", tri},
                  {"material", scene.materials[o.material].name},
                  {"normals", NameOf(o.normals, kNormalModes)}};
        if (o.receiver) j["receiver"] = true;
        if (o.transform != Mat4(1.0)) {
            json m = json::array();
            for (int row = 0; row < 4; ++row)
                m.push_back({o.transform[0][row], o.transform[1][row], o.transform[2][row], o.transform[3][row]});
            j["transform"] = {{"matrix", m}};
        }
        doc["objects"].push_back(j);
    }
    const RenderSettings& r = scene.render;
    json shadows = {{"method", Name(r.shadows.method)}};
    if (r.shadows.method == ShadowMethod::kMap) {
        shadows["map_size"] = r.shadows.mapSize;
        shadows["bias"] = r.shadows.bias;
        shadows["slope_bias"] = r.shadows.slopeBias;
        shadows["pcf"] = r.shadows.pcf;
    }
    doc["render"] = {{"shading", Name(r.shading)},
                     {"specular", Name(r.specular)},
                     {"interpolation", Name(r.interpolation)},
                     {"two_sided", r.twoSided ? json(r.twoSidedByNormal ? "normal" : "facing") : json(false)},
                     {"cull", Name(r.cull)},
                     {"shadows", shadows}};
    if (r.polygons != RenderSettings{}.polygons) doc["render"]["polygons"] = Name(r.polygons);
    if (r.tileSize != RenderSettings{}.tileSize) doc["render"]["tile_size"] = r.tileSize;
    return doc;
}

void SaveSceneFile(const Scene& scene, const std::string& path) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw InputError(path + ": cannot write the file");
    out << SceneToJson(scene).dump(1) << "\n";
    if (!out) throw InputError(path + ": write failed");
}

void ApplyOverrides(Scene& scene, const SceneOverrides& o) {
    if (o.shading) scene.render.shading = Choice(json(*o.shading), "--shading", kShadings);
    if (o.specular) scene.render.specular = Choice(json(*o.specular), "--specular", kSpeculars);
    if (o.interpolation)
        scene.render.interpolation = Choice(json(*o.interpolation), "--interpolation", kInterpolations);
    if (o.cull) scene.render.cull = Choice(json(*o.cull), "--cull", kCulls);
    if (o.shadows) scene.render.shadows.method = Choice(json(*o.shadows), "--shadows", kShadowMethods);
    if (o.twoSided) {
        if (*o.twoSided == "false") {
            scene.render.twoSided = false;
        } else if (*o.twoSided == "facing" || *o.twoSided == "true" || *o.twoSided == "normal") {
            scene.render.twoSided = true, scene.render.twoSidedByNormal = *o.twoSided == "normal";
        } else {
            throw InputError("--two-sided: expected facing, normal or false, found '" + *o.twoSided + "'");
        }
    }
    if (o.polygons) scene.render.polygons = Choice(json(*o.polygons), "--polygons", kPolygonModes);
    if (o.tileSize) scene.render.tileSize = Integer(json(*o.tileSize), "--tile-size", 8, 1024);
    if (o.width) scene.width = Integer(json(*o.width), "--width", 1, kMaxImageSide);
    if (o.height) scene.height = Integer(json(*o.height), "--height", 1, kMaxImageSide);
    if (std::int64_t(scene.width) * scene.height > kMaxImagePixels)
        Fail("--width/--height", "width*height exceeds the limit of " + std::to_string(kMaxImagePixels) + " pixels");
    CheckShadows(scene, o.shadows ? "--shadows" : "render.shadows.method");
}

const char* Name(Shading v) { return NameOf(v, kShadings); }
const char* Name(SpecularModel v) { return NameOf(v, kSpeculars); }
const char* Name(Interpolation v) { return NameOf(v, kInterpolations); }
const char* Name(ShadowMethod v) { return NameOf(v, kShadowMethods); }
const char* Name(Cull v) { return NameOf(v, kCulls); }
const char* Name(PolygonMode v) { return NameOf(v, kPolygonModes); }

}  // namespace slr
