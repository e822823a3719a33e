// SPDX-License-Identifier: MIT
// The SIMD renderer against the reference, on every target: bundled scenes, randomized
// triangles with edge values, and proof that the check fails when it should.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "harness/io/scene_io.h"
#include "oracle/error_budget.h"
#include "reference/renderer.h"
#include "simd/renderer.h"
#include "tests/common/scene_builders.h"
#include "tests/simd/target_param.h"

namespace slr::test {
namespace {

simd::Agreement Check(const Scene& scene, simd::Target target) {
    ref::RenderOutputs out;
    out.wantSamples = true;
    const Image reference = ref::Render(scene, &out);
    const Image simdImage = simd::Render(scene, target);
    return simd::CompareToReference(scene, out.triangles, reference, out.samples, simdImage, nullptr, out.shadows);
}

// The bundled suite, sorted: one test per scene and target.
std::vector<std::string> BundledSceneFiles() {
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(SLR_SOURCE_DIR) + "/scenes"))
        if (entry.path().extension() == ".json") files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    return files;
}

class BundledScenes : public ::testing::TestWithParam<std::tuple<std::string, simd::Target>> {};

TEST_P(BundledScenes, AgreeWithinTheErrorBudget) {
    const auto& [file, target] = GetParam();
    if (!simd::Info(target).available)
        GTEST_SKIP() << "this CPU cannot run the " << simd::Info(target).name << " target";
    const Scene scene = LoadSceneFile(file);
    const simd::Agreement a = Check(scene, target);
    EXPECT_TRUE(a.Passed()) << a.Summary();
    EXPECT_GT(a.covered, 1000u);
    RecordProperty("agreement", a.Summary());
}
INSTANTIATE_TEST_SUITE_P(Scenes, BundledScenes,
                         ::testing::Combine(::testing::ValuesIn(BundledSceneFiles()),
                                            ::testing::ValuesIn(simd::TargetsScalarFirst())),
                         [](const auto& param) {
                             std::string name = std::filesystem::path(std::get<0>(param.param)).stem().string() + "_" +
                                                simd::Info(std::get<1>(param.param)).name;
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return name;
                         });

// A suite that lost its scenes (a moved folder) would pass every test above by having none.
TEST(BundledSceneSuite, HoldsItsScenes) { EXPECT_GE(BundledSceneFiles().size(), 17u); }

// The bundled suite at another tile size: 24 px, no power of two and no multiple of the widest
// batch, so that tiles start and end inside batches; the suite's scenes, two to four tiles
// wide at the default 128 px, are 10 to 20 tiles wide. A span's barycentrics are computed in double at its start
// in each tile (error_budget.h step 1), so frames of two tile sizes differ by rounding: each is
// cross-checked against the reference, on every target this CPU runs. The display frame at that
// size is its float frame quantised.
TEST(TileSizes, TheBundledScenesAgreeAtAnotherTileSize) {
    int scenes = 0;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(SLR_SOURCE_DIR) + "/scenes")) {
        if (entry.path().extension() != ".json") continue;
        Scene scene = LoadSceneFile(entry.path().string());
        ASSERT_EQ(scene.render.tileSize, simd::kDefaultTileSize);
        scene.render.tileSize = 24;
        ref::RenderOutputs out;
        out.wantSamples = true;
        const Image reference = ref::Render(scene, &out);
        simd::ReferenceBounds bounds(scene, out.triangles, out.shadows);
        for (const auto& t : simd::Targets()) {
            if (!t.available) continue;
            const std::string what = entry.path().filename().string() + " on " + t.name;
            simd::Renderer r(scene, t.target);
            ASSERT_EQ(r.tileSize(), 24);
            r.RenderFrame();
            const Image img = r.ToImage();
            const simd::Agreement a =
                simd::CompareToReference(scene, out.triangles, reference, out.samples, img, bounds);
            EXPECT_TRUE(a.Passed()) << what << ": " << a.Summary();
            simd::Renderer display(scene, t.target, simd::FrameFormat::kRgba8);
            display.RenderFrame();
            const Image d = display.ToImage();
            std::size_t wrong = 0;
            for (std::size_t p = 0; p < img.triangle.size(); ++p)
                for (std::size_t c = 0; c < 3; ++c) {
                    const double v = img.triangle[p] != kNoTriangle ? img.rgb[3 * p + c] : scene.background[c];
                    const int expected = int(std::clamp(float(v), 0.0f, 1.0f) * 255.0f + 0.5f);
                    wrong += std::lround(d.rgb[3 * p + c] * 255.0) != expected;
                }
            EXPECT_EQ(wrong, 0u) << what;
        }
        ++scenes;
    }
    EXPECT_GE(scenes, 6);
}

