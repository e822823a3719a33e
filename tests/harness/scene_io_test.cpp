// SPDX-License-Identifier: MIT
// Scene format v1: every malformed input gives its documented one-line error.
#include "harness/io/scene_io.h"

#include <fstream>
#include <functional>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/geometry.h"
#include "harness/errors.h"

namespace slr::test {
namespace {

using json = nlohmann::json;

json ValidScene() {
    return json::parse(R"({
      "version": 1,
      "image": { "width": 32, "height": 24 },
      "camera": { "projection": "perspective", "eye": [0, 1, 5], "target": [0, 0, 0], "up": [0, 1, 0],
                  "fov_y_deg": 45, "near": 0.1, "far": 100 },
      "ambient": [0.2, 0.2, 0.2],
      "lights": [ { "type": "point", "position": [2, 4, 3], "intensity": [1, 1, 1], "attenuation": 1.5 },
                  { "type": "directional", "direction": [-1, -2, -1], "intensity": [0.3, 0.3, 0.3] },
                  { "type": "area", "center": [0, 5, 0], "u": [1, 0, 0], "v": [0, 0, 1], "samples": [2, 2],
                    "intensity": [1, 1, 1] } ],
      "materials": { "m": { "ka": [0.1, 0.1, 0.1], "kd": [0.5, 0.5, 0.5], "ks": 0.5, "n": 32 } },
      "objects": [
        { "sphere": { "center": [0, 0, 0], "radius": 1, "slices": 8, "stacks": 4 }, "material": "m" },
        { "quad": [[-5, 0, -5], [-5, 0, 5], [5, 0, 5], [5, 0, -5]], "material": "m", "receiver": true },
        { "triangles": { "positions": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "normals": [[0, 0, 1], [0, 0, 1], [0, 0, 1]],
                         "indices": [[0, 1, 2]] }, "material": "m",
          "transform": { "scale": 2, "rotate": { "axis": [0, 1, 0], "deg": 30 }, "translate": [0, 1, 0] } }
      ],
      "render": { "shading": "phong", "specular": "blinn", "interpolation": "screen", "two_sided": false,
                  "cull": "back", "shadows": { "method": "map", "map_size": 512, "bias": 0.002, "pcf": 1 } }
    })");
}

TEST(SceneFormat, ValidSceneLoadsEveryKey) {
    const Scene s = ParseScene(ValidScene(), ".");
    EXPECT_EQ(s.width, 32);
    EXPECT_EQ(s.lights.size(), 3u);
    EXPECT_EQ(*s.lights[0].attenuation, 1.5);
    EXPECT_EQ(s.lights[2].samplesU, 2);
    EXPECT_EQ(s.materials[0].ks, Vec3(0.5));
    EXPECT_EQ(s.objects.size(), 3u);
    EXPECT_EQ(s.objects[0].mesh.indices.size(), 2u * 8 * 3);
    EXPECT_TRUE(s.objects[1].receiver);
    EXPECT_EQ(s.objects[2].normals, NormalMode::kFile);
    EXPECT_EQ(s.render.specular, SpecularModel::kBlinn);
    EXPECT_EQ(s.render.interpolation, Interpolation::kScreen);
    EXPECT_FALSE(s.render.twoSided);
    EXPECT_EQ(s.render.cull, Cull::kBack);
    EXPECT_EQ(s.render.shadows.method, ShadowMethod::kMap);
    EXPECT_EQ(s.render.shadows.mapSize, 512);
    EXPECT_EQ(s.render.shadows.pcf, 1);
    // scale 2, then rotate 30 degrees about y, then translate (0, 1, 0): vertex (1,0,0) goes to
    // (2 cos 30, 1, -2 sin 30).
    const Vec4 p = s.objects[2].transform * Vec4(1, 0, 0, 1);
    EXPECT_NEAR(p.x, 2 * std::cos(glm::radians(30.0)), 1e-12);
    EXPECT_NEAR(p.y, 1, 1e-12);
    EXPECT_NEAR(p.z, -2 * std::sin(glm::radians(30.0)), 1e-12);
}

TEST(SceneFormat, RoundTripsThroughJson) {
    const Scene a = ParseScene(ValidScene(), ".");
    const Scene b = ParseScene(SceneToJson(a), ".");
    EXPECT_EQ(SceneToJson(a).dump(), SceneToJson(b).dump());
    ASSERT_EQ(b.objects.size(), a.objects.size());
    EXPECT_EQ(b.objects[0].mesh.positions, a.objects[0].mesh.positions);
    EXPECT_EQ(b.objects[2].transform, a.objects[2].transform);
}

// A polygon object, inline polygons among triangles and a quad sphere load as polygons (their
// fans in the triangles), keep their order through the scene file, and render.polygons reads.
TEST(SceneFormat, PolygonsLoadAndRoundTrip) {
    json j = ValidScene();
    j["objects"][1].erase("quad");
    j["objects"][1]["polygon"] = {{"vertices", {{0, 0, 0}, {2, 0, 0}, {3, 1, 0}, {2, 2, 0}, {0, 2, 0}}}};
    j["objects"][0]["sphere"]["quads"] = true;
    j["objects"].push_back({{"material", "m"},
                            {"triangles",
                             {{"positions", {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, {2, 0, 1}}},
                              {"indices", {{1, 4, 2}}},
                              {"polygons", {{0, 1, 2, 3}}}}}});
    j["render"]["polygons"] = "triangulate";
    const Scene a = ParseScene(j, ".");
    EXPECT_EQ(a.render.polygons, PolygonMode::kTriangulate);
    const TriangleMesh& pentagon = a.objects[1].mesh;
    ASSERT_EQ(pentagon.polygons.size(), 1u);
    EXPECT_EQ(pentagon.polygons[0].v, (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
    EXPECT_EQ(pentagon.indices.size(), 3u);  // its fan
    EXPECT_EQ(pentagon.indices[2], (std::array<std::uint32_t, 3>{0, 3, 4}));
    const TriangleMesh& sphere = a.objects[0].mesh;
    const int slices = j["objects"][0]["sphere"].value("slices", 32),
              stacks = j["objects"][0]["sphere"].value("stacks", 16);
    EXPECT_EQ(sphere.polygons.size(), std::size_t(slices * (stacks - 2)));  // the caps stay triangles
    EXPECT_EQ(sphere.indices.size(), std::size_t(2 * slices * (stacks - 1)));
    const TriangleMesh& mixed = a.objects.back().mesh;
    ASSERT_EQ(mixed.polygons.size(), 1u);
    EXPECT_EQ(mixed.polygons[0].firstTriangle, 1u);  // after the triangle
    const Scene b = ParseScene(SceneToJson(a), ".");
    EXPECT_EQ(SceneToJson(a).dump(), SceneToJson(b).dump());
    EXPECT_EQ(MeshFaces(b.objects[0].mesh), MeshFaces(sphere));  // the faces' order kept
    EXPECT_EQ(b.objects[0].mesh.indices, sphere.indices);
    EXPECT_EQ(b.render.polygons, PolygonMode::kTriangulate);
}

// A mesh file's polygon face that is not planar is drawn as its fan, as OBJ readers do (scanned
// quad meshes are rarely planar), and counted in the scene's notes; an inline one is refused
// (kBadCases: the author wrote it).
TEST(SceneFormat, AMeshFilesBentFaceIsDrawnAsItsFanAndCounted) {
    json j = ValidScene();
    j["objects"][0] = {{"mesh", "bent_quad.off"}, {"material", "m"}};
    const Scene scene = ParseScene(j, std::string(SLR_SOURCE_DIR) + "/tests/data/meshes");
    const TriangleMesh& mesh = scene.objects[0].mesh;
    EXPECT_TRUE(mesh.polygons.empty());
    EXPECT_EQ(mesh.indices, (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}}));
    EXPECT_EQ(scene.objects[0].facesFanned, 1u);
    EXPECT_EQ(SceneNotes(scene),
              (std::vector<std::string>{
                  "bent_quad.off: 1 faces are not planar or not convex, drawn as their fans of triangles"}));
}

struct BadCase {
    const char* name;
    std::function<void(json&)> mutate;
    const char* message;  // the exact one-line error
};

const BadCase kBadCases[] = {
    {"UnknownTopKey", [](json& j) { j["colour"] = 1; }, "colour: unknown key"},
    {"MissingVersion", [](json& j) { j.erase("version"); }, "version: required key is missing"},
    {"WrongVersion", [](json& j) { j["version"] = 2; }, "version: unsupported version 2 (expected 1)"},
    {"WidthZero", [](json& j) { j["image"]["width"] = 0; }, "image.width: must be in 1..16384"},
    {"WidthHuge", [](json& j) { j["image"]["width"] = 100000; }, "image.width: must be in 1..16384"},
    {"WidthFraction", [](json& j) { j["image"]["width"] = 3.5; }, "image.width: must be an integer"},
    {"WidthString", [](json& j) { j["image"]["width"] = "32"; }, "image.width: expected a number, found string"},
    {"TooManyPixels",
     [](json& j) {
         j["image"] = {{"width", 16384}, {"height", 16384}};
     },
     "image: width*height exceeds the limit of 67108864 pixels"},
    {"BadProjection", [](json& j) { j["camera"]["projection"] = "fisheye"; },
     "camera.projection: 'fisheye' is not one of perspective | orthographic"},
    {"OrthoWithFov", [](json& j) { j["camera"]["projection"] = "orthographic"; }, "camera.fov_y_deg: unknown key"},
    {"EyeIsTarget",
     [](json& j) {
         j["camera"]["eye"] = {0, 0, 0};
     },
     "camera.target: must differ from camera.eye"},
    {"UpParallel",
     [](json& j) {
         j["camera"]["up"] = {0, 1, 5};
     },
     "camera.up: must not be parallel to the view direction"},
    {"FovRange", [](json& j) { j["camera"]["fov_y_deg"] = 180; }, "camera.fov_y_deg: must be in (0, 180)"},
    {"NearZero", [](json& j) { j["camera"]["near"] = 0; }, "camera.near: must be > 0"},
    {"FarBeforeNear", [](json& j) { j["camera"]["far"] = 0.05; }, "camera.far: must be > camera.near"},
    {"EyeShort",
     [](json& j) {
         j["camera"]["eye"] = {0, 1};
     },
     "camera.eye: expected 3 numbers, found 2"},
    {"EyeHuge", [](json& j) { j["camera"]["eye"][1] = 1e12; },
     "camera.eye[1]: magnitude exceeds the limit of 1e9 world units"},
    {"LightType", [](json& j) { j["lights"][0]["type"] = "spot"; },
     "lights[0].type: 'spot' is not one of point | directional | area"},
    {"NegativeIntensity", [](json& j) { j["lights"][0]["intensity"][2] = -1; }, "lights[0].intensity[2]: must be >= 0"},
    {"ZeroAttenuation", [](json& j) { j["lights"][0]["attenuation"] = 0; }, "lights[0].attenuation: must be > 0"},
    {"DirectionalZero",
     [](json& j) {
         j["lights"][1]["direction"] = {0, 0, 0};
     },
     "lights[1].direction: must be a non-zero vector"},
    {"DirectionalAttenuation", [](json& j) { j["lights"][1]["attenuation"] = 1; },
     "lights[1].attenuation: unknown key"},
    {"AreaSamplesZero",
     [](json& j) {
         j["lights"][2]["samples"] = {0, 2};
     },
     "lights[2].samples[0]: must be in 1..64"},
    {"AreaSamplesShape", [](json& j) { j["lights"][2]["samples"] = {2}; }, "lights[2].samples: expected [n, m]"},
    {"ExponentBelowOne", [](json& j) { j["materials"]["m"]["n"] = 0.5; }, "materials.m.n: must be in 1..10000"},
    {"MissingKd", [](json& j) { j["materials"]["m"].erase("kd"); }, "materials.m.kd: required key is missing"},
    {"KsNegative", [](json& j) { j["materials"]["m"]["ks"] = -0.1; }, "materials.m.ks: must be >= 0"},
    {"TwoGeometries", [](json& j) { j["objects"][0]["quad"] = j["objects"][1]["quad"]; },
     "objects[0]: needs exactly one of mesh | sphere | quad | polygon | triangles"},
    {"PolygonTooFewVertices",
     [](json& j) {
         j["objects"][1].erase("quad");
         j["objects"][1]["polygon"] = {{"vertices", {{0, 0, 0}, {1, 0, 0}}}};
     },
     "objects[1].polygon.vertices: expected 3 to 64 vertices"},
    {"PolygonNotPlanar",
     [](json& j) {
         j["objects"][1].erase("quad");
         j["objects"][1]["polygon"] = {{"vertices", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0.01}, {0, 1, 0}}}};
     },
     "objects[1]: polygon 0 is not planar (vertex 0 lies off its plane by 0.0025, more than 1e-6 of its size)"},
    {"PolygonBowtie",
     [](json& j) {
         j["objects"][1].erase("quad");
         j["objects"][1]["polygon"] = {{"vertices", {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}}};
     },
     "objects[1]: polygon 0 is degenerate (no area)"},
    {"PolygonNotConvex",
     [](json& j) {
         j["objects"][1].erase("quad");
         j["objects"][1]["polygon"] = {{"vertices", {{0, 0, 0}, {2, 0, 0}, {1, 0.5, 0}, {2, 2, 0}, {0, 2, 0}}}};
     },
     "objects[1]: polygon 0 is not convex (it turns the wrong way or not at all at vertex 2)"},
    {"PolygonPentagram",
     [](json& j) {
         j["objects"][1].erase("quad");
         json v = json::array();
         for (int k = 0; k < 5; ++k) {
             const double a = 2 * std::acos(-1.0) * (2 * k % 5) / 5;
             v.push_back({std::cos(a), std::sin(a), 0});
         }
         j["objects"][1]["polygon"] = {{"vertices", v}};
     },
     "objects[1]: polygon 0 is not convex (it winds around more than once)"},
    {"PolygonNormalsCount",
     [](json& j) {
         j["objects"][1].erase("quad");
         j["objects"][1]["polygon"] = {{"vertices", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}}, {"normals", {{0, 0, 1}}}};
     },
     "objects[1].polygon.normals: expected one normal per vertex (3)"},
    {"InlinePolygonIndex",
     [](json& j) {
         j["objects"][1].erase("quad");
         j["objects"][1]["triangles"] = {{"positions", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}},
                                         {"polygons", {{0, 1, 2, 4}}}};
     },
     "objects[1].triangles.polygons[0][3]: must be in 0..3"},
    {"PolygonMode", [](json& j) { j["render"]["polygons"] = "fan"; },
     "render.polygons: 'fan' is not one of scan | triangulate"},
    {"UnknownMaterial", [](json& j) { j["objects"][0]["material"] = "gold"; },
     "objects[0].material: no material named 'gold'"},
    {"RadiusZero", [](json& j) { j["objects"][0]["sphere"]["radius"] = 0; }, "objects[0].sphere.radius: must be > 0"},
    {"SlicesTwo", [](json& j) { j["objects"][0]["sphere"]["slices"] = 2; },
     "objects[0].sphere.slices: must be in 3..2048"},
    {"QuadNotPlanar",
     [](json& j) {
         j["objects"][1]["quad"][3] = {5, 1, -5};
     },
     "objects[1].quad: corners are not coplanar"},
    {"QuadCollinear",
     [](json& j) {
         j["objects"][1]["quad"][1] = {0, 0, 0};
         j["objects"][1]["quad"][2] = {5, 0, 5};
     },
     "objects[1].quad: corners 0, 1, 2 are collinear"},
    {"QuadBowtie", [](json& j) { std::swap(j["objects"][1]["quad"][2], j["objects"][1]["quad"][3]); },
     "objects[1].quad: corners must form a convex quad, in order"},
    {"ReceiverSphere", [](json& j) { j["objects"][0]["receiver"] = true; },
     "objects[0].receiver: only planar objects (quads) can be receivers"},
    {"IndexOutOfRange", [](json& j) { j["objects"][2]["triangles"]["indices"][0][2] = 3; },
     "objects[2].triangles.indices[0][2]: must be in 0..2"},
    {"NormalsCount", [](json& j) { j["objects"][2]["triangles"]["normals"].erase(0); },
     "objects[2].triangles.normals: expected one normal per position (3)"},
    {"ZeroNormal",
     [](json& j) {
         j["objects"][2]["triangles"]["normals"][1] = {0, 0, 0};
     },
     "objects[2].triangles.normals[1]: must be a non-zero vector"},
    {"FileNormalsMissing", [](json& j) { j["objects"][0]["normals"] = "file"; },
     "objects[0].normals: 'file' needs normals in the geometry, and it has none"},
    {"NormalsMode", [](json& j) { j["objects"][0]["normals"] = "smooth"; },
     "objects[0].normals: 'smooth' is not one of face | average | area | file"},
    {"ScaleZero", [](json& j) { j["objects"][2]["transform"]["scale"] = 0; },
     "objects[2].transform.scale: components must be non-zero and below 1e9 in magnitude"},
    {"MatrixAndScale", [](json& j) { j["objects"][2]["transform"]["matrix"] = json::array(); },
     "objects[2].transform.rotate: unknown key"},
    {"SingularMatrix",
     [](json& j) {
         j["objects"][2]["transform"] = {{"matrix", {{1, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}}};
     },
     "objects[2].transform.matrix: is singular"},
    {"ProjectiveMatrix",
     [](json& j) {
         j["objects"][2]["transform"] = {{"matrix", {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 1, 1}}}};
     },
     "objects[2].transform.matrix: the last row must be [0, 0, 0, 1] (affine transforms only)"},
    {"TransformedTooFar",
     [](json& j) {
         j["objects"][2]["transform"]["translate"] = {9.9e8, 0, 0};
         j["objects"][2]["transform"]["scale"] = 1e8;
     },
     "objects[2]: vertex 1 lies beyond 1e9 world units after the transform"},
    {"MeshMissing",
     [](json& j) {
         j["objects"][0] = {{"mesh", "nowhere.off"}, {"material", "m"}};
     },
     "objects[0].mesh: cannot open './nowhere.off'"},
    {"ShadingValue", [](json& j) { j["render"]["shading"] = "toon"; },
     "render.shading: 'toon' is not one of flat | gouraud | phong"},
    {"TwoSidedString", [](json& j) { j["render"]["two_sided"] = "yes"; },
     "render.two_sided: expected \"facing\", \"normal\" or false, found 'yes'"},
    {"MapSizeWithVolume", [](json& j) { j["render"]["shadows"]["method"] = "volume"; },
     "render.shadows.bias: unknown key"},
    {"SlopeBiasNegative", [](json& j) { j["render"]["shadows"]["slope_bias"] = -0.5; },
     "render.shadows.slope_bias: must be in [0, 16]"},
    {"SlopeBiasHuge", [](json& j) { j["render"]["shadows"]["slope_bias"] = 17; },
     "render.shadows.slope_bias: must be in [0, 16]"},
    {"SlopeBiasString", [](json& j) { j["render"]["shadows"]["slope_bias"] = "1"; },
     "render.shadows.slope_bias: expected a number, found string"},
    {"PcfRange", [](json& j) { j["render"]["shadows"]["pcf"] = 17; }, "render.shadows.pcf: must be in 0..16"},
    {"ShadowMapTooLarge", [](json& j) { j["render"]["shadows"]["map_size"] = 16384; },
     // 6 faces (point light) + 1 (directional) + 2x2 area samples x 6 = 31.
     "render.shadows.map_size: 31 map faces of 16384^2 texels exceed the limit of 2^28 texels (1 GiB); lower map_size "
     "or "
     "the light samples"},
    {"ProjectedWithoutReceiver",
     [](json& j) {
         j["objects"][1].erase("receiver");
         j["render"]["shadows"] = {{"method", "projected"}};
     },
     "render.shadows.method: 'projected' needs at least one quad with \"receiver\": true"},
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class MalformedScene : public ::testing::TestWithParam<BadCase> {};

