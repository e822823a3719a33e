// SPDX-License-Identifier: MIT
// Scanned polygons: the textbook's edge and span formulas on a quad whose values are worked out
// by hand below, in the edge walk and in both renderers; what is drawn as a fan and why; and the
// interpolation's dependence on the polygon's rotation on screen, which the fan does not have.
#include <cmath>

#include <gtest/gtest.h>

#include "core/polygon_scan.h"
#include "oracle/error_budget.h"
#include "reference/renderer.h"
#include "simd/dispatch.h"
#include "simd/renderer.h"
#include "tests/common/scene_builders.h"

namespace slr::test {
namespace {

// Every value below is a handful of double operations on numbers of size <= 16.
constexpr double kHandTolerance = 1e-13;

// The quad, in pixels (y down), listed clockwise on screen: 1 top, 2 right, 3 bottom, 4 left,
// with intensities I1..I4. Corners at half pixels are exact in Fixed.8 (no snapping).
struct Corner {
    double x, y, intensity;
};
constexpr Corner kQuad[4] = {{6, 0.5, 0.0}, {14, 4.5, 1.0}, {10, 12.5, 0.5}, {2, 8.5, 0.25}};

ScreenPolygon QuadPolygon() {
    ScreenPolygon p;
    for (const Corner& c : kQuad) {
        ScreenVertex v;
        v.x = std::int64_t(c.x * 256), v.y = std::int64_t(c.y * 256);
        p.v.push_back(v);
    }
    return p;
}

// Worked by hand with the textbook's I_a = [I_1 (y_s - y_2) + I_2 (y_1 - y_s)] / (y_1 - y_2) and
// I_s = I_a + (x_s - x_a) (I_b - I_a) / (x_b - x_a):
//  row 2 (y_s = 2.5): left edge 1-4 at x 5, I 0.0625; right edge 1-2 at x 10, I 0.5;
//    step 0.4375 / 5 = 0.0875; pixel 5's centre (x_s = 5.5): 0.10625.
//  row 6 (y_s = 6.5): left edge 1-4 at x 3, I 0.1875; right edge 2-3 at x 13, I 0.875;
//    step 0.06875; pixel 8's centre: 0.1875 + 5.5 * 0.06875 = 0.565625.
//  row 10 (y_s = 10.5): left edge 4-3 at x 6, I 0.375; right edge 2-3 at x 11, I 0.625; step 0.05.
struct HandRow {
    int row;
    double xa, ia, xb, ib, step;
    int pixel;
    double atPixel;
};
constexpr HandRow kHandRows[] = {{2, 5, 0.0625, 10, 0.5, 0.0875, 5, 0.10625},
                                 {6, 3, 0.1875, 13, 0.875, 0.06875, 8, 0.565625},
                                 {10, 6, 0.375, 11, 0.625, 0.05, 6, 0.4}};

TEST(PolygonRows, TheTextbooksEdgeAndSpanValuesOfAQuad) {
    std::vector<double> values;
    for (const Corner& c : kQuad) values.push_back(c.intensity);
    const PolygonRows rows(QuadPolygon(), values, 1, 16);
    EXPECT_EQ(rows.RowBegin(), 0);  // y_s = 0.5 touches the top corner
    EXPECT_EQ(rows.RowEnd(), 13);   // y_s = 12.5 touches the bottom one
    for (const HandRow& h : kHandRows) {
        SCOPED_TRACE(h.row);
        EXPECT_NEAR(rows.Xa(h.row), h.xa, kHandTolerance);
        EXPECT_NEAR(rows.Xb(h.row), h.xb, kHandTolerance);
        EXPECT_NEAR(rows.Ia(h.row)[0], h.ia, kHandTolerance);
        EXPECT_NEAR(rows.Ib(h.row)[0], h.ib, kHandTolerance);
        double start, step;
        rows.Span(h.row, h.pixel, &start, &step);
        EXPECT_NEAR(step, h.step, kHandTolerance);
        EXPECT_NEAR(start, h.atPixel, kHandTolerance);
    }
    // The top corner's row: both crossings at the corner, with its value; no step.
    double start, step;
    rows.Span(0, 6, &start, &step);
    EXPECT_EQ(rows.Xa(0), 6.0);
    EXPECT_EQ(rows.Xb(0), 6.0);
    EXPECT_EQ(step, 0.0);
    EXPECT_EQ(start, 0.0);
}

// The quad as a scene: an orthographic camera with one world unit per pixel, Gouraud shading
// lit head-on by a directional light with kd = 1 and no ambient, so that a vertex's colour is
// N.L = its intensity: each corner's normal is tilted so that its z component is the intensity.
// size x size pixels, one world unit per pixel, looking down -z at (centre, centre); one white
// material (kd 1, nothing else) lit head-on by a directional light of intensity 1.
Scene HeadOnScene(int size, double centre) {
    Scene s;
    s.width = s.height = size;
    s.camera.projection = Projection::kOrthographic;
    s.camera.eye = {centre, centre, 10};
    s.camera.target = {centre, centre, 0};
    s.camera.height = size;
    s.camera.nearPlane = 1, s.camera.farPlane = 20;
    Light light;
    light.type = LightType::kDirectional;
    light.direction = {0, 0, -1};
    s.lights = {light};
    s.materials = {MakeMaterial({0, 0, 0}, {1, 1, 1}, 0, 1)};
    s.render.shading = Shading::kGouraud;
    s.render.interpolation = Interpolation::kScreen;
    return s;
}

Scene QuadScene(PolygonMode mode) {
    Scene s = HeadOnScene(16, 8);
    Object o;
    for (const Corner& c : kQuad) {
        o.mesh.positions.push_back({c.x, 16 - c.y, 0});  // y up in the world
        // (1e-3 at the top corner: a normal of z 0 is lit by nothing, exactly: the hand value
        // is then I1 = 1e-3; the tables above use 0, so the checks below subtract it.)
        const double z = std::max(c.intensity, 1e-3);
        o.mesh.normals.push_back({std::sqrt(1 - z * z), 0, z});
    }
    AddFace(o.mesh, {0, 3, 2, 1});  // counter-clockwise as seen (front-facing), from corner 1
    o.normals = NormalMode::kFile;
    s.objects = {o};
    s.render.polygons = mode;
    return s;
}

// Pixel (8, 6): scanned, 0.565625 (row 6 above); the fan (1, 2, 3), (1, 3, 4) puts it in
// triangle 1-2-3 (the diagonal 1-3 crosses y_s = 6.5 at x = 8) with barycentrics of corners 2
// and 3 of 0.075 and 0.475: 0.075 + 0.475 * 0.5 = 0.3125. The direction of interpolation.
TEST(ScannedPolygon, BothRenderersDrawTheTextbooksValueAndTheFanItsOwn) {
    const double top = 1e-3;  // corner 1's intensity in the scene (QuadScene)
    // Pixel (8, 6)'s weight of corner 1: scanned (1 - 6/8 on edge 1-4: 0.25, times the span's
    // left end's 1 - 5.5/10) 0.1125; in the fan 1 - 0.075 - 0.475 = 0.45.
    const double scanned = 0.565625 + 0.1125 * top, fan = 0.3125 + 0.45 * top;
    for (PolygonMode mode : {PolygonMode::kScan, PolygonMode::kTriangulate}) {
        SCOPED_TRACE(mode == PolygonMode::kScan ? "scan" : "triangulate");
        const Scene scene = QuadScene(mode);
        ref::RenderOutputs out;
        out.wantSamples = true;
        const Image reference = ref::Render(scene, &out);
        EXPECT_EQ(out.stats.polygons.scanned, mode == PolygonMode::kScan ? 1u : 0u);
        EXPECT_NEAR(reference.Colour(8, 6).r, mode == PolygonMode::kScan ? scanned : fan, kHandTolerance);
        for (const auto& t : simd::Targets()) {
            if (!t.available) continue;
            SCOPED_TRACE(t.name);
            simd::Renderer renderer(scene, t.target);
            renderer.RenderFrame();
            const simd::Agreement a =
                simd::CompareToReference(scene, out.triangles, reference, out.samples, renderer.ToImage());
            EXPECT_TRUE(a.Passed()) << a.Summary();
            EXPECT_GT(a.covered, 60u);
        }
    }
}

// The same samples are covered, with the same triangles' ids, scanned or as fans: the sphere of
// quads, seen so that it fills part of the frame.
TEST(ScannedPolygon, CoversExactlyTheSamplesOfItsFan) {
    Scene s = PerspectiveScene(96, 80, {0.4, 0.7, 3.2}, 45, {0.1, 0.1, 0.1});
    Light light;
    light.position = {3, 4, 5};
    s.lights = {light};
    s.materials = {MakeMaterial({1, 1, 1}, {0.7, 0.5, 0.3}, 0.4, 20)};
    Object sphere;
    sphere.mesh = TessellateSphere({0, 0, 0}, 1, 10, 7, true);
    s.objects = {sphere};
    for (Shading shading : {Shading::kFlat, Shading::kGouraud, Shading::kPhong}) {
        s.render.shading = shading;
        s.render.polygons = PolygonMode::kScan;
        ref::RenderOutputs out;
        const Image scanned = ref::Render(s, &out);
        EXPECT_EQ(out.stats.polygons.scanned + out.stats.polygons.culled, 10u * 5u);
        s.render.polygons = PolygonMode::kTriangulate;
        const Image fan = ref::Render(s);
        EXPECT_EQ(scanned.triangle, fan.triangle);
        std::size_t covered = 0, differ = 0;
        for (std::size_t i = 0; i < fan.triangle.size(); ++i) {
            covered += fan.triangle[i] != kNoTriangle;
            differ += fan.triangle[i] != kNoTriangle &&
                      fan.Colour(int(i % 96), int(i / 96)) != scanned.Colour(int(i % 96), int(i / 96));
        }
        EXPECT_GT(covered, 2000u);
        // Flat shading lights the face normal: only rounding can differ; Gouraud and Phong
        // interpolate otherwise on most samples of a quad that is not a parallelogram on screen.
        if (shading != Shading::kFlat) {
            EXPECT_GT(differ, covered / 2);
        }
    }
}

// What is drawn as a fan, and why: a vertex behind the camera (clipped), a back face culled, a
// polygon seen edge-on (no area), and one that snapping bends (a sliver less than 1/256 px
// thick whose middle vertex rounds to the far side of its chord).
TEST(ScannedPolygon, FansAreDrawnWhereTheScanDoesNotApplyAndCounted) {
    Scene s = PerspectiveScene(64, 64, {0, 0, 5}, 45, {0, 0, 0});
    s.materials = {MakeMaterial({1, 1, 1}, {0, 0, 0}, 0, 1)};
    auto polygon = [](std::vector<Vec3> p) {
        Object o;
        o.mesh.positions = std::move(p);
        std::vector<std::uint32_t> face(o.mesh.positions.size());
        for (std::size_t k = 0; k < face.size(); ++k) face[k] = std::uint32_t(k);
        AddFace(o.mesh, face);
        return o;
    };
    s.objects = {polygon({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}),   // scanned
                 polygon({{-1, -1, 0}, {-1, 1, 0}, {1, 1, 0}, {1, -1, 0}}),   // back-facing
                 polygon({{-1, -1, 0}, {1, -1, 0}, {1, 1, 9}, {-1, 1, 9}}),   // through the camera plane
                 polygon({{0, -1, -1}, {0, 1, -1}, {0, 1, 1}, {0, -1, 1}})};  // edge-on
    const WorldGeometry world = BuildWorldGeometry(s);
    const CameraTransform camera = MakeCameraTransform(s.camera, s.width, s.height);
    PolygonStats stats;
    auto polygons = ProjectPolygons(camera, world, Cull::kBack, {}, &stats);
    ASSERT_EQ(polygons.size(), 4u);
    EXPECT_EQ(polygons[0].fate, ScreenPolygon::Fate::kScanned);
    EXPECT_EQ(polygons[1].fate, ScreenPolygon::Fate::kCulled);
    EXPECT_EQ(polygons[2].fate, ScreenPolygon::Fate::kClipped);
    EXPECT_EQ(polygons[3].fate, ScreenPolygon::Fate::kDegenerate);
    EXPECT_EQ(stats.scanned, 1u);
    EXPECT_EQ(stats.culled, 1u);
    EXPECT_EQ(stats.clipped, 1u);
    EXPECT_EQ(stats.degenerate, 1u);
    polygons = ProjectPolygons(camera, world, Cull::kNone, {}, &stats);
    EXPECT_EQ(polygons[1].fate, ScreenPolygon::Fate::kScanned);
    EXPECT_TRUE(polygons[1].backFacing);
    EXPECT_FALSE(polygons[0].backFacing);

    // Bent by snapping: a pentagon convex in the world whose vertex M lies 0.05/256 px outside
    // its chord C-D there, and after rounding to Fixed.8 (C and D move out, M in) 0.5/256 px
    // inside it. Pixel coordinates (y down), one world unit per pixel.
    Scene flat = s;
    flat.camera.projection = Projection::kOrthographic;
    flat.camera.height = 64;
    std::vector<Vec3> p;
    const double u = 1.0 / 256;
    for (auto [x, y] : std::initializer_list<std::array<double, 2>>{
             {10, 10}, {30, 10}, {30, 5119.55 * u}, {20, 5119.1 * u}, {10, 5118.55 * u}})
        p.push_back({x - 32, 32 - y, 0});
    flat.objects = {polygon(p)};
    const WorldGeometry w2 = BuildWorldGeometry(flat);
    const CameraTransform c2 = MakeCameraTransform(flat.camera, flat.width, flat.height);
    stats = {};
    const auto fates = ProjectPolygons(c2, w2, Cull::kNone, {}, &stats);
    EXPECT_EQ(fates[0].fate, ScreenPolygon::Fate::kNotConvex);
    EXPECT_EQ(stats.notConvex, 1u);
    // Its fan is still drawn, by both renderers, with the fan's interpolation.
    ref::RenderOutputs out;
    ref::Render(flat, &out);
    EXPECT_EQ(out.triangles.size(), 3u);
    EXPECT_EQ(out.stats.polygons.notConvex, 1u);
}

// The chapter's third weakness: the scanned quad's interpolation depends on its rotation on
// screen, the fan's does not. The Gouraud quad is rendered rotated by 30, 60 and 90 degrees
// about the view axis; each image is rotated back (bilinear resampling) and differenced with the
// unrotated one over the samples at least 2 px inside both the quad and, for the fan, its
// triangles (where the four resampled pixels lie on one plane, so bilinear resampling of the
// fan's linear colours is exact up to rounding: each value is some 30 double operations on
// magnitudes below 100 (pixel coordinates, colours <= 1): < 30 * 100 * 2^-53 = 3.3e-13).
constexpr double kRotationTolerance = 1e-12;

Scene RotatedQuad(double degrees, PolygonMode mode) {
    Scene s = HeadOnScene(96, 0);
    const double a = degrees * std::acos(-1.0) / 180;
    const double intensities[4] = {0.9, 0.1, 0.6, 0.3};
    Object o;
    for (int k = 0; k < 4; ++k) {
        const double corner = (45 + 90 * k) * std::acos(-1.0) / 180 + a;
        o.mesh.positions.push_back({40 * std::cos(corner), 40 * std::sin(corner), 0});
        const double z = intensities[k];
        o.mesh.normals.push_back({std::sqrt(1 - z * z), 0, z});
    }
    AddFace(o.mesh, {0, 1, 2, 3});
    o.normals = NormalMode::kFile;
    s.objects = {o};
    s.render.polygons = mode;
    return s;
}

// The largest |rotated back - unrotated| over the interior samples.
// A frame of the scene by the reference, or by the SIMD renderer's best target; with `error`,
// the SIMD frame's largest |simd - reference| (its comparison must pass).
Image Frame(const Scene& scene, bool simdRenderer, double* error = nullptr) {
    ref::RenderOutputs out;
    out.wantSamples = true;
    const Image reference = ref::Render(scene, &out);
    if (!simdRenderer) return reference;
    simd::Renderer renderer(scene, simd::BestTarget());
    renderer.RenderFrame();
    Image frame = renderer.ToImage();
    const simd::Agreement a = simd::CompareToReference(scene, out.triangles, reference, out.samples, frame);
    EXPECT_TRUE(a.Passed()) << a.Summary();
    *error = std::max(*error, a.maxAbsError);
    return frame;
}

double RotationDifference(double degrees, PolygonMode mode, bool simdRenderer = false, double* error = nullptr) {
    const Image base = Frame(RotatedQuad(0, mode), simdRenderer, error);
    const Image turned = Frame(RotatedQuad(degrees, mode), simdRenderer, error);
    const double a = degrees * std::acos(-1.0) / 180, c = std::cos(a), s = std::sin(a);
    double worst = 0;
    for (int j = 0; j < 96; ++j) {
        for (int i = 0; i < 96; ++i) {
            // World point of the base sample (y up), and the same point of the rotated quad.
            const double x = i + 0.5 - 48, y = 48 - (j + 0.5);
            // Interior: 2 px inside the square |x|, |y| < 40 / sqrt 2 and off its fan's diagonal
            // (corner 0 at 45 degrees to corner 2 at 225: the line y = x).
            const double h = 40 / std::sqrt(2.0) - 2;
            if (std::abs(x) > h || std::abs(y) > h || std::abs(x - y) < 3) continue;
            const double rx = c * x - s * y, ry = s * x + c * y;
            const double pi = rx + 48 - 0.5, pj = 48 - ry - 0.5;  // pixel-centre coordinates
            const int i0 = int(std::floor(pi)), j0 = int(std::floor(pj));
            const double fx = pi - i0, fy = pj - j0;
            auto at = [&](int u, int v) { return turned.Colour(u, v).r; };
            const double back = (1 - fy) * ((1 - fx) * at(i0, j0) + fx * at(i0 + 1, j0)) +
                                fy * ((1 - fx) * at(i0, j0 + 1) + fx * at(i0 + 1, j0 + 1));
            worst = std::max(worst, std::abs(back - base.Colour(i, j).r));
        }
    }
    return worst;
}

TEST(ScannedPolygon, ItsShadingDependsOnItsRotationAndTheFansDoesNot) {
    for (double degrees : {30.0, 60.0, 90.0}) {
        SCOPED_TRACE(degrees);
        const double fan = RotationDifference(degrees, PolygonMode::kTriangulate);
        const double scanned = RotationDifference(degrees, PolygonMode::kScan);
        EXPECT_LT(fan, kRotationTolerance);
        // A square scanned at 90 degrees is bilinear both ways: the same values.
        if (degrees == 90.0) {
            EXPECT_LT(scanned, kRotationTolerance);
        } else {
            EXPECT_GT(scanned, 0.02);
        }
        // The SIMD renderer (best target) shows the same: its frames lie within e of the
        // reference's (the largest |simd - reference| of the four, each comparison within the
        // budget), and bilinear weights add up to 1, so its differences are the reference's
        // within 2e.
        double e = 0;
        const double simdFan = RotationDifference(degrees, PolygonMode::kTriangulate, true, &e);
        const double simdScanned = RotationDifference(degrees, PolygonMode::kScan, true, &e);
        EXPECT_LE(simdFan, fan + 2 * e);
        EXPECT_LE(std::abs(simdScanned - scanned), 2 * e);
        std::printf(
            "[ rotation %g ] max |rotated back - unrotated|: scanned %.4f, fan %.2g; SIMD %.4f, %.2g (e %.2g)\n",
            degrees, scanned, fan, simdScanned, simdFan, e);
    }
}

}  // namespace
}  // namespace slr::test
