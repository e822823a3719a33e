// SPDX-License-Identifier: MIT
// The main job: reference, every SIMD target and POV-Ray on each scene; report.
#include "harness/crosscheck.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "harness/errors.h"
#include "harness/image_compare.h"
#include "harness/report.h"
#include "harness/scene_io.h"
#include "reference/geometry.h"
#include "reference/renderer.h"
#include "simd/error_budget.h"
#include "simd/renderer.h"

namespace slr {
namespace {

double Ms(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Agreement with POV-Ray (../shared/POVRAY.md): interior pixels within 2 LSB of 16 bits. Both
// images round to the nearest 1/65535 (one LSB apart at most when the exact values agree to
// < 1 LSB), and POV-Ray computes colours and vertices in float32 (< 1 LSB more here).
constexpr double kPovThreshold = 2.0 / 65535;

}  // namespace

std::vector<std::string> BundledScenes() {
    std::filesystem::path dir = "scenes";
    if (!std::filesystem::is_directory(dir)) dir = std::filesystem::path(SLR_SOURCE_DIR) / "scenes";
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ".json") out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

int RunCrosscheck(const CrosscheckOptions& options) {
    const std::vector<std::string> scenes = options.scenes.empty() ? BundledScenes() : options.scenes;
    if (scenes.empty()) throw InputError("crosscheck: no scene files");
    std::filesystem::create_directories(options.reportDir);
    Report report;
    report.title = "slr cross-check";
    for (const auto& t : simd::Targets())
        report.targets.push_back(std::string(t.name) + (t.available ? "" : " (not on this CPU)"));

    for (std::size_t si = 0; si < scenes.size(); ++si) {
        SceneReport sr;
        sr.path = scenes[si];
        sr.name = std::filesystem::path(scenes[si]).stem().string();
        std::fprintf(stderr, "[%zu/%zu] %s\n", si + 1, scenes.size(), sr.name.c_str());
        try {
            const Scene scene = LoadSceneFile(sr.path);
            sr.width = scene.width;
            sr.height = scene.height;
            sr.settings = std::string(Name(scene.render.shading)) + ", " + Name(scene.render.specular) + ", " +
                          Name(scene.render.interpolation) + ", shadows " + Name(scene.render.shadows.method);

            // Reference.
            auto t0 = std::chrono::steady_clock::now();
            ref::RenderOutputs out;
            out.wantSamples = true;
            const Image reference = ref::Render(scene, &out);
            sr.referenceMs = Ms(t0);
            sr.triangles = out.triangles.size();
            sr.referenceImage = sr.name + "_reference.png";
            WritePreviewPng(ToRgb(reference), options.reportDir + "/" + sr.referenceImage, true);
            WriteImage(reference, options.reportDir + "/" + sr.name + "_reference.exr");
            std::fprintf(stderr, "  reference: %zu triangles, %.1f ms\n", sr.triangles, sr.referenceMs);

            // Every SIMD target this CPU runs, against the reference's error budget.
            for (const auto& t : simd::Targets()) {
                TargetReport tr;
                tr.target = t.name;
                if (!t.available) {
                    tr.status = "skipped: this CPU cannot run it";
                    sr.targets.push_back(tr);
                    continue;
                }
                t0 = std::chrono::steady_clock::now();
                const Image simdImage = simd::Render(scene, t.target);
                tr.ms = Ms(t0);
                std::vector<double> ratio;
                tr.agreement = simd::CompareToReference(scene, out.triangles, reference, out.samples, simdImage, &ratio);
                tr.passed = tr.agreement.Passed();
                tr.status = tr.passed ? "pass" : "FAIL";
                tr.ratioImage = sr.name + "_budget_" + t.name + ".png";
                WritePreviewPng(RatioMap(scene.width, scene.height, ratio), options.reportDir + "/" + tr.ratioImage, false);
                std::fprintf(stderr, "  simd %-7s %s, %.1f ms: %s\n", t.name, tr.status.c_str(), tr.ms,
                             tr.agreement.Summary().c_str());
                sr.targets.push_back(tr);
            }

            // POV-Ray.
            const auto why = PovIncompatibilities(scene);
            if (!options.povray) {
                sr.povStatus = "skipped: --no-povray";
            } else if (!why.empty()) {
                sr.povStatus = "skipped: " + why.front();
            } else {
                t0 = std::chrono::steady_clock::now();
                std::string povText;
                const RgbImage pov = RenderWithPovRay(scene, options.pov, &povText);
                sr.povMs = Ms(t0);
                std::ofstream(options.reportDir + "/" + sr.name + ".pov") << povText;
                sr.povImage = sr.name + "_povray.png";
                WritePreviewPng(pov, options.reportDir + "/" + sr.povImage, true);
                // Edge pixels: silhouettes; for Gouraud also internal triangle edges, where
                // POV-Ray's mesh2 vertex-texture weights deviate (README, known differences).
                const WorldGeometry world = BuildWorldGeometry(scene);
                std::vector<int> objectOf(out.triangles.size());
                for (std::size_t t = 0; t < out.triangles.size(); ++t)
                    objectOf[t] = world.triangles[out.triangles[t].source].object;
                const bool gouraud = scene.render.shading == Shading::kGouraud;
                const auto mask = SilhouetteMask(reference, objectOf, 1, gouraud);
                CompareSpec spec;
                spec.metric = Metric::kEdge;
                spec.threshold = kPovThreshold;
                spec.radius = 1;
                RgbImage diff;
                sr.pov = CompareImages(Quantize16(reference), pov, spec, &mask, &diff);
                sr.povEdgeRule = gouraud ? "silhouettes and internal triangle edges (Gouraud)" : "silhouettes";
                sr.povDiffImage = sr.name + "_povray_diff.png";
                WritePreviewPng(diff, options.reportDir + "/" + sr.povDiffImage, false);
                sr.povStatus = sr.pov.passed ? "pass" : "FAIL";
                std::fprintf(stderr, "  POV-Ray %s, %.0f ms: %s\n", sr.povStatus.c_str(), sr.povMs, sr.pov.Summary().c_str());
            }
        } catch (const InputError& e) {
            sr.error = e.what();
            std::fprintf(stderr, "  error: %s\n", e.what());
        }
        report.scenes.push_back(sr);
        WriteReport(report, options.reportDir);  // after every scene: a stopped run keeps its results
    }
    WriteReport(report, options.reportDir);
    const bool passed = report.Passed();
    std::fprintf(stderr, "crosscheck: %s; report: %s/index.html\n", passed ? "all passed" : "FAILURES",
                 options.reportDir.c_str());
    return passed ? 0 : 1;
}

}  // namespace slr