// A random triangle (or a few) under random lights and materials, biased to the edge values
// the issue lists: spans of 1..2000 pixels, exponents 1..2000, grazing N.L, zero ks, large
// intensities, both projections, every shading/interpolation/specular mode.
Scene RandomScene(std::mt19937& rng) {
    std::uniform_real_distribution<double> unit(0, 1), sym(-1, 1);
    auto pick = [&](auto... v) {
        const std::array<double, sizeof...(v)> a{double(v)...};
        return a[std::uniform_int_distribution<std::size_t>(0, a.size() - 1)(rng)];
    };
    Scene s;
    const bool longSpans = unit(rng) < 0.3;
    s.width = longSpans ? 2000 : 64 + int(unit(rng) * 64);
    s.height = longSpans ? 6 : 48 + int(unit(rng) * 48);
    s.camera.projection = unit(rng) < 0.5 ? Projection::kPerspective : Projection::kOrthographic;
    s.camera.eye = {sym(rng), sym(rng), 4 + 2 * unit(rng)};
    s.camera.target = {0.2 * sym(rng), 0.2 * sym(rng), 0};
    s.camera.fovYDeg = longSpans ? 3 : 30 + 40 * unit(rng);
    s.camera.height = longSpans ? 0.03 : 3;
    s.camera.nearPlane = 0.5;
    s.camera.farPlane = 50;
    s.ambient = {unit(rng) * 0.3, unit(rng) * 0.3, unit(rng) * 0.3};
    const double ks = unit(rng) < 0.2 ? 0.0 : unit(rng);
    s.materials = {MakeMaterial({unit(rng), unit(rng), unit(rng)}, {unit(rng), unit(rng), unit(rng)}, ks,
                                pick(1, 2, 7, 40, 300, 1000, 2000))};
    const int numLights = 1 + int(unit(rng) * 3);
    for (int l = 0; l < numLights; ++l) {
        Light light;
        const double big = unit(rng) < 0.2 ? 100.0 : 1.0;
        light.intensity = {big * unit(rng), big * unit(rng), big * unit(rng)};
        const double kind = unit(rng);
        if (kind < 0.3) {
            light.type = LightType::kDirectional;
            // Sometimes grazing: nearly in the plane z = 0 of the triangles below.
            light.direction = {sym(rng), sym(rng), unit(rng) < 0.3 ? -1e-4 * unit(rng) : -unit(rng) - 0.1};
        } else {
            light.position = {2 * sym(rng), 2 * sym(rng), unit(rng) < 0.3 ? 1e-3 * sym(rng) : 3 * unit(rng)};
            if (unit(rng) < 0.5) light.attenuation = 0.1 + 2 * unit(rng);
        }
        s.lights.push_back(light);
    }
    const int numTriangles = 1 + int(unit(rng) * 3);
    std::vector<Vec3> positions, normals;
    std::vector<std::array<std::uint32_t, 3>> indices;
    const double extent = longSpans ? 0.05 : 1.5;
    for (int t = 0; t < numTriangles; ++t) {
        for (int k = 0; k < 3; ++k) {
            positions.push_back({extent * sym(rng), extent * sym(rng), 0.5 * sym(rng)});
            normals.push_back(glm::normalize(Vec3(0.5 * sym(rng), 0.5 * sym(rng), unit(rng) < 0.5 ? 1.0 : -1.0)));
        }
        const auto b = std::uint32_t(3 * t);
        indices.push_back({b, b + 1, b + 2});
    }
    s.objects = {TrianglesObject(positions, indices, NormalMode::kFile, normals)};
    s.render.shading = std::array{Shading::kFlat, Shading::kGouraud, Shading::kPhong}[rng() % 3];
    s.render.interpolation = rng() % 2 ? Interpolation::kScreen : Interpolation::kPerspective;
    s.render.specular = rng() % 2 ? SpecularModel::kPhong : SpecularModel::kBlinn;
    s.render.twoSided = rng() % 4 != 0;
    return s;
}

class RandomTriangles : public TargetTest {};

TEST_P(RandomTriangles, AgreeWithinTheErrorBudget) {
    std::mt19937 rng(1234);
    std::size_t covered = 0, ambiguous = 0, depthAmbiguous = 0;
    double worstRatio = 0;
    for (int n = 0; n < 2000; ++n) {
        const Scene scene = RandomScene(rng);
        const simd::Agreement a = Check(scene, GetParam());
        ASSERT_TRUE(a.Passed()) << "case " << n << ": " << a.Summary();
        covered += a.covered;
        ambiguous += a.colourAmbiguous;
        depthAmbiguous += a.depthAmbiguous;
        worstRatio = std::max(worstRatio, a.maxErrorOverBound);
    }
    EXPECT_GT(covered, 500000u);
    RecordProperty("covered", int(covered));
    RecordProperty("colour_ambiguous", int(ambiguous));
    RecordProperty("depth_ambiguous", int(depthAmbiguous));
    std::printf("[ %s ] covered %zu, ambiguous colour %zu depth %zu, worst error/bound %.3g\n",
                simd::Info(GetParam()).name, covered, ambiguous, depthAmbiguous, worstRatio);
}
SLR_INSTANTIATE_FOR_ALL_TARGETS(RandomTriangles);

