// SPDX-License-Identifier: MIT
// Scene format v1 read: validation with JSON paths (scene_fields.h), loading of meshes.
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
#include "harness/io/scene_fields.h"

namespace slr {
namespace {

using namespace scene_fields;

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

}  // namespace slr
