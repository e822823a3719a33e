// SPDX-License-Identifier: MIT
// Shadows with answers known in advance, in both renderers: the outline a square casts under a
// directional light, shadow-map acne and peter-panning at their derived bias thresholds, z-pass
// against z-fail with the camera inside a volume, and the penumbra width of area lights.
#include "reference/shadows.h"

#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "harness/io/scene_io.h"
#include "oracle/error_budget.h"
#include "reference/renderer.h"
#include "simd/renderer.h"
#include "tests/common/scene_builders.h"
#include "tests/simd/target_param.h"

namespace slr::test {
namespace {

// Outline scenes: an orthographic camera looks straight down at the ground y = 0 over
// x in [-1, 3], z in [-2, 2], 32 pixels per unit, so that pixel centres sit half a pixel away
// from every boundary at a multiple of 1/32. The light travels along (1.5, -1, 0): a point at
// height h casts its shadow 1.5 h further along +x.
constexpr int kPixels = 128;
constexpr double kPixel = 1.0 / 32;
const Vec3 kLightTravel{1.5, -1, 0};

// Two triangles over the rectangle [x0, x1] x [z0, z1] at height y, facing +y.
Object Rectangle(double x0, double x1, double z0, double z1, double y) {
    return TrianglesObject({{x0, y, z0}, {x0, y, z1}, {x1, y, z1}, {x1, y, z0}}, {{0, 1, 2}, {0, 2, 3}});
}

// The closed box [lo, hi], every triangle wound to face outwards.
Object Box(const Vec3& lo, const Vec3& hi) {
    std::vector<Vec3> p;
    for (int k = 0; k < 8; ++k) p.push_back({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
    const std::array<std::array<std::uint32_t, 4>, 6> faces = {
        {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}}};
    std::vector<std::array<std::uint32_t, 3>> tris;
    const Vec3 centre = 0.5 * (lo + hi);
    for (const auto& f : faces) {
        for (std::array<std::uint32_t, 3> t : {std::array<std::uint32_t, 3>{f[0], f[1], f[2]}, {f[0], f[2], f[3]}}) {
            if (glm::dot(FaceNormal(p[t[0]], p[t[1]], p[t[2]]), p[t[0]] - centre) < 0) std::swap(t[1], t[2]);
            tris.push_back(t);
        }
    }
    return TrianglesObject(p, tris);
}

Scene OutlineScene(ShadowMethod method) {
    Scene s;
    s.width = s.height = kPixels;
    s.camera.projection = Projection::kOrthographic;
    s.camera.eye = {1, 5, 0};
    s.camera.target = {1, 0, 0};
    s.camera.up = {0, 0, -1};
    s.camera.height = 4;
    s.camera.nearPlane = 1;
    s.camera.farPlane = 10;
    s.ambient = Vec3(1);
    s.materials = {MakeMaterial(Vec3(0.2), Vec3(0.6), 0, 1)};
    Object ground = Rectangle(-1, 3, -2, 2, 0);
    ground.receiver = true;
    s.objects = {ground};
    Light light;
    light.type = LightType::kDirectional;
    light.direction = kLightTravel;
    s.lights = {light};
    s.render.shading = Shading::kFlat;
    s.render.shadows.method = method;
    s.render.shadows.mapSize = 256;
    return s;
}

// The ground point seen at pixel (i, j), by the camera model of scene_builders.h.
Vec3 GroundPoint(const Scene& s, int i, int j) {
    return Intersect(PixelRay(s.camera, s.width, s.height, i + 0.5, j + 0.5), {0, 1, 0}, 0);
}

// Shadowed ground pixels: lit ground is ambient 0.2 + 0.6 N.L = 0.53; shadowed is 0.2.
bool Shadowed(const Image& img, int i, int j) { return img.Colour(i, j).g < 0.36; }

struct Outline {
    std::function<bool(double, double)> inShadow;    // the analytic shadow, at ground (x, z)
    std::function<double(double, double)> distance;  // from (x, z) to its boundary
    std::function<bool(double, double)> hidden;      // ground hidden by the occluder
};

// Ground pixels whose shadow state differs from the analytic outline; each must lie within
// `slack` of the boundary (mismatches beyond it are returned as failures).
struct OutlineCheck {
    int ground = 0, shadowed = 0, mismatches = 0, farMismatches = 0;
};
OutlineCheck CheckOutline(const Scene& s, const Image& img, const Outline& o, double slack) {
    OutlineCheck c;
    for (int j = 0; j < s.height; ++j) {
        for (int i = 0; i < s.width; ++i) {
            const Vec3 p = GroundPoint(s, i, j);
            if (o.hidden(p.x, p.z)) continue;
            ++c.ground;
            const bool got = Shadowed(img, i, j);
            c.shadowed += got;
            if (got != o.inShadow(p.x, p.z)) {
                ++c.mismatches;
                if (o.distance(p.x, p.z) > slack) ++c.farMismatches;
            }
        }
    }
    return c;
}

double BoxDistance(double x, double z, double x0, double x1, double z0, double z1) {
    const double dx = std::max({x0 - x, 0.0, x - x1}), dz = std::max({z0 - z, 0.0, z - z1});
    if (dx > 0 || dz > 0) return std::hypot(dx, dz);
    return std::min({x - x0, x1 - x, z - z0, z1 - z});
}

// A square [-0.5, 0.5]^2 at height 1 (open: two triangles) casts [1, 2] x [-0.5, 0.5]; a closed
// box [-0.5, 0.5] x [1, 1.25] x [-0.5, 0.5] casts the hull of its top's and bottom's shadows,
// [1, 2.375] x [-0.5, 0.5]. Every boundary lies on a pixel edge.
struct Occluder {
    const char* name;
    Object object;
    double shadowEnd;
};
std::vector<Occluder> Occluders() {
    return {{"square", Rectangle(-0.5, 0.5, -0.5, 0.5, 1), 2.0},
            {"box", Box({-0.5, 1, -0.5}, {0.5, 1.25, 0.5}), 2.375}};
}
Outline OutlineOf(double shadowEnd) {
    return {[=](double x, double z) { return x > 1 && x < shadowEnd && std::abs(z) < 0.5; },
            [=](double x, double z) { return BoxDistance(x, z, 1, shadowEnd, -0.5, 0.5); },
            [](double x, double z) { return std::abs(x) < 0.5 && std::abs(z) < 0.5; }};
}

// Exact methods: every ground pixel agrees with the outline, in both renderers.
class ShadowOutline : public TargetTest {};

TEST_P(ShadowOutline, ExactMethodsCastTheSquareToThePixel) {
    for (ShadowMethod method : {ShadowMethod::kVolume, ShadowMethod::kProjected}) {
        for (const Occluder& occ : Occluders()) {
            Scene s = OutlineScene(method);
            s.objects.push_back(occ.object);
            const Outline outline = OutlineOf(occ.shadowEnd);
            const std::string what =
                std::string(occ.name) + (method == ShadowMethod::kVolume ? " volume" : " projected");
            const OutlineCheck ref = CheckOutline(s, ref::Render(s), outline, 0);
            EXPECT_EQ(ref.mismatches, 0) << what << ": reference";
            const OutlineCheck simd = CheckOutline(s, simd::Render(s, GetParam()), outline, 0);
            EXPECT_EQ(simd.mismatches, 0) << what << ": simd";
            // The shadow is there at all: (1 or 1.375) x 1 units of 32 x 32 pixels.
            EXPECT_EQ(ref.shadowed, int(std::lround((occ.shadowEnd - 1) * 32 * 32))) << what;
        }
    }
}

// A map decides per texel: with a 256-texel map over the scene's bounding sphere (diameter
// sqrt(4^2 + 1.25^2 + 4^2) = 5.79, texel 0.0226 units), the nearest texel's centre is within
// half a texel diagonal of the point in the light's view, and the ground stretches the light's
// view along x by 1/cos(theta) = |travel| / 1 = 1.80: mismatches lie within
// sqrt(2) * 0.0226 * 1.80 = 0.058 units (1.8 pixels) of the outline, and none beyond.
TEST_P(ShadowOutline, MapsMissOnlyWithinATexelOfTheOutline) {
    for (const Occluder& occ : Occluders()) {
        Scene s = OutlineScene(ShadowMethod::kMap);
        s.render.shadows.bias = 0.05;  // above the ground's acne threshold, 1.5 texel sqrt(2) / 2 = 0.024
        s.objects.push_back(occ.object);
        const double diameter = std::sqrt(4.0 * 4 + (occ.shadowEnd == 2.0 ? 1.0 : 1.5625) + 4 * 4);
        const double texel = diameter / s.render.shadows.mapSize;
        const double slack = std::sqrt(2.0) * texel * glm::length(kLightTravel);
        const OutlineCheck ref = CheckOutline(s, ref::Render(s), OutlineOf(occ.shadowEnd), slack);
        EXPECT_EQ(ref.farMismatches, 0) << occ.name << ": reference, " << ref.mismatches << " near the outline";
        const OutlineCheck simd = CheckOutline(s, simd::Render(s, GetParam()), OutlineOf(occ.shadowEnd), slack);
        EXPECT_EQ(simd.farMismatches, 0) << occ.name << ": simd, " << simd.mismatches << " near the outline";
        // And the mismatches stay a thin band: under 2 slack-widths of the perimeter.
        const double perimeter = 2 * (occ.shadowEnd - 1) + 2;
        EXPECT_LT(ref.mismatches, 2 * 2 * slack * perimeter / (kPixel * kPixel)) << occ.name;
    }
}
SLR_INSTANTIATE_FOR_ALL_TARGETS(ShadowOutline);

// Gouraud with shadows. A second directional light (intensity 0.5, travelling along
// (0, -1, 1.5)) makes the square cast [-0.5, 0.5] x [1, 2] as well. The ground's vertex terms are
// constant (face normals, directional lights, no highlight), so each ground sample's colour is
// known in advance: ka Ia + kd N.L (vis_A 1 + vis_B 0.5), N.L = 1 / |travel| for both lights: a
// sample in one light's shadow keeps the ambient term and the other light.
class GouraudShadows : public TargetTest {};

TEST_P(GouraudShadows, ASampleInALightsShadowKeepsTheAmbientAndTheOtherLight) {
    const Vec3 travelB{0, -1, 1.5};
    const double nDotL = 1 / glm::length(kLightTravel);
    const Outline a = OutlineOf(2.0);
    auto inB = [](double x, double z) { return std::abs(x) < 0.5 && z > 1 && z < 2; };
    auto distanceB = [](double x, double z) { return BoxDistance(x, z, -0.5, 0.5, 1, 2); };
    for (ShadowMethod method : {ShadowMethod::kVolume, ShadowMethod::kProjected, ShadowMethod::kMap}) {
        Scene s = OutlineScene(method);
        s.render.shading = Shading::kGouraud;
        s.render.shadows.bias = method == ShadowMethod::kMap ? 0.05 : 0.0;
        s.objects.push_back(Rectangle(-0.5, 0.5, -0.5, 0.5, 1));
        Light b;
        b.type = LightType::kDirectional;
        b.direction = travelB;
        b.intensity = Vec3(0.5);
        s.lights.push_back(b);
        // Maps miss within a texel of an outline (ShadowOutline.MapsMiss...: 0.058 units);
        // the exact methods nowhere.
        const double slack = method == ShadowMethod::kMap ? 0.058 : 0.0;
        ref::RenderOutputs out;
        out.wantSamples = true;
        const Image reference = ref::Render(s, &out);
        const Image frame = simd::Render(s, GetParam());
        const std::string what = method == ShadowMethod::kVolume      ? "volume"
                                 : method == ShadowMethod::kProjected ? "projected"
                                                                      : "map";
        int lit = 0, shadowedA = 0, shadowedB = 0;
        for (int j = 0; j < s.height; ++j)
            for (int i = 0; i < s.width; ++i) {
                const Vec3 p = GroundPoint(s, i, j);
                if (a.hidden(p.x, p.z) || a.distance(p.x, p.z) <= slack || distanceB(p.x, p.z) <= slack) continue;
                const double visA = a.inShadow(p.x, p.z) ? 0 : 1, visB = inB(p.x, p.z) ? 0 : 1;
                const double expected = 0.2 + 0.6 * nDotL * (visA + 0.5 * visB);
                lit += visA + visB == 2, shadowedA += visA == 0, shadowedB += visB == 0;
                // The reference in double: a few roundings of terms below 1.
                EXPECT_NEAR(reference.Colour(i, j).g, expected, 1e-14) << what << " reference at " << i << ", " << j;
                // The kernel in float: the ambient term, two terms and two fma sums, each
                // rounded once, all below 0.54: 5 x 2^-24 x 0.54 < 2e-7.
                EXPECT_NEAR(frame.Colour(i, j).g, expected, 2e-7) << what << " simd at " << i << ", " << j;
            }
        // Each light's whole shadow (32 x 32 pixels) less the slack's band round it, and light
        // around.
        const int inner = 32 - 2 * int(std::ceil(slack / kPixel));
        EXPECT_GE(shadowedA, inner * inner) << what;
        EXPECT_GE(shadowedB, inner * inner) << what;
        EXPECT_GT(lit, 4000) << what;
        const simd::Agreement agreement =
            simd::CompareToReference(s, out.triangles, reference, out.samples, frame, nullptr, out.shadows);
        EXPECT_TRUE(agreement.Passed()) << what << ": " << agreement.Summary();
    }
}
SLR_INSTANTIATE_FOR_ALL_TARGETS(GouraudShadows);

// Acne and peter-panning. A plane in a shadow map stores the depth at texel centres; a point
// elsewhere in the texel is deeper or shallower by the depth gradient tan(theta) times its
// offset, at most tan(theta) * texel * sqrt(2) / 2 (the offset's component along the gradient
// is <= half the texel's diagonal). With less bias than that (plus the float depth's rounding),
// roughly half the lit plane shadows itself; with more, none of it does. A thin occluder at
// height h is |travel| / |travel.y| * h = 1.80 h along the light from the ground, so its shadow
// vanishes once the bias exceeds that.
class BiasThresholds : public TargetTest {};

TEST_P(BiasThresholds, AcneBelowTheDerivedBiasNoneAbove) {
    Scene s = OutlineScene(ShadowMethod::kMap);
    s.render.shadows.slopeBias = 0;  // the constant bias's own threshold
    // The ground alone: bounding sphere diameter sqrt(4^2 + 4^2) = 5.66.
    const double texel = std::sqrt(32.0) / s.render.shadows.mapSize;
    const double tanTheta = 1.5;  // the ground normal (0, 1, 0) against the light (1.5, -1, 0)
    const double maxDepth = std::sqrt(32.0) + 1 + std::sqrt(32.0);  // eye at 2r + 1 from the centre
    // The SIMD lookup's float depth (oracle/error_budget.h kMapTolerance) adds to the rounding.
    const double threshold = tanTheta * texel * std::sqrt(2.0) / 2 + simd::kMapTolerance * (2 * maxDepth + 1);
    auto acne = [&](double bias, bool useSimd) {
        s.render.shadows.bias = bias;
        const Image img = useSimd ? simd::Render(s, GetParam()) : ref::Render(s);
        int n = 0, ground = 0;
        for (int j = 0; j < s.height; ++j)
            for (int i = 0; i < s.width; ++i) ++ground, n += Shadowed(img, i, j);
        return double(n) / ground;
    };
    for (bool useSimd : {false, true}) {
        const char* who = useSimd ? "simd" : "reference";
        EXPECT_GT(acne(0.0, useSimd), 0.25) << who << ": no acne without bias";
        EXPECT_GT(acne(0.5 * threshold, useSimd), 0.0) << who << ": no acne at half the threshold";
        EXPECT_EQ(acne(threshold, useSimd), 0.0) << who << ": acne at the threshold " << threshold;
    }
}

TEST_P(BiasThresholds, PeterPanningBeyondTheOccludersHeight) {
    const double height = 0.05, distance = glm::length(kLightTravel) / 1.0 * height;  // 0.0901
    Scene s = OutlineScene(ShadowMethod::kMap);
    s.render.shadows.slopeBias = 0;  // the constant bias's own peter-panning
    s.render.shadows.mapSize = 1024;
    s.objects.push_back(Rectangle(-0.5, 0.5, -0.5, 0.5, height));
    auto shadowed = [&](double bias, bool useSimd) {
        s.render.shadows.bias = bias;
        const Image img = useSimd ? simd::Render(s, GetParam()) : ref::Render(s);
        int n = 0;
        for (int j = 0; j < s.height; ++j)
            for (int i = 0; i < s.width; ++i) {
                const Vec3 p = GroundPoint(s, i, j);
                if (p.x > 0.5 && Shadowed(img, i, j)) ++n;  // beyond the square's footprint
            }
        return n;
    };
    // The shadow is [-0.5 + 0.075, 0.5 + 0.075] x [-0.5, 0.5]; beyond x = 0.5: 0.075 x 1 units.
    const int expected = int(std::lround(0.075 / kPixel)) * 32;
    for (bool useSimd : {false, true}) {
        const char* who = useSimd ? "simd" : "reference";
        EXPECT_NEAR(shadowed(0.9 * distance, useSimd), expected, 2 * 32) << who << ": the shadow at 0.9 h";
        EXPECT_EQ(shadowed(1.1 * distance, useSimd), 0) << who << ": the shadow at 1.1 h";
    }
}
SLR_INSTANTIATE_FOR_ALL_TARGETS(BiasThresholds);

// Z-fail against z-pass. The bundled scene puts the camera inside a box's shadow volume: z-pass
// counting starts one short there and inverts every shadow it sees; z-fail counts behind the
// surface and agrees with the exact reference. With the camera outside every volume, the two
// give the same image: along any pixel ray the signed crossings of a closed volume sum to zero,
// so those in front are minus those behind.
Image RenderWith(const Scene& scene, simd::Target target, simd::Renderer::StencilCounting counting) {
    simd::Renderer r(scene, target);
    r.SetStencilCounting(counting);
    r.RenderFrame();
    return r.ToImage();
}

class StencilCounting : public TargetTest {};

TEST_P(StencilCounting, ZFailIsRightWithTheCameraInAVolumeZPassIsNot) {
    const Scene scene = LoadSceneFile(std::string(SLR_SOURCE_DIR) + "/scenes/shadows_camera_in_volume.json");
    ASSERT_EQ(scene.render.shadows.method, ShadowMethod::kVolume);
    // The scene is what it says: the segment from the eye to the light is blocked.
    const WorldGeometry world = BuildWorldGeometry(scene);
    const std::vector<LightSample> lights = ExpandLights(scene.lights);
    const auto model = ref::ShadowModel::Create(scene, world, lights);
    std::vector<double> vis(lights.size());
    model->Evaluate({scene.camera.eye, scene.camera.eye, {0, 1, 0}, ~0u, false, 0, 0}, vis.data());
    ASSERT_EQ(vis[0], 0.0) << "the camera is not inside a shadow volume";

    ref::RenderOutputs out;
    out.wantSamples = true;
    const Image reference = ref::Render(scene, &out);
    using C = simd::Renderer::StencilCounting;
    const simd::Agreement zFail = simd::CompareToReference(
        scene, out.triangles, reference, out.samples, RenderWith(scene, GetParam(), C::kZFail), nullptr, out.shadows);
    EXPECT_TRUE(zFail.Passed()) << zFail.Summary();
    const simd::Agreement zPass = simd::CompareToReference(
        scene, out.triangles, reference, out.samples, RenderWith(scene, GetParam(), C::kZPass), nullptr, out.shadows);
    EXPECT_GT(zPass.colourFailures, zPass.covered / 4) << zPass.Summary();
}

TEST_P(StencilCounting, ZPassEqualsZFailWithTheCameraOutside) {
    const Scene scene = LoadSceneFile(std::string(SLR_SOURCE_DIR) + "/scenes/shadows_volume.json");
    using C = simd::Renderer::StencilCounting;
    const Image a = RenderWith(scene, GetParam(), C::kZFail), b = RenderWith(scene, GetParam(), C::kZPass);
    int shadowedSomewhere = 0;
    const Image unshadowed = [&] {
        Scene s = scene;
        s.render.shadows.method = ShadowMethod::kNone;
        return simd::Render(s, GetParam());
    }();
    for (std::size_t k = 0; k < a.rgb.size(); ++k) {
        ASSERT_EQ(a.rgb[k], b.rgb[k]) << "pixel " << k / 3;
        shadowedSomewhere += a.rgb[k] < unshadowed.rgb[k];
    }
    EXPECT_GT(shadowedSomewhere, 1000);
}
SLR_INSTANTIATE_FOR_ALL_TARGETS(StencilCounting);

// Penumbrae. An opaque half-plane x < 0 at height 1 over the ground, lit by an area light of
// width w centred at (-3, 3, 0) with n = 8 samples along x: sample k at x_k = -3 + d_k,
// d_k = ((k + 0.5) / 8 - 0.5) w, casts the edge onto the ground at x = 1.5 - d_k / 2, so the
// penumbra (some samples blocked, some not) is 1.5 -+ 7w/32: 7w/16 units, 14w pixels (32 per
// unit). Widths w = 2/7, 4/7, 8/7 put its ends on pixel edges: 4, 8 and 16 pixels.
Scene PenumbraScene(double width) {
    Scene s;
    s.width = 128;
    s.height = 64;
    s.camera.projection = Projection::kOrthographic;
    s.camera.eye = {2, 5, 0};
    s.camera.target = {2, 0, 0};
    s.camera.up = {0, 0, -1};
    s.camera.height = 2;
    s.camera.nearPlane = 1;
    s.camera.farPlane = 10;
    s.ambient = Vec3(1);
    s.materials = {MakeMaterial(Vec3(0.2), Vec3(0.6), 0, 1)};
    s.objects = {Rectangle(0, 4, -1, 1, 0), Rectangle(-3, 0, -3, 3, 1)};
    Light light;
    light.type = LightType::kArea;
    light.center = {-3, 3, 0};
    light.u = {width, 0, 0};
    light.v = {0, 0, 0.01};
    light.samplesU = 8;
    light.samplesV = 1;
    s.lights = {light};
    s.render.shading = Shading::kFlat;
    s.render.shadows.method = ShadowMethod::kVolume;
    return s;
}

// Pixels of the middle row whose light is partly blocked: between the shadowed and the lit
// colour of the same pixel.
int PenumbraPixels(const Scene& s, const std::function<Image(const Scene&)>& render) {
    Scene unshadowed = s;
    unshadowed.render.shadows.method = ShadowMethod::kNone;
    const Image with = render(s), without = render(unshadowed);
    const int j = s.height / 2;
    int n = 0;
    for (int i = 0; i < s.width; ++i) {
        const double c = with.Colour(i, j).g, lit = without.Colour(i, j).g, dark = 0.2;
        n += c > dark + 1e-5 && c < lit - 1e-5;
    }
    return n;
}

class Penumbra : public TargetTest {};

TEST_P(Penumbra, WidthGrowsWithTheLightAsSimilarTrianglesSay) {
    for (auto [width, pixels] : {std::pair{2.0 / 7, 4}, {4.0 / 7, 8}, {8.0 / 7, 16}}) {
        const Scene s = PenumbraScene(width);
        EXPECT_EQ(PenumbraPixels(s, [](const Scene& sc) { return ref::Render(sc); }), pixels)
            << "reference, w " << width;
        EXPECT_EQ(PenumbraPixels(s, [&](const Scene& sc) { return simd::Render(sc, GetParam()); }), pixels)
            << "simd, w " << width;
    }
}
SLR_INSTANTIATE_FOR_ALL_TARGETS(Penumbra);

}  // namespace
}  // namespace slr::test
