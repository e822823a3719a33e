// SPDX-License-Identifier: MIT
// The scene model: what a scene file (docs/design.md section 3, format v1) means, after validation.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace slr {

using Vec3 = glm::dvec3;
using Vec4 = glm::dvec4;
using Mat4 = glm::dmat4;

// Limits that the loader enforces, so that no later stage has to guard against them.
inline constexpr int kMaxImageSide = 16384;                  // pixels, per side
inline constexpr std::int64_t kMaxImagePixels = 64ll << 20;  // 64 Mpx (a 16-bit RGBA frame: 512 MiB)
inline constexpr int kMaxAreaSamples = 64;                   // per axis of an area light
inline constexpr double kMaxSpecularExponent = 1e4;          // the textbook's range is 1..2000
inline constexpr int kMaxSphereSegments = 2048;              // slices or stacks of a UV sphere
inline constexpr int kMaxPolygonVertices = 64;               // per polygon face
// A polygon face is planar when every vertex lies within this fraction of the polygon's
// diameter of the plane of its Newell normal (1e-6: far above the rounding of coordinates that
// were written planar, far below any bend that shows at a pixel of a frame up to 16384 px).
inline constexpr double kPolygonPlanarity = 1e-6;

enum class Projection { kPerspective, kOrthographic };

// Scope: a pinhole or parallel camera; the look-at frame of GLM (right-handed, y up).
struct Camera {
    Projection projection = Projection::kPerspective;
    Vec3 eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
    double fovYDeg = 45;  // perspective: vertical field of view
    double height = 2;    // orthographic: view height in world units
    double nearPlane = 0.1, farPlane = 100;
};

enum class LightType { kPoint, kDirectional, kArea };

struct Light {
    LightType type = LightType::kPoint;
    Vec3 intensity{1, 1, 1};                       // Ip, linear RGB
    Vec3 position{0, 0, 0};                        // point
    Vec3 direction{0, -1, 0};                      // directional: the direction the light travels
    Vec3 center{0, 0, 0}, u{1, 0, 0}, v{0, 0, 1};  // area: a parallelogram
    int samplesU = 1, samplesV = 1;                // area: grid of point lights
    std::optional<double> attenuation;             // point and area: att = 1/(r + l); absent: att = 1
};

struct Material {
    std::string name;
    Vec3 ka{0, 0, 0}, kd{0, 0, 0}, ks{0, 0, 0};
    double n = 1;  // specular exponent
};

enum class NormalMode { kFace, kAverage, kArea, kFile };

// A face of more than three vertices kept whole: planar and convex, in order (counter-clockwise
// seen from its front). Its fan (v0, v_k, v_k+1) is in TriangleMesh::indices from firstTriangle
// on, so that everything that takes triangles (shadows, POV-Ray, mesh statistics) sees it.
struct MeshPolygon {
    std::vector<std::uint32_t> v;
    std::uint32_t firstTriangle = 0;
};

// An indexed triangle mesh in object space. normals is empty or one per position.
struct TriangleMesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<std::array<std::uint32_t, 3>> indices;
    std::vector<MeshPolygon> polygons;  // in the order of their fans in indices
};

struct Object {
    TriangleMesh mesh;
    int material = 0;
    NormalMode normals = NormalMode::kAverage;
    Mat4 transform{1.0};
    bool receiver = false;  // receives projected shadows
    std::string label;      // e.g. "objects[2]" or the mesh path, for messages
    // A mesh file's faces of more than three vertices that are not planar or not convex: they
    // are drawn as their fans of triangles, not scanned as polygons (harness/io/scene_io.cpp).
    std::size_t facesFanned = 0;
};

enum class Shading { kFlat, kGouraud, kPhong };
enum class SpecularModel { kPhong, kBlinn };
enum class Interpolation { kScreen, kPerspective };
enum class Cull { kNone, kBack };
enum class ShadowMethod { kNone, kProjected, kMap, kVolume };
// How polygon faces are drawn: scanned as polygons by the textbook's edge-and-span
// interpolation (docs/design.md section 2), or as their fans of triangles.
enum class PolygonMode { kScan, kTriangulate };

struct ShadowSettings {
    ShadowMethod method = ShadowMethod::kNone;
    int mapSize = 2048;
    double bias = 1e-3;  // map: world units along the light's view axis: lit if depth - bias <= stored
    int pcf = 0;         // map: percentage-closer filter radius in texels, 0 = hard
    // map: each texel stores the nearest depth plus slopeBias (2 pcf + 1) times that surface's
    // depth change per texel (clamped at kMaxShadowSlope texel widths), so that a plane's own
    // taps do not shadow it (acne); 0 turns it off. As glPolygonOffset's factor, at map time.
    double slopeBias = 1;
};
// The steepest surface slope (depth change per texel, in texel widths: tan of the angle to the
// light) that the slope bias follows; grazing surfaces beyond it get this one's offset.
inline constexpr double kMaxShadowSlope = 8;

struct RenderSettings {
    Shading shading = Shading::kPhong;
    SpecularModel specular = SpecularModel::kPhong;
    Interpolation interpolation = Interpolation::kPerspective;
    // Two-sided lighting: both sides of a surface are lit. Which side a sample shows is decided
    // by its triangle's facing (GL's rule: a back face's normals are negated, a front face keeps
    // its own, render.two_sided "facing", the default), or per sample where N.V < 0 (the
    // interpolated normal flipped toward the viewer: "normal", POV-Ray's rule).
    bool twoSided = true;
    bool twoSidedByNormal = false;
    Cull cull = Cull::kNone;
    PolygonMode polygons = PolygonMode::kScan;
    ShadowSettings shadows;
    // The SIMD renderer's tile side in pixels (render.tile_size, 8..1024). No image depends on
    // it; it is a setting so that a fuzz case that failed at one size replays at that size.
    int tileSize = 128;  // = simd::kDefaultTileSize
};

// Whether the shared stage negates a back-facing triangle's normals (two_sided "facing"), so
// that no renderer flips a sample's normal itself.
inline bool FlipsBackFaces(const RenderSettings& r) { return r.twoSided && !r.twoSidedByNormal; }
// Whether a renderer flips each sample's normal toward the viewer (two_sided "normal").
inline bool FlipsPerSample(const RenderSettings& r) { return r.twoSided && r.twoSidedByNormal; }
// Gouraud with shadows: each light's term is lit at the vertices and interpolated apart, so
// that its visibility can scale it per sample (docs/design.md section 4).
inline bool GouraudLightTerms(const RenderSettings& r) {
    return r.shading == Shading::kGouraud && r.shadows.method != ShadowMethod::kNone;
}

struct Scene {
    int width = 320, height = 240;
    Vec3 background{0, 0, 0};
    Camera camera;
    Vec3 ambient{0, 0, 0};
    std::vector<Light> lights;
    std::vector<Material> materials;
    std::vector<Object> objects;
    RenderSettings render;
};

// A light as the shading sees it: an area light is expanded into its grid of point lights.
struct LightSample {
    bool directional = false;
    Vec3 position{0, 0, 0};  // point lights
    Vec3 toLight{0, 1, 0};   // directional lights: unit vector from the surface to the light
    Vec3 intensity{0, 0, 0};
    double attenuation = 0;  // l of att = 1/(r + l); 0 means no attenuation
    int sourceLight = 0;     // index into Scene::lights
};

// Expands area lights into samples at the cell centres, intensity/(n*m) each (docs/design.md).
std::vector<LightSample> ExpandLights(const std::vector<Light>& lights);

}  // namespace slr