TEST_P(MalformedScene, GivesItsOneLineError) {
    json j = ValidScene();
    GetParam().mutate(j);
    try {
        ParseScene(j, ".");
        FAIL() << "no error for " << GetParam().name;
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), GetParam().message);
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
}

INSTANTIATE_TEST_SUITE_P(Table, MalformedScene, ::testing::ValuesIn(kBadCases),
                         [](const auto& param) { return std::string(param.param.name); });

TEST(SceneText, SyntaxErrorsNameTheLine) {
    try {
        ParseSceneText("{\n \"version\": 1,\n \"image\": NaN }", ".");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    }
}

TEST(SceneText, DuplicateKeysAreErrors) {
    EXPECT_THROW(ParseSceneText(R"({"version": 1, "version": 1})", "."), InputError);
}

TEST(SceneText, NonFiniteNumbersAreRejected) {
    json j = ValidScene();
    const std::string text = j.dump();
    std::string bad = text;
    bad.replace(bad.find("\"radius\":1"), 10, "\"radius\":1e999");
    EXPECT_THROW(ParseSceneText(bad, "."), InputError);
    // A number out of range is placed like a parse error: its line, and the characters read on
    // it up to the number's end (the same text as a parse error: line 3, `  "image": {"width": `
    // is 21 characters, the number 5 more, so 26).
    const std::string placed = "{\n  \"version\": 1,\n  \"image\": {\"width\": 1e999}\n}";
    try {
        ParseSceneText(placed, ".");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "(scene): parse error at line 3, column 26: number overflow parsing '1e999'");
    }
    try {  // on the first line
        ParseSceneText("[-1e400]", ".");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "(scene): parse error at line 1, column 7: number overflow parsing '-1e400'");
    }
}

