// SPDX-License-Identifier: MIT
// Scene format v1 written: what the fuzzer saves and the loader reads back the same.
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/geometry.h"
#include "harness/errors.h"
#include "harness/io/scene_fields.h"
#include "harness/io/scene_io.h"

namespace slr {

using namespace scene_fields;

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

const char* Name(Shading v) { return NameOf(v, kShadings); }
const char* Name(SpecularModel v) { return NameOf(v, kSpeculars); }
const char* Name(Interpolation v) { return NameOf(v, kInterpolations); }
const char* Name(ShadowMethod v) { return NameOf(v, kShadowMethods); }
const char* Name(Cull v) { return NameOf(v, kCulls); }
const char* Name(PolygonMode v) { return NameOf(v, kPolygonModes); }

}  // namespace slr
