// SPDX-License-Identifier: MIT
// Scenes with closed-form pixel values, computed here from the textbook formulas and an
// independent camera model (tests/common/scene_builders.h), never from the renderer's code.
#include <cmath>

#include <gtest/gtest.h>

#include "reference/renderer.h"
#include "tests/common/scene_builders.h"

namespace slr::test {
namespace {

// Tolerance of the analytic checks. Every expected value and every rendered value is a chain of
// fewer than ~100 double operations on O(1) quantities (relative error 2^-53 = 1.1e-16 each),
// plus the interpolants, which the span walk accumulates over at most W = 128 incremental steps
// (another 128 roundings of values <= ~10). pow(x, n) multiplies a relative error by n <= 60.
// Bound: (100 + 128*10) * 60 * 1.1e-16 = 9.1e-12; measured errors are around 1e-14.
constexpr double kAnalyticTolerance = 1e-11;

constexpr int kW = 64, kH = 48;

// Orthographic camera looking down -z with one world unit per pixel: the quad corners at
// (+-32, +-24) fall exactly on pixel corners, so snapping changes nothing.
Scene OrthoQuadScene() {
    Scene s;
    s.width = kW;
    s.height = kH;
    s.camera.projection = Projection::kOrthographic;
    s.camera.eye = {0, 0, 10};
    s.camera.target = {0, 0, 0};
    s.camera.height = kH;
    s.camera.nearPlane = 1;
    s.camera.farPlane = 20;
    s.ambient = {0.5, 0.6, 0.7};
    s.materials = {MakeMaterial({0.1, 0.2, 0.3}, {0.5, 0.6, 0.7}, 0.4, 13)};
    s.objects = {TrianglesObject({{-32, -24, 0}, {32, -24, 0}, {32, 24, 0}, {-32, 24, 0}}, {{0, 1, 2}, {0, 2, 3}},
                                 NormalMode::kAverage)};
    return s;
}

// World position of pixel (i, j)'s sample on the plane z = 0 of OrthoQuadScene.
Vec3 OrthoSample(int i, int j) { return {i + 0.5 - kW / 2.0, kH / 2.0 - (j + 0.5), 0}; }

Vec3 TextbookColour(const Scene& s, const Vec3& p, const Vec3& n, const Vec3& v, bool blinn) {
    const Material& m = s.materials[0];
    Vec3 c = s.ambient * m.ka;
    for (const Light& light : s.lights) {
        Vec3 l;
        double att = 1;
        if (light.type == LightType::kDirectional) {
            l = -glm::normalize(light.direction);
        } else {
            const double r = glm::length(light.position - p);
            l = (light.position - p) / r;
            if (light.attenuation) att = 1 / (r + *light.attenuation);
        }
        const double nl = glm::dot(n, l);
        if (nl <= 0) continue;
        double spec;
        if (blinn) {
            spec = std::max(0.0, glm::dot(n, glm::normalize(l + v)));
        } else {
            spec = std::max(0.0, glm::dot(2 * nl * n - l, v));
        }
        c += att * light.intensity * (m.kd * nl + m.ks * std::pow(spec, m.n));
    }
    return c;
}

void ExpectColour(const Image& img, int i, int j, const Vec3& expected) {
    ASSERT_TRUE(img.Covered(i, j)) << "pixel " << i << "," << j;
    const Vec3 got = img.Colour(i, j);
    for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(got[c], expected[c], kAnalyticTolerance) << "pixel " << i << "," << j << " channel " << c;
}

class DirectionalQuad : public ::testing::TestWithParam<std::tuple<Shading, SpecularModel>> {};

TEST_P(DirectionalQuad, EveryPixelEqualsTheFormula) {
    Scene s = OrthoQuadScene();
    Light light;
    light.type = LightType::kDirectional;
    light.direction = {-1, -2, -3};
    light.intensity = {0.9, 0.8, 0.7};
    s.lights = {light};
    s.render.shading = std::get<0>(GetParam());
    s.render.specular = std::get<1>(GetParam());
    const Image img = ref::Render(s);
    // N = +z, L = (1,2,3)/sqrt(14), V = +z: one colour for the whole quad.
    const Vec3 expected =
        TextbookColour(s, {0, 0, 0}, {0, 0, 1}, {0, 0, 1}, s.render.specular == SpecularModel::kBlinn);
    for (int j = 0; j < kH; ++j)
        for (int i = 0; i < kW; ++i) ExpectColour(img, i, j, expected);
}

INSTANTIATE_TEST_SUITE_P(AllShadings, DirectionalQuad,
                         ::testing::Combine(::testing::Values(Shading::kFlat, Shading::kGouraud, Shading::kPhong),
                                            ::testing::Values(SpecularModel::kPhong, SpecularModel::kBlinn)));

TEST(PointLight, DiffuseFalloffWithAttenuation) {
    for (Shading shading : {Shading::kFlat, Shading::kPhong}) {
        Scene s = OrthoQuadScene();
        s.materials[0].ks = Vec3(0);
        Light light;
        light.position = {3.5, -2.5, 6};
        light.intensity = {2, 3, 4};
        light.attenuation = 2;
        s.lights = {light};
        s.render.shading = shading;
        const Image img = ref::Render(s);
        for (int j = 0; j < kH; ++j) {
            for (int i = 0; i < kW; ++i) {
                const Vec3 p = OrthoSample(i, j);
                const double r = glm::length(light.position - p);
                // N.L = h / r; att = 1 / (r + l).
                const Vec3 expected =
                    s.ambient * s.materials[0].ka + light.intensity * s.materials[0].kd * (6 / r) / (r + 2);
                ExpectColour(img, i, j, expected);
            }
        }
    }
}

TEST(PointLight, NoAttenuationMeansNoFalloffInIntensity) {
    Scene s = OrthoQuadScene();
    s.materials[0].ks = Vec3(0);
    Light light;
    light.position = {0.5, 0.5, 4};
    s.lights = {light};
    const Image img = ref::Render(s);
    // The pixel right below the light has N.L = 1 exactly.
    const Vec3 below = img.Colour(32, 23);
    const Vec3 expected = s.ambient * s.materials[0].ka + s.materials[0].kd;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(below[c], expected[c], kAnalyticTolerance);
}

// A perspective view of the plane z = 0 whose quad corners are the back-projections of the
// image corners, so they snap exactly onto the image corners.
Scene PerspectivePlaneScene(int w, int h) {
    Scene s;
    s.width = w;
    s.height = h;
    s.camera.eye = {0.3, -2, 6};
    s.camera.target = {0, 0, 0};
    s.camera.fovYDeg = 40;
    s.camera.nearPlane = 0.5;
    s.camera.farPlane = 50;
    s.ambient = Vec3(0);
    s.materials = {MakeMaterial(Vec3(0), Vec3(0), 1.0, 50)};
    std::vector<Vec3> corners;
    for (auto [sx, sy] : {std::pair{0.0, 0.0}, {0.0, double(h)}, {double(w), double(h)}, {double(w), 0.0}})
        corners.push_back(Intersect(PixelRay(s.camera, w, h, sx, sy), {0, 0, 1}, 0));
    s.objects = {TrianglesObject(corners, {{0, 1, 2}, {0, 2, 3}}, NormalMode::kAverage)};
    return s;
}

TEST(Highlight, PeakAtTheMirrorPointForPhongAndBlinn) {
    const int w = 96, h = 80;
    Light light;
    light.position = {1.2, 0.8, 3};
    std::array<std::size_t, 2> brightCount{};
    for (SpecularModel model : {SpecularModel::kPhong, SpecularModel::kBlinn}) {
        Scene s = PerspectivePlaneScene(w, h);
        s.lights = {light};
        s.render.specular = model;
        const Image img = ref::Render(s);
        // Mirror point of the light in the plane z = 0 as seen from the eye.
        const Vec3 e = s.camera.eye, l = light.position;
        const Vec3 mirror = (e * l.z + l * e.z) / (e.z + l.z);
        double best = -1, bestDistance = 1e9;
        int bi = -1, bj = -1, ni = -1, nj = -1;
        for (int j = 0; j < h; ++j) {
            for (int i = 0; i < w; ++i) {
                const Vec3 p = Intersect(PixelRay(s.camera, w, h, i + 0.5, j + 0.5), {0, 0, 1}, 0);
                const Vec3 expected =
                    TextbookColour(s, p, {0, 0, 1}, glm::normalize(e - p), model == SpecularModel::kBlinn);
                ExpectColour(img, i, j, expected);
                const double v = img.Colour(i, j).x;
                brightCount[model == SpecularModel::kBlinn] += v > 0.5;
                if (v > best) best = v, bi = i, bj = j;
                const double d = glm::length(p - mirror);
                if (d < bestDistance) bestDistance = d, ni = i, nj = j;
            }
        }
        EXPECT_EQ(bi, ni) << "peak column";
        EXPECT_EQ(bj, nj) << "peak row";
        EXPECT_GT(best, 0.9);
    }
    // Same exponent: the halfway vector's angle to N is about half of R's angle to V, so
    // Blinn's highlight is the wider one.
    EXPECT_GT(brightCount[1], 2 * brightCount[0]);
}

// Gouraud: the test lights the three vertices itself and interpolates with barycentric
// coordinates of the pixel centre (orthographic, so screen and perspective agree).
TEST(Gouraud, InterpolatesTheVertexIntensities) {
    Scene s = OrthoQuadScene();
    Light light;
    light.position = {-10, 5, 8};
    s.lights = {light};
    const std::vector<Vec3> pos = {{-30, -20, 0}, {28, -16, 0}, {-4, 22, 0}};
    const std::vector<Vec3> nrm = {glm::normalize(Vec3(0.3, 0.1, 1)), glm::normalize(Vec3(-0.2, 0.4, 1)),
                                   glm::normalize(Vec3(0.1, -0.5, 1))};
    s.objects = {TrianglesObject(pos, {{0, 1, 2}}, NormalMode::kFile, nrm)};
    s.render.shading = Shading::kGouraud;
    std::array<Vec3, 3> vc;
    for (int k = 0; k < 3; ++k) vc[k] = TextbookColour(s, pos[k], nrm[k], {0, 0, 1}, false);
    for (Interpolation interp : {Interpolation::kScreen, Interpolation::kPerspective}) {
        s.render.interpolation = interp;
        const Image img = ref::Render(s);
        int covered = 0;
        for (int j = 0; j < kH; ++j) {
            for (int i = 0; i < kW; ++i) {
                if (!img.Covered(i, j)) continue;
                ++covered;
                const Vec3 p = OrthoSample(i, j);
                const auto cross = [](Vec3 a, Vec3 b) { return a.x * b.y - a.y * b.x; };
                const double area = cross(pos[1] - pos[0], pos[2] - pos[0]);
                const double b1 = cross(p - pos[0], pos[2] - pos[0]) / area;
                const double b2 = cross(pos[1] - pos[0], p - pos[0]) / area;
                ExpectColour(img, i, j, (1 - b1 - b2) * vc[0] + b1 * vc[1] + b2 * vc[2]);
            }
        }
        EXPECT_GT(covered, 900);
    }
}

TEST(TwoSided, BackFaceIsLitWithTheFlippedNormal) {
    Scene s = OrthoQuadScene();
    // Clockwise seen from the camera: the face normal points away (-z).
    s.objects[0].mesh.indices = {{0, 2, 1}, {0, 3, 2}};
    Light light;
    light.type = LightType::kDirectional;
    light.direction = {-1, -2, -3};
    s.lights = {light};
    for (Shading shading : {Shading::kFlat, Shading::kGouraud, Shading::kPhong}) {
        s.render.shading = shading;
        s.render.twoSided = true;
        const Image lit = ref::Render(s);
        ExpectColour(lit, 10, 10, TextbookColour(s, {}, {0, 0, 1}, {0, 0, 1}, false));
        s.render.twoSided = false;  // N = -z: N.L < 0, only the ambient term remains
        const Image unlit = ref::Render(s);
        ExpectColour(unlit, 10, 10, s.ambient * s.materials[0].ka);
        s.render.cull = Cull::kBack;
        const Image culled = ref::Render(s);
        EXPECT_FALSE(culled.Covered(10, 10));
        s.render.cull = Cull::kNone;
    }
}

TEST(DepthTest, NearerWinsWhateverTheOrder) {
    Scene s = OrthoQuadScene();
    s.materials.push_back(MakeMaterial({1, 0, 0}, {0, 0, 0}, 0, 1));
    s.materials.push_back(MakeMaterial({0, 1, 0}, {0, 0, 0}, 0, 1));
    s.ambient = Vec3(1);
    Object nearQuad = TrianglesObject({{-8, -8, 2}, {8, -8, 2}, {8, 8, 2}, {-8, 8, 2}}, {{0, 1, 2}, {0, 2, 3}});
    Object farQuad = nearQuad;
    for (auto& p : farQuad.mesh.positions) p.z = -2;
    nearQuad.material = 1;
    farQuad.material = 2;
    for (bool nearFirst : {true, false}) {
        s.objects = nearFirst ? std::vector<Object>{nearQuad, farQuad} : std::vector<Object>{farQuad, nearQuad};
        const Image img = ref::Render(s);
        EXPECT_EQ(img.Colour(32, 24), Vec3(1, 0, 0));
        EXPECT_NEAR(img.depth[img.Index(32, 24)], 8.0, 1e-12);  // eye at z = 10, quad at z = 2
    }
    // Coincident surfaces: strictly-less keeps the first one drawn.
    s.objects = {nearQuad, nearQuad};
    s.objects[1].material = 2;
    EXPECT_EQ(ref::Render(s).Colour(32, 24), Vec3(1, 0, 0));
}

}  // namespace
}  // namespace slr::test