TEST(Threads, AnyThreadCountGivesTheSameFrame) {
    Scene scene = LoadSceneFile(std::string(SLR_SOURCE_DIR) + "/scenes/ground_lights.json");
    scene.width = 500;  // several tile columns and rows, a partial tile at the edges
    scene.height = 300;
    simd::Renderer one(scene, simd::BestTarget());
    one.RenderFrame();
    const Image a = one.ToImage();
    // Several frames each: with threads the renderer alternates two sets of set-up data frame by
    // frame, so the second and third frames draw from the set the first did not.
    auto expectSame = [&](simd::Renderer& r, const std::string& what) {
        const Image b = r.ToImage();
        EXPECT_EQ(a.rgb, b.rgb) << what;
        EXPECT_EQ(a.triangle, b.triangle) << what;
        EXPECT_EQ(a.depth, b.depth) << what;
    };
    for (int threads : {2, 3, 7}) {
        simd::Renderer many(scene, simd::BestTarget());
        many.SetThreads(threads);
        for (int frame = 1; frame <= 3; ++frame) {
            many.RenderFrame();
            expectSame(many, std::to_string(threads) + " threads, frame " + std::to_string(frame));
        }
    }
    simd::Renderer switching(scene, simd::BestTarget());  // the thread count changed between frames
    for (int threads : {2, 1, 3, 2, 1}) {
        switching.SetThreads(threads);
        switching.RenderFrame();
        expectSame(switching, "switched to " + std::to_string(threads) + " threads");
    }
}

// The display frame (RGBA8 + depth, what the frame benchmarks render) is the float frame
// quantised: each channel clamp(v, 0, 1) * 255 + 0.5 truncated (in float, as OpenGL's unorm
// conversion), the background where nothing was drawn, the same depth. On every target: each
// has its own vector resolve. 500 x 300 px: partial tiles at the right and bottom edges, a
// width that is no multiple of any batch.
class DisplayFrame : public TargetTest {};

TEST_P(DisplayFrame, IsTheFloatFrameQuantised) {
    Scene scene = LoadSceneFile(std::string(SLR_SOURCE_DIR) + "/scenes/ground_lights.json");
    scene.width = 500;
    scene.height = 300;
    for (auto& light : scene.lights) light.intensity *= 3.0;  // some channels beyond 1: clamped
    simd::Renderer floatRenderer(scene, GetParam(), simd::FrameFormat::kFloat);
    floatRenderer.RenderFrame();
    const Image exact = floatRenderer.ToImage();
    simd::Renderer displayRenderer(scene, GetParam(), simd::FrameFormat::kRgba8);
    displayRenderer.RenderFrame();
    const Image display = displayRenderer.ToImage();

    auto to8 = [](double v) { return int(std::clamp(float(v), 0.0f, 1.0f) * 255.0f + 0.5f); };
    std::size_t covered = 0, clamped = 0, wrong = 0;
    for (std::size_t p = 0; p < exact.triangle.size(); ++p) {
        const bool isCovered = exact.triangle[p] != kNoTriangle;
        ASSERT_EQ(display.triangle[p] != kNoTriangle, isCovered) << "pixel " << p;
        covered += isCovered;
        if (isCovered) {
            EXPECT_EQ(display.depth[p], exact.depth[p]) << "pixel " << p;
        }
        for (int c = 0; c < 3; ++c) {
            const double v = exact.rgb[3 * p + std::size_t(c)];
            clamped += v > 1.0;
            const int expected = isCovered ? to8(v) : to8(scene.background[c]);
            wrong += int(std::lround(display.rgb[3 * p + std::size_t(c)] * 255.0)) != expected;
        }
    }
    EXPECT_EQ(wrong, 0u);
    EXPECT_GT(covered, exact.triangle.size() / 4);
    EXPECT_LT(covered, exact.triangle.size());  // some background too
    EXPECT_GT(clamped, 0u);
}
SLR_INSTANTIATE_FOR_ALL_TARGETS(DisplayFrame);