TEST(SceneFile, MissingFileIsAnError) { EXPECT_THROW(LoadSceneFile("/nonexistent/scene.json"), InputError); }

TEST(SceneFile, MalformedCorpusFilesAllFailCleanly) {
    // tests/data/malformed/*.json: each must give one InputError line starting with its name.
    const std::string dir = std::string(SLR_SOURCE_DIR) + "/tests/data/malformed";
    int n = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() != ".json") continue;
        ++n;
        const std::string path = entry.path().string();
        try {
            LoadSceneFile(path);
            ADD_FAILURE() << path << " loaded";
        } catch (const InputError& e) {
            const std::string msg = e.what();
            EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
            EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
        }
    }
    EXPECT_GE(n, 10);
}

TEST(Overrides, ApplyAndValidate) {
    Scene s = ParseScene(ValidScene(), ".");
    SceneOverrides o;
    o.shading = "flat";
    o.width = 100;
    ApplyOverrides(s, o);
    EXPECT_EQ(s.render.shading, Shading::kFlat);
    EXPECT_EQ(s.width, 100);
    o.shading = "wrong";
    try {
        ApplyOverrides(s, o);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()), "--shading: 'wrong' is not one of flat | gouraud | phong");
    }
    o.shading = "gouraud";  // the scene has shadow maps: Gouraud shadows them per light term
    ApplyOverrides(s, o);
    EXPECT_EQ(s.render.shading, Shading::kGouraud);
    EXPECT_EQ(s.render.shadows.method, ShadowMethod::kMap);
}

}  // namespace
}  // namespace slr::test
