// SPDX-License-Identifier: MIT
// POV-Ray: the runner's failure modes, and one scene per POV-Ray rule of docs/design.md section 5 whose POV-Ray
// render must match the reference on interior pixels within 2/65535.
#include "harness/povray/povray.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/geometry.h"
#include "harness/crosscheck/crosscheck.h"
#include "harness/errors.h"
#include "reference/renderer.h"
#include "tests/common/scene_builders.h"

namespace slr::test {
namespace {

std::string Fake(const std::string& name) { return std::string(SLR_SOURCE_DIR) + "/tests/data/fake_povray/" + name; }

// The runner's private directories go under TMPDIR; each check gets its own TMPDIR, so that
// other tests running in parallel (ctest -j) cannot change the count.
class PrivateTmpDir {
public:
    PrivateTmpDir() {
        std::string pattern = (std::filesystem::temp_directory_path() / "slr-povray-test-XXXXXX").string();
        if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
        path_ = pattern;
        const char* old = std::getenv("TMPDIR");
        if (old) old_ = old;
        hadOld_ = old != nullptr;
        setenv("TMPDIR", path_.c_str(), 1);
    }
    ~PrivateTmpDir() {
        if (hadOld_)
            setenv("TMPDIR", old_.c_str(), 1);
        else
            unsetenv("TMPDIR");
        std::filesystem::remove_all(path_);
    }
    std::size_t Entries() const { return std::size_t(std::distance(std::filesystem::directory_iterator(path_), {})); }

private:
    std::string path_, old_;
    bool hadOld_ = false;
};

std::string RunError(const PovRunOptions& options) {
    const PrivateTmpDir tmp;
    try {
        RunPovRay("// nothing\n", 8, 8, options);
    } catch (const InputError& e) {
        EXPECT_EQ(tmp.Entries(), 0u) << "the private directory was left behind";
        const std::string msg = e.what();
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
        return msg;
    }
    ADD_FAILURE() << "no error";
    return {};
}

TEST(PovRayRunner, MissingBinary) {
    PovRunOptions o;
    o.executable = "/nonexistent/povray";
    EXPECT_EQ(RunError(o), "povray: '/nonexistent/povray' not found (install Debian's povray package)");
}

TEST(PovRayRunner, ParseErrorNamesTheReason) {
    PovRunOptions o;
    o.executable = Fake("parse_error.sh");
    EXPECT_EQ(RunError(o),
              "povray: failed (exit 1): Parse Error: Expected object or directive, undeclared "
              "identifier found instead");
}

TEST(PovRayRunner, TimeoutKillsIt) {
    PovRunOptions o;
    o.executable = Fake("hang.sh");
    o.timeoutSeconds = 0.3;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(RunError(o), "povray: timed out after 0.29999999999999999 s (killed)");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

TEST(PovRayRunner, CrashAndMissingOutput) {
    PovRunOptions o;
    o.executable = Fake("crash.sh");
    EXPECT_EQ(RunError(o), "povray: crashed (signal 11)");
    o.executable = Fake("no_output.sh");
    EXPECT_NE(RunError(o).find("povray: finished without writing an image"), std::string::npos);
}

// A small scene seen by a perspective camera: a tilted quad (two triangles), a sphere, lights.
Scene RuleScene() {
    Scene s = PerspectiveScene(64, 48, {0.4, 1.2, 4.5}, 45, {0.3, 0.25, 0.2});
    s.materials = {MakeMaterial({0.1, 0.12, 0.2}, {0.6, 0.5, 0.4}, 0.5, 25)};
    Object ground = TrianglesObject({{-3, -1, -3}, {-3, -1, 3}, {3, -1, 3}, {3, -1, -3}}, {{0, 1, 2}, {0, 2, 3}},
                                    NormalMode::kAverage);
    Object ball;
    ball.mesh = TessellateSphere({0.2, 0, 0}, 0.9, 24, 12);
    s.objects = {ground, ball};
    Light l;
    l.position = {2, 3, 3};
    l.intensity = {0.8, 0.8, 0.7};
    s.lights = {l};
    s.render.twoSidedByNormal = true;  // POV-Ray's side rule (crosscheck compares "facing" scenes under it)
    return s;
}

void ExpectAgreement(const Scene& scene, const char* rule) {
    ref::RenderOutputs out;
    const Image reference = ref::Render(scene, &out);
    const PovAgreement a = CompareWithPovRay(scene, reference, out.triangles, {});
    EXPECT_TRUE(a.result.passed) << rule << ": " << a.result.Summary();
    // Interior pixels decide, so there must be plenty of them.
    EXPECT_GT(a.result.pixels - a.result.edgePixels, a.result.pixels / 2) << rule;
}

TEST(PovRayExport, PhongHighlightAmbientAndCamera) { ExpectAgreement(RuleScene(), "phong"); }

TEST(PovRayExport, BlinnHighlight) {
    Scene s = RuleScene();
    s.render.specular = SpecularModel::kBlinn;
    ExpectAgreement(s, "blinn");
}

TEST(PovRayExport, OrthographicCamera) {
    Scene s = RuleScene();
    s.camera.projection = Projection::kOrthographic;
    s.camera.height = 3;
    ExpectAgreement(s, "orthographic");
}

TEST(PovRayExport, AttenuationAsFade) {
    Scene s = RuleScene();
    s.lights[0].attenuation = 1.5;
    s.lights[0].intensity = Vec3(3);
    ExpectAgreement(s, "attenuation");
}

TEST(PovRayExport, DirectionalLightAsParallel) {
    Scene s = RuleScene();
    s.lights[0].type = LightType::kDirectional;
    s.lights[0].direction = {-1, -2, -0.5};
    ExpectAgreement(s, "directional");
}

TEST(PovRayExport, AreaLightAsPointGrid) {
    Scene s = RuleScene();
    s.lights[0].type = LightType::kArea;
    s.lights[0].center = {1, 3, 2};
    s.lights[0].u = {1, 0, 0};
    s.lights[0].v = {0, 0, 1};
    s.lights[0].samplesU = 3;  // not a power of two: POV-Ray's own area_light would weight unevenly
    s.lights[0].samplesV = 2;
    ExpectAgreement(s, "area");
}

TEST(PovRayExport, RgbSpecularTakesThreeRenders) {
    Scene s = RuleScene();
    s.materials[0].ks = {0.8, 0.3, 0.1};
    EXPECT_TRUE(NeedsPerChannelRenders(s));
    ExpectAgreement(s, "rgb ks");
}

TEST(PovRayExport, FlatAndGouraud) {
    Scene s = RuleScene();
    s.render.shading = Shading::kFlat;
    ExpectAgreement(s, "flat");
    s.render.shading = Shading::kGouraud;
    ExpectAgreement(s, "gouraud");
}

TEST(PovRayExport, ZeroKdUnderAmbientIsRejected) {
    Scene s = RuleScene();
    s.materials[0].kd = {0, 0.5, 0.4};
    EXPECT_FALSE(PovIncompatibilities(s).empty());
    EXPECT_THROW(ExportPov(s), InputError);
}

TEST(PovRayExport, TheCheckHasTeeth) {
    // The same scene with the light moved in the reference only must fail.
    Scene s = RuleScene();
    ref::RenderOutputs out;
    Scene moved = s;
    moved.lights[0].position.x += 0.05;
    const Image reference = ref::Render(moved, &out);
    const PovAgreement a = CompareWithPovRay(s, reference, out.triangles, {});
    EXPECT_FALSE(a.result.passed) << a.result.Summary();
    // It fails for the right reason: the images are the same size, interior pixels fail (not
    // only edge pixels), and the largest difference lies at the highlight, where the moved
    // light changes the shading fastest: within 3 px of the brightest pixel of either image.
    ASSERT_EQ(a.pov.width, s.width);
    ASSERT_EQ(a.pov.height, s.height);
    EXPECT_GT(a.result.failing, a.result.edgeUnmatched) << a.result.Summary();
    auto brightest = [&](auto value) {
        std::array<int, 2> best{0, 0};
        double most = -1;
        for (int j = 0; j < s.height; ++j)
            for (int i = 0; i < s.width; ++i)
                if (value(i, j) > most) most = value(i, j), best = {i, j};
        return best;
    };
    const auto refPeak = brightest([&](int i, int j) { return reference.Colour(i, j).r + reference.Colour(i, j).g; });
    const auto povPeak = brightest([&](int i, int j) { return double(a.pov.At(i, j, 0)) + a.pov.At(i, j, 1); });
    const int dRef = std::max(std::abs(a.result.maxX - refPeak[0]), std::abs(a.result.maxY - refPeak[1]));
    const int dPov = std::max(std::abs(a.result.maxX - povPeak[0]), std::abs(a.result.maxY - povPeak[1]));
    EXPECT_LE(std::min(dRef, dPov), 3) << "largest difference at (" << a.result.maxX << ", " << a.result.maxY
                                       << "), highlights at (" << refPeak[0] << ", " << refPeak[1] << ") and ("
                                       << povPeak[0] << ", " << povPeak[1] << ")";
}

TEST(CrosscheckReport, IsValidHtmlWhoseImagesExist) {
    const std::string dir = (std::filesystem::temp_directory_path() / "slr-report-test").string();
    std::filesystem::remove_all(dir);
    CrosscheckOptions o;
    o.scenes = {std::string(SLR_SOURCE_DIR) + "/scenes/lowpoly_flat.json"};
    o.reportDir = dir;
    o.fuzzSeconds = 2;
    EXPECT_EQ(RunCrosscheck(o), 0);
    std::ifstream in(dir + "/index.html");
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string html = ss.str();
    EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
    EXPECT_NE(html.find("</html>"), std::string::npos);
    EXPECT_NE(html.find("Fuzz campaign"), std::string::npos);
    // Every referenced image exists; tags balance for the structural elements.
    std::size_t pos = 0, images = 0;
    while ((pos = html.find("src=\"", pos)) != std::string::npos) {
        pos += 5;
        const std::string file = html.substr(pos, html.find('"', pos) - pos);
        EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
        ++images;
    }
    EXPECT_GE(images, 4u);
    for (const char* tag : {"table", "tr", "pre", "figure"}) {
        std::size_t open = 0, close = 0, p = 0;
        const std::string o1 = std::string("<") + tag + ">", o2 = std::string("<") + tag + " ",
                          c = std::string("</") + tag + ">";
        while ((p = html.find(o1, p)) != std::string::npos) ++open, ++p;
        p = 0;
        while ((p = html.find(o2, p)) != std::string::npos) ++open, ++p;
        p = 0;
        while ((p = html.find(c, p)) != std::string::npos) ++close, ++p;
        EXPECT_EQ(open, close) << tag;
    }
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace slr::test
