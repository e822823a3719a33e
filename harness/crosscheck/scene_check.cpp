// SPDX-License-Identifier: MIT
// One scene of the cross-check: the reference, every SIMD target against its error budget, the GL
// leg, POV-Ray, the pixel readout and the shadow masks; everything the report shows of it.
#include "harness/crosscheck/scene_check.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/geometry.h"
#include "harness/errors.h"
#include "harness/fuzz/fuzz.h"
#include "harness/gl/gl_raster.h"
#include "harness/io/image_compare.h"
#include "harness/io/scene_io.h"
#include "harness/povray/pov_shadows.h"
#include "harness/report/junit.h"
#include "harness/report/report.h"
#include "harness/report/report_data.h"
#include "harness/report/report_files.h"
#include "harness/report/summary_file.h"
#include "oracle/error_budget.h"
#include "oracle/polygon_check.h"
#include "reference/raster.h"
#include "reference/renderer.h"
#include "reference/scanline.h"
#include "simd/renderer.h"

namespace slr {
namespace {

double Ms(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// POV-Ray decides the lit side per sample (two_sided "normal"): a "facing" scene is compared
// with POV-Ray as the reference renders it under that rule. (Gouraud's vertex colours follow
// the facing under both rules.)
Scene WithoutShadows(Scene s) {
    s.render.shadows = ShadowSettings{};
    return s;
}

Scene WithPovSideRule(Scene s) {
    if (FlipsBackFaces(s.render) && s.render.shading != Shading::kGouraud) s.render.twoSidedByNormal = true;
    return s;
}

// The GL leg of one scene: llvmpipe draws the reference's screen triangles; its coverage, ids
// and depths are held to the reference's sample by sample.
void CompareCoverageWithGl(const CrosscheckOptions& options, const std::vector<ScreenTriangle>& triangles,
                           const Image& reference, const GlColours& colours, ReportFiles& files, SceneReport& sr) {
    if (!options.gl) {
        sr.glStatus = "skipped: --no-gl";
        return;
    }
    std::string why;
    GlRasterizer* gl = GlRasterizer::Get(&why);
    const GlComparison c = gl ? gl->Compare(triangles, reference, colours) : GlComparison{};
    if (!c.ran) {
        sr.glStatus = "skipped: " + (gl ? c.skipped : why);
        std::fprintf(stderr, "  GL %s\n", sr.glStatus.c_str());
        return;
    }
    sr.glStatus = c.Passed() ? "pass" : "FAIL";
    sr.glSummary = c.Summary();
    sr.glCompared = c.samplesCompared, sr.glTies = c.ties, sr.glDiffering = c.Differing();
    sr.glExcluded = c.excludedSamples;
    sr.glDiffImage = files.Png(GlDifferenceMap(c, reference), sr.name + "_gl_diff.png", false);
    std::fprintf(stderr, "  GL %s: %s\n", sr.glStatus.c_str(), sr.glSummary.c_str());
}

// The run's results so far, for `slr merge` (crosscheck.h).

// What the steps of one scene hand on: the reference and its outputs, its bounds per kernel
// arithmetic, and the targets' frames and POV-Ray's picture for the readout.
struct SceneFrames {
    ref::RenderOutputs out;
    Image reference;
    std::unique_ptr<simd::BoundsByArithmetic> bounds;
    std::vector<std::pair<std::string, Image>> frames;
    std::vector<std::size_t> ambiguousPixels;
    RgbImage povImage;
};

void RenderReference(const CrosscheckOptions& options, const Scene& scene, ReportFiles& files, SceneReport& sr,
                     SceneFrames& f) {
    const ref::RenderOutputs& out = f.out;
    const Image& reference = f.reference;
    const auto t0 = std::chrono::steady_clock::now();
    f.out.wantSamples = true;
    f.reference = ref::Render(scene, &f.out);
    sr.referenceMs = Ms(t0);
    sr.triangles = out.triangles.size();
    files.Forget();
    sr.referenceImage = files.Png(ToRgb(reference), sr.name + "_reference.png", true);
    if (options.exr) {
        sr.referenceExr = sr.name + "_reference.exr";
        WriteImage(reference, options.reportDir + "/" + sr.referenceExr);
    }
    std::fprintf(stderr, "  reference: %zu triangles, %.1f ms\n", sr.triangles, sr.referenceMs);
    CompareCoverageWithGl(options, out.triangles, reference, GlColoursOf(scene, out.stats.polygons.scanned), files, sr);
}

// Every SIMD target this CPU runs, against the reference's error budget.
void CheckTargets(const CrosscheckOptions& options, const Scene& scene, ReportFiles& files, SceneReport& sr,
                  SceneFrames& f) {
    const auto shadowGeometry = simd::BuildShadowGeometry(scene);  // the same for every target
    for (const auto& t : simd::Targets()) {
        TargetReport tr;
        tr.target = t.name;
        if (!t.available) {
            tr.status = "skipped: this CPU cannot run it";
            sr.targets.push_back(tr);
            continue;
        }
        const auto t0 = std::chrono::steady_clock::now();
        simd::Renderer renderer(scene, t.target, simd::FrameFormat::kFloat, shadowGeometry, options.faults);
        renderer.RenderFrame();
        const Image simdImage = renderer.ToImage();
        tr.ms = Ms(t0);
        std::vector<double> ratio;
        const simd::Agreement a =
            simd::CompareToReference(scene, f.out.triangles, f.reference, f.out.samples, simdImage,
                                     f.bounds->For(simd::ArithmeticOf(t.target)), &ratio);
        f.ambiguousPixels.insert(f.ambiguousPixels.end(), a.depthAmbiguousPixels.begin(), a.depthAmbiguousPixels.end());
        tr.histogram = RatioHistogram(ratio, f.reference);
        // A library target's "NAME:TARGET" would read as a URL scheme in the report's links.
        std::string fileName = t.name;
        std::replace(fileName.begin(), fileName.end(), ':', '-');
        tr.image = files.Png(ToRgb(simdImage), sr.name + "_simd_" + fileName + ".png", true);
        tr.passed = a.Passed();
        tr.status = tr.passed ? "pass" : "FAIL";
        tr.maxErrorOverBound = a.maxErrorOverBound;
        tr.ambiguous = a.colourAmbiguous + a.depthAmbiguous;
        tr.shadowFlips = a.shadowFlips;
        tr.lightingFlips = a.lightingFlips;
        tr.summary = a.Summary();
        if (t.library) tr.summary += "; budget from the declared " + simd::ArithmeticOf(t.target).Description();
        for (const auto& [n, what] : {std::pair{a.coverageMismatches, "coverage"},
                                      {a.depthMismatches, "depth"},
                                      {a.colourFailures, "colour"},
                                      {a.viewDepthFailures, "view depth"}})
            if (n > 0) tr.decider += (tr.decider.empty() ? "" : ", ") + std::to_string(n) + " " + what + " px";
        tr.ratioImage =
            files.Png(LogRatioMap(scene.width, scene.height, ratio), sr.name + "_budget_" + fileName + ".png", false);
        f.frames.emplace_back(t.name, simdImage);
        std::fprintf(stderr, "  simd %-7s %s, %.1f ms: %s\n", t.name, tr.status.c_str(), tr.ms, tr.summary.c_str());
        sr.targets.push_back(tr);
    }
}

// POV-Ray, on the scene as the reference renders it under POV-Ray's rules.
void CheckPovRay(const CrosscheckOptions& options, const Scene& scene, ReportFiles& files, SceneReport& sr,
                 SceneFrames& f) {
    const auto why = PovIncompatibilities(scene);
    if (!options.povray) {
        sr.povStatus = "skipped: --no-povray";
    } else if (!why.empty()) {
        sr.povStatus = "skipped: " + why.front();
    } else {
        const auto t0 = std::chrono::steady_clock::now();
        // POV-Ray interpolates each triangle: scanned Gouraud or Phong polygons are compared
        // as their fans, and the scan's own difference from the fan is reported beside.
        const bool scannedShading = f.out.stats.polygons.scanned > 0 && scene.render.shading != Shading::kFlat;
        // Gouraud with shadows: POV-Ray's form of Gouraud (the vertex colours as its
        // pigment) has no per-light terms to shadow, so its colours are compared with the
        // reference's unshadowed, and its shadows in the shadow masks.
        const bool unshadowed = GouraudLightTerms(scene.render);
        const Scene colourScene = unshadowed ? WithoutShadows(scene) : scene;
        ref::RenderOutputs plainOut;
        Image plainReference;
        if (unshadowed) plainReference = ref::Render(colourScene, &plainOut);
        const Image& colourReference = unshadowed ? plainReference : f.reference;
        const ref::RenderOutputs& colourOut = unshadowed ? plainOut : f.out;
        ref::RenderOutputs fanOut;
        Image fanReference;
        if (scannedShading) {
            fanReference = ref::Render(Triangulated(colourScene), &fanOut);
            sr.scanVsFanImage = sr.name + "_scan_vs_fan.png";
            sr.povPolygonNote = ScanVersusFan(colourReference, fanReference, f.out.stats.polygons.scanned,
                                              options.reportDir + "/" + sr.scanVsFanImage);
        }
        const Scene povScene = WithPovSideRule(scannedShading ? Triangulated(colourScene) : colourScene);
        const Image* povReference = scannedShading ? &fanReference : &colourReference;
        const std::vector<ScreenTriangle>* povTriangles = scannedShading ? &fanOut.triangles : &colourOut.triangles;
        ref::RenderOutputs sideOut;
        Image sideReference;
        std::size_t sideSamples = 0;
        if (povScene.render.twoSidedByNormal != scene.render.twoSidedByNormal) {
            sideReference = ref::Render(povScene, &sideOut);
            for (std::size_t c = 0; c < sideReference.rgb.size(); c += 3)
                sideSamples += !std::equal(sideReference.rgb.begin() + std::ptrdiff_t(c),
                                           sideReference.rgb.begin() + std::ptrdiff_t(c + 3),
                                           povReference->rgb.begin() + std::ptrdiff_t(c));
            povReference = &sideReference;
            povTriangles = &sideOut.triangles;
        }
        const PovAgreement pa = CompareWithPovRay(povScene, *povReference, *povTriangles, options.pov);
        sr.povMs = Ms(t0);
        sr.povScene = sr.name + ".pov.gz";
        files.Gzip(pa.povText, sr.povScene);
        f.povImage = pa.pov;
        sr.povImage = files.Png(pa.pov, sr.name + "_povray.png", true);
        sr.pov = {pa.result.failing, pa.result.edgePixels, pa.result.edgeMatched, pa.result.edgeUnmatched,
                  sideSamples,       pa.result.maxError,   pa.result.Summary()};
        if (povScene.render.twoSidedByNormal != scene.render.twoSidedByNormal)
            sr.pov.summary += "; compared under POV-Ray's per-sample side rule: " + std::to_string(sideSamples) +
                              " samples two_sided \"facing\" lights on the other side";
        if (unshadowed)
            sr.pov.summary +=
                "; Gouraud with shadows: colours compared unshadowed (POV-Ray's Gouraud has no per-light "
                "terms to shadow), the shadows in the shadow masks";
        RgbImage diff = pa.diff;
        sr.povEdgeRule =
            "pixels next to another triangle or the background; they may match the reference's "
            "shading of any of those triangles at the sample (either side of the edge)";
        sr.povDiffImage = files.Png(diff, sr.name + "_povray_diff.png", false);
        sr.povShadowEdges = pa.shadowEdgePixels;
        if (scene.render.shadows.method != ShadowMethod::kNone)
            sr.povEdgeRule += "; and pixels within POV-Ray's float reach of a shadow boundary (either side)";
        sr.povStatus = pa.result.passed ? "pass" : "FAIL";
        std::fprintf(stderr, "  POV-Ray %s, %.0f ms: %s\n", sr.povStatus.c_str(), sr.povMs, sr.pov.summary.c_str());
    }
}

void WritePixelReadout(const CrosscheckOptions& options, const Scene& scene, SceneReport& sr, SceneFrames& f) {
    // Each covered pixel's channel bounds (computed by the comparisons, the same for every
    // one of slr's own targets; a kernel library's own are in its heat map), and the
    // targets' frames, for the readout.
    simd::ReferenceBounds& slrBounds = f.bounds->For(simd::ArithmeticOf(simd::BestTarget()));
    std::vector<float> channelBounds(std::size_t(scene.width) * std::size_t(scene.height) * 3, 0.0f);
    for (int j = 0; j < scene.height; ++j)
        for (int i = 0; i < scene.width; ++i) {
            const std::size_t idx = f.reference.Index(i, j);
            if (f.reference.triangle[idx] == kNoTriangle) continue;
            const auto& b = slrBounds.Colour(idx, f.reference.triangle[idx], f.out.samples[idx], i, j);
            for (int c = 0; c < 3; ++c) channelBounds[3 * idx + std::size_t(c)] = float(b.colour[c]);
        }
    std::vector<TargetFrame> targetFrames;
    for (const auto& [target, frame] : f.frames) targetFrames.push_back({target, &frame});
    sr.pixelScript = sr.name + "_pixels.js";
    WritePixelScript(options.reportDir + "/" + sr.pixelScript, sr.name, f.reference, f.povImage,
                     ClassifyPixels(f.reference, f.ambiguousPixels), channelBounds, targetFrames);
}

void CheckShadowMasks(const Scene& scene, SceneReport& sr, const SceneFrames& f) {
    // Shadows: the scene's method against POV-Ray's rule, sample by sample.
    if (scene.render.shadows.method != ShadowMethod::kNone) {
        const PovRayShadows povShadows(BuildWorldGeometry(scene), ExpandLights(scene.lights));
        const ShadowMaskAgreement masks = CompareShadowMasks(scene, f.out, f.reference, povShadows);
        sr.shadowMaskStatus = masks.Passed() ? "pass" : "FAIL";
        sr.shadowMasks = masks.Summary();
        std::fprintf(stderr, "  shadow masks %s: %s\n", sr.shadowMaskStatus.c_str(), sr.shadowMasks.c_str());
    }
}

}  // namespace

SceneReport CheckScene(const CrosscheckOptions& options, const std::string& path, std::size_t suiteIndex,
                       ReportFiles& files) {
    SceneReport sr;
    sr.suiteIndex = suiteIndex;
    sr.path = path;
    sr.name = std::filesystem::path(sr.path).stem().string();
    try {
        const Scene scene = LoadSceneFile(sr.path);
        for (const auto& note : SceneNotes(scene)) std::fprintf(stderr, "  note: %s\n", note.c_str());
        sr.width = scene.width;
        sr.height = scene.height;
        sr.settings = std::string(Name(scene.render.shading)) + ", " + Name(scene.render.specular) + ", " +
                      Name(scene.render.interpolation) + ", shadows " + Name(scene.render.shadows.method);
        if (std::any_of(scene.objects.begin(), scene.objects.end(),
                        [](const Object& o) { return !o.mesh.polygons.empty(); }))
            sr.settings += std::string(", polygons ") + Name(scene.render.polygons);
        SceneFrames f;
        RenderReference(options, scene, files, sr, f);
        f.bounds = std::make_unique<simd::BoundsByArithmetic>(scene, f.out.triangles, f.out.shadows);
        CheckTargets(options, scene, files, sr, f);
        CheckPovRay(options, scene, files, sr, f);
        WritePixelReadout(options, scene, sr, f);
        CheckShadowMasks(scene, sr, f);
    } catch (const InputError& e) {
        sr.error = e.what();
        std::fprintf(stderr, "  error: %s\n", e.what());
    }
    return sr;
}

}  // namespace slr