// The check has teeth: a small perturbation beyond the bound, a sample written outside its
// triangle, and a missing sample are each reported.
TEST(Agreement, DetectsPerturbations) {
    const Scene scene = LoadSceneFile(std::string(SLR_SOURCE_DIR) + "/scenes/lowpoly_phong.json");
    ref::RenderOutputs out;
    out.wantSamples = true;
    const Image reference = ref::Render(scene, &out);
    const Image good = simd::Render(scene, simd::BestTarget());
    ASSERT_TRUE(simd::CompareToReference(scene, out.triangles, reference, out.samples, good).Passed());

    const std::size_t centre = reference.Index(scene.width / 2, scene.height / 2);
    ASSERT_NE(reference.triangle[centre], kNoTriangle);
    const simd::ErrorBudget budget(scene, out.triangles);
    const double bound = budget.Colour(reference.triangle[centre], out.samples[centre]).colour.x;
    EXPECT_LT(bound, 1e-4);  // tight enough to matter at 16 bits

    Image colour = good;
    colour.rgb[3 * centre] = reference.rgb[3 * centre] + 1.5 * bound;
    EXPECT_EQ(simd::CompareToReference(scene, out.triangles, reference, out.samples, colour).colourFailures, 1u);

    Image missing = good;
    missing.triangle[centre] = kNoTriangle;
    EXPECT_EQ(simd::CompareToReference(scene, out.triangles, reference, out.samples, missing).coverageMismatches, 1u);

    Image outside = good;
    outside.triangle[reference.Index(0, 0)] = reference.triangle[centre];  // far from that triangle
    EXPECT_EQ(simd::CompareToReference(scene, out.triangles, reference, out.samples, outside).coverageMismatches, 1u);
}

// Decision flips are their own class: on the one-light volume scene, an error between a
// shadow-ambiguous sample's bound without the flip allowance and its whole bound counts as a
// shadow flip and stays out of max error/bound; the same error where no decision is ambiguous
// is a colour failure; an error within the no-flip bound is neither and sets max error/bound.
TEST(Agreement, CountsShadowFlipsApartFromTheColourBudget) {
    const Scene scene = LoadSceneFile(std::string(SLR_SOURCE_DIR) + "/scenes/shadows_cow_one_light_volume.json");
    ref::RenderOutputs out;
    out.wantSamples = true;
    const Image reference = ref::Render(scene, &out);
    simd::ReferenceBounds bounds(scene, out.triangles, out.shadows);
    std::size_t flipAt = reference.rgb.size(), certainAt = reference.rgb.size();
    for (std::size_t idx = 0; idx < reference.triangle.size(); ++idx) {
        const std::uint32_t t = reference.triangle[idx];
        if (t == kNoTriangle) continue;
        const int i = int(idx % std::size_t(scene.width)), j = int(idx / std::size_t(scene.width));
        const simd::SampleBudget& b = bounds.Colour(idx, t, out.samples[idx], i, j);
        if (b.shadowAmbiguous && !b.ambiguous && b.colour.x > 2 * b.colourWithoutFlips.x && flipAt > idx) flipAt = idx;
        if (!b.shadowAmbiguous && !b.ambiguous && certainAt > idx) certainAt = idx;
    }
    ASSERT_LT(flipAt, reference.triangle.size());
    ASSERT_LT(certainAt, reference.triangle.size());
    auto at = [&](std::size_t idx) {
        const int i = int(idx % std::size_t(scene.width)), j = int(idx / std::size_t(scene.width));
        return bounds.Colour(idx, reference.triangle[idx], out.samples[idx], i, j);
    };
    const simd::SampleBudget flip = at(flipAt), certain = at(certainAt);
    EXPECT_EQ(certain.colour, certain.colourWithoutFlips);  // nothing to flip there

    Image simdFrame = reference;
    const double flipError = (flip.colour.x + flip.colourWithoutFlips.x) / 2;
    simdFrame.rgb[3 * flipAt] = float(reference.rgb[3 * flipAt] + flipError);
    simdFrame.rgb[3 * certainAt] = float(reference.rgb[3 * certainAt] + 0.5 * certain.colour.x);
    const simd::Agreement a = simd::CompareToReference(scene, out.triangles, reference, out.samples, simdFrame, bounds);
    EXPECT_TRUE(a.Passed()) << a.Summary();
    EXPECT_EQ(a.shadowFlips, 1u);
    EXPECT_EQ(a.lightingFlips, 0u);
    EXPECT_NEAR(a.maxFlipError, flipError, 1e-6 * flipError + 1e-7);
    EXPECT_NEAR(a.maxErrorOverBound, 0.5, 0.01);  // the flip's ratio (> 0.5) is left out

    simdFrame.rgb[3 * certainAt] = float(reference.rgb[3 * certainAt] + flipError);
    const simd::Agreement b = simd::CompareToReference(scene, out.triangles, reference, out.samples, simdFrame, bounds);
    ASSERT_GT(flipError, certain.colour.x);  // a light's term beside rounding
    EXPECT_EQ(b.colourFailures, 1u) << b.Summary();
}

}  // namespace
}  // namespace slr::test
