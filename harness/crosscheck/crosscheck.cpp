// SPDX-License-Identifier: MIT
// The main job: reference, every SIMD target and POV-Ray on each scene; report.
#include "harness/crosscheck/crosscheck.h"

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

// Agreement with POV-Ray (docs/design.md section 5): interior pixels within 2 LSB of 16 bits. Both
// images round to the nearest 1/65535 (one LSB apart at most when the exact values agree to
// < 1 LSB), and POV-Ray computes colours and vertices in float32 (< 1 LSB more here).
constexpr double kPovThreshold = 2.0 / 65535;

// Edge pixels for the POV-Ray comparison: a pixel whose 3x3 neighbourhood shows another
// triangle or the background. Coverage is decided on vertices snapped by up to 1/512 px while
// POV-Ray intersects the exact (float32) triangles, so a sample within that distance of an edge
// may land on either side: it may match the reference's own shading of any triangle of the
// neighbourhood at that sample (its planes extended), or the background, or a blend of them.
// Shadowed scenes: low and high give the darkest and brightest visibility POV-Ray may give
// each sample (BoundedPovVisibility); a pixel whose own shading differs between them is a
// shadow-edge pixel, allowed anything in between.
struct ShadowBounds {
    const ref::LightVisibility* low = nullptr;
    const ref::LightVisibility* high = nullptr;
};

EdgeRanges PovEdgeRanges(const Scene& scene, const std::vector<ScreenTriangle>& triangles, const Image& reference,
                         const ShadowBounds& shadows, std::size_t* shadowEdges) {
    const WorldGeometry world = BuildWorldGeometry(scene);
    const CameraTransform camera = MakeCameraTransform(scene.camera, scene.width, scene.height);
    const auto lights = ExpandLights(scene.lights);
    ref::ShadingContext low = ref::MakeShadingContext(scene, camera, lights), high = low;
    low.visibility = shadows.low;
    high.visibility = shadows.high;
    // (Gouraud: the screen triangles carry the reference's vertex colours.)
    EdgeRanges e;
    e.width = scene.width;
    e.height = scene.height;
    e.range.assign(std::size_t(scene.width) * std::size_t(scene.height) * 6, 0.0f);
    auto shade = [&](const ref::ShadingContext& ctx, std::uint32_t t, int i, int j) {
        if (t == kNoTriangle) return scene.background;
        const ScreenTriangle& tri = triangles[t];
        return ref::ShadeTriangleAt(tri, world.triangles[tri.source], ctx, scene.width, scene.height, i, j);
    };
    auto shadeBounds = [&](std::uint32_t t, int i, int j, Vec3& lo, Vec3& hi) {
        lo = glm::min(lo, shade(low, t, i, j));
        hi = glm::max(hi, shade(shadows.high ? high : low, t, i, j));
    };
    for (int j = 0; j < scene.height; ++j) {
        for (int i = 0; i < scene.width; ++i) {
            const std::uint32_t own = reference.triangle[reference.Index(i, j)];
            std::vector<std::uint32_t> others;
            for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di) {
                    const int x = i + di, y = j + dj;
                    if (x < 0 || y < 0 || x >= scene.width || y >= scene.height) continue;
                    const std::uint32_t t = reference.triangle[reference.Index(x, y)];
                    if (t != own && std::find(others.begin(), others.end(), t) == others.end()) others.push_back(t);
                }
            Vec3 lo = reference.Colour(i, j), hi = lo;
            if (shadows.low && own != kNoTriangle) {
                // The same shading twice, only the uncertain light samples' visibility differing.
                const Vec3 dark = shade(low, own, i, j), bright = shade(high, own, i, j);
                if (dark != bright) {
                    if (others.empty()) ++*shadowEdges, others.push_back(own);  // an edge pixel below
                    lo = glm::min(lo, dark);
                    hi = glm::max(hi, bright);
                }
            }
            float* r = &e.range[e.Index(i, j)];
            if (others.empty()) {  // interior: not an edge pixel (lo > hi)
                r[0] = r[1] = r[2] = 1;
                r[3] = r[4] = r[5] = 0;
                continue;
            }
            for (std::uint32_t t : others) shadeBounds(t, i, j, lo, hi);
            for (int c = 0; c < 3; ++c) {
                r[c] = float(std::floor(std::clamp(lo[c], 0.0, 1.0) * 65535 + 0.5) / 65535);
                r[3 + c] = float(std::floor(std::clamp(hi[c], 0.0, 1.0) * 65535 + 0.5) / 65535);
            }
        }
    }
    return e;
}

// For edge pixels that match no neighbour: widen their range with every other triangle that
// covers the sample at nearly the winner's depth (1e-3 relative: POV-Ray's float32 vertices
// can pick the other of two surfaces meeting there, e.g. the back face at a silhouette).
void AddDepthTies(const Scene& scene, const std::vector<ScreenTriangle>& triangles, const Image& reference,
                  const std::vector<std::array<int, 2>>& pixels, const ShadowBounds& shadows, EdgeRanges& edges) {
    const WorldGeometry world = BuildWorldGeometry(scene);
    const CameraTransform camera = MakeCameraTransform(scene.camera, scene.width, scene.height);
    const auto lights = ExpandLights(scene.lights);
    ref::ShadingContext low = ref::MakeShadingContext(scene, camera, lights), high = low;
    low.visibility = shadows.low;
    high.visibility = shadows.high ? shadows.high : shadows.low;
    for (const auto& [i, j] : pixels) {
        if (!edges.IsEdge(i, j)) continue;
        const std::uint32_t own = reference.triangle[reference.Index(i, j)];
        if (own == kNoTriangle) continue;
        const double depth = reference.depth[reference.Index(i, j)];
        float* r = &edges.range[edges.Index(i, j)];
        for (std::uint32_t t = 0; t < triangles.size(); ++t) {
            if (t == own || !ref::SampleCovered(ref::SetupCoverage(triangles[t], scene.height), i, j)) continue;
            const ref::ScanlineWalker walker(triangles[t], Interpolation::kPerspective, scene.width, scene.height);
            const double d = walker.DirectValue(kInterpDepthQ, i, j) / walker.DirectValue(kInterpQ, i, j);
            if (std::abs(d - depth) > 1e-3 * depth) continue;
            for (const ref::ShadingContext* ctx : {&low, &high}) {
                const Vec3 c = ref::ShadeTriangleAt(triangles[t], world.triangles[triangles[t].source], *ctx,
                                                    scene.width, scene.height, i, j);
                for (int k = 0; k < 3; ++k) {
                    const float q = float(std::floor(std::clamp(c[k], 0.0, 1.0) * 65535 + 0.5) / 65535);
                    r[k] = std::min(r[k], q);
                    r[3 + k] = std::max(r[3 + k], q);
                }
            }
        }
    }
}

}  // namespace

// The scanned frame against its fans' frame: where they differ (the direction of
// interpolation, the textbook's third weakness), as a note and a picture of |scan - fan|.
std::string ScanVersusFan(const Image& scanned, const Image& fan, std::size_t polygons, const std::string& picture) {
    RgbImage diff;
    diff.width = scanned.width, diff.height = scanned.height;
    diff.rgb.assign(scanned.rgb.size(), 0.0f);
    double worst = 0, sum = 0;
    std::size_t covered = 0;
    for (std::size_t p = 0; p < scanned.triangle.size(); ++p) {
        if (scanned.triangle[p] == kNoTriangle) continue;
        ++covered;
        double d = 0;
        for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(scanned.rgb[3 * p + c] - fan.rgb[3 * p + c]));
        worst = std::max(worst, d), sum += d;
    }
    for (std::size_t p = 0; worst > 0 && p < scanned.triangle.size(); ++p)
        for (int c = 0; c < 3; ++c)
            diff.rgb[3 * p + c] = float(std::abs(scanned.rgb[3 * p + c] - fan.rgb[3 * p + c]) / worst);
    WritePreviewPng(diff, picture, false);
    std::ostringstream note;
    note << "POV-Ray interpolates each triangle, so the scene's " << polygons
         << " scanned polygons are compared as their fans (render.polygons: triangulate). The scan differs from "
            "the fan by up to "
         << worst << " (mean " << (covered ? sum / double(covered) : 0.0) << " over " << covered
         << " covered pixels): the direction of interpolation, pictured |scan - fan| scaled to its maximum.";
    return note.str();
}

PovAgreement CompareWithPovRay(const Scene& scene, const Image& reference, const std::vector<ScreenTriangle>& triangles,
                               const PovRunOptions& options) {
    PovAgreement pa;
    pa.pov = RenderWithPovRay(scene, options, &pa.povText);
    CompareSpec spec;
    spec.metric = Metric::kEdge;
    spec.threshold = kPovThreshold;
    // With shadows, POV-Ray's are ray traced: compare with the reference shaded under POV-Ray's
    // shadow rule (pov_shadows.h); how the scene's own method differs from that rule is the
    // shadow-mask comparison's business (CompareShadowMasks).
    const Image* compared = &reference;
    const std::vector<ScreenTriangle>* tris = &triangles;
    Image povRule;
    ref::RenderOutputs povRuleOut;
    std::unique_ptr<PovRayShadows> povShadows;
    std::unique_ptr<BoundedPovVisibility> low, high;
    ShadowBounds bounds;
    if (scene.render.shadows.method != ShadowMethod::kNone && scene.render.shading != Shading::kGouraud) {
        povShadows = std::make_unique<PovRayShadows>(BuildWorldGeometry(scene), ExpandLights(scene.lights));
        povRule = ref::Render(scene, &povRuleOut, povShadows.get());
        compared = &povRule;
        tris = &povRuleOut.triangles;
        low = std::make_unique<BoundedPovVisibility>(*povShadows, BoundedPovVisibility::kLow);
        high = std::make_unique<BoundedPovVisibility>(*povShadows, BoundedPovVisibility::kHigh);
        bounds = {low.get(), high.get()};
    }
    EdgeRanges edges = PovEdgeRanges(scene, *tris, *compared, bounds, &pa.shadowEdgePixels);
    const RgbImage quantized = Quantize16(*compared);
    pa.result = CompareImages(quantized, pa.pov, spec, &edges, &pa.diff);
    if (pa.result.edgeUnmatched > 0) {  // a second look at the unmatched edge pixels only
        AddDepthTies(scene, *tris, *compared, pa.result.failingPixels, bounds, edges);
        pa.result = CompareImages(quantized, pa.pov, spec, &edges, &pa.diff);
    }
    return pa;
}

namespace {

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

std::vector<std::string> SceneFilesIn(const std::filesystem::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ".json" && e.is_regular_file()) out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

std::vector<std::string> BundledScenes() {
    // An installed slr's suite (PREFIX/bin/slr -> PREFIX/share/slr/scenes), else a checkout's:
    // the working folder's scenes/ or the source tree's.
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    std::filesystem::path dir = exe.parent_path().parent_path() / "share" / "slr" / "scenes";
    if (ec || !std::filesystem::is_directory(dir, ec)) dir = "scenes";
    if (!std::filesystem::is_directory(dir, ec)) dir = std::filesystem::path(SLR_SOURCE_DIR) / "scenes";
    if (!std::filesystem::is_directory(dir, ec))
        throw InputError("crosscheck: no bundled scenes (looked in " + dir.string() + "); name scene files or folders");
    return SceneFilesIn(dir);
}

std::vector<std::string> ExpandSceneSuite(const std::vector<std::string>& paths) {
    std::vector<std::string> suite;
    for (const auto& p : paths) {
        std::error_code ec;
        if (!p.empty() && p[0] == '@') {  // a list: one scene file or folder per line
            const std::filesystem::path list = p.substr(1);
            std::ifstream in(list);
            if (!in) throw InputError(list.string() + ": cannot read the scene list");
            std::vector<std::string> named;
            std::string line;
            while (std::getline(in, line)) {
                while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
                if (line.empty() || line[0] == '#') continue;
                const std::filesystem::path entry(line);
                named.push_back(entry.is_absolute() ? line : (list.parent_path() / entry).string());
            }
            if (named.empty()) throw InputError(list.string() + ": the scene list names no scene");
            for (const auto& n : named)
                if (!n.empty() && n[0] == '@') throw InputError(list.string() + ": a list within a list (" + n + ")");
            const auto files = ExpandSceneSuite(named);
            suite.insert(suite.end(), files.begin(), files.end());
        } else if (std::filesystem::is_directory(p, ec)) {
            const auto files = SceneFilesIn(p);
            if (files.empty()) throw InputError(p + ": a folder without scene files (*.json)");
            suite.insert(suite.end(), files.begin(), files.end());
        } else if (std::filesystem::is_regular_file(p, ec)) {
            suite.push_back(p);
        } else {
            throw InputError(p + ": no such scene file or folder");
        }
    }
    return suite;
}

namespace {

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
nlohmann::json CrosscheckSummaryJson(const CrosscheckOptions& options, const Report& report,
                                     const std::vector<std::string>& suite, const std::vector<std::size_t>& assigned,
                                     double seconds, bool complete) {
    nlohmann::json j;
    j["kind"] = "crosscheck";
    j["slr_version"] = SLR_VERSION;
    j["shard"] = options.shard;
    j["shards"] = options.shards;
    j["complete"] = complete;
    j["seconds"] = seconds;
    j["suite_size"] = suite.size();
    std::string kernelOptions;  // what a one-scene repro needs to load the same targets
    for (const auto& k : options.kernels) kernelOptions += " --kernel " + k;
    j["kernel_options"] = kernelOptions;
    nlohmann::json mine = nlohmann::json::array();
    for (std::size_t i : assigned) mine.push_back({{"suite_index", i}, {"path", suite[i]}});
    j["assigned"] = mine;
    j["targets"] = report.targets;
    std::vector<std::string> cpu;
    for (const auto& t : simd::Targets())
        if (t.available) cpu.push_back(t.name);
    j["cpu_targets"] = cpu;
    const ScenesSummary scenes = SummarizeScenes(report.scenes);
    nlohmann::json sections = nlohmann::json::array();
    for (const auto& sec : report.sections) sections.push_back(ToJson(sec));
    j["failing_scenes"] = scenes.failing;
    j["max_error_over_bound"] = scenes.maxErrorOverBound;
    j["passed"] = report.Passed();
    j["scenes"] = scenes.records;
    j["sections"] = sections;
    return j;
}

}  // namespace

int RunCrosscheck(const CrosscheckOptions& options) {
    const std::vector<std::string> suite = options.scenes.empty() ? BundledScenes() : ExpandSceneSuite(options.scenes);
    if (suite.empty()) throw InputError("crosscheck: no scene files");
    if (options.shards < 1 || options.shard < 0 || options.shard >= options.shards)
        throw InputError("crosscheck: shard " + std::to_string(options.shard) + " of " +
                         std::to_string(options.shards));
    std::vector<std::size_t> assigned;
    for (std::size_t i = std::size_t(options.shard); i < suite.size(); i += std::size_t(options.shards))
        assigned.push_back(i);
    std::filesystem::create_directories(options.reportDir);
    const auto start = std::chrono::steady_clock::now();
    Report report;
    report.title = "slr cross-check";
    if (options.shards > 1)
        report.title += " (shard " + std::to_string(options.shard) + " of " + std::to_string(options.shards) + ")";
    for (const auto& t : simd::Targets())
        report.targets.push_back(std::string(t.name) + (t.available ? "" : " (not on this CPU)"));
    // The last benchmark run, copied beside the report (its page and plots), if there is one.
    if (!options.benchmarks.empty() && std::filesystem::exists(options.benchmarks + "/index.html")) {
        const std::filesystem::path to = std::filesystem::path(options.reportDir) / "benchmarks";
        std::filesystem::create_directories(to);
        for (const auto& e : std::filesystem::directory_iterator(options.benchmarks)) {
            const std::string ext = e.path().extension().string();
            if (ext != ".html" && ext != ".svg" && ext != ".md") continue;
            std::error_code ec;
            std::filesystem::copy_file(e.path(), to / e.path().filename(),
                                       std::filesystem::copy_options::overwrite_existing, ec);
        }
        report.benchmarks = "benchmarks/index.html";
    }
    auto writeSummary = [&](bool complete) {
        const nlohmann::json summary =
            CrosscheckSummaryJson(options, report, suite, assigned, Ms(start) / 1000, complete);
        WriteJsonAtomically(options.reportDir + "/summary.json", summary);
        if (complete && !options.junit.empty()) WriteJunitFile(summary, options.reportDir, options.junit);
    };
    writeSummary(false);  // a shard that stops before its first scene still says which it had
    ReportFiles files(options.reportDir);

    for (std::size_t k = 0; k < assigned.size(); ++k) {
        SceneReport sr;
        sr.suiteIndex = assigned[k];
        sr.path = suite[assigned[k]];
        sr.name = std::filesystem::path(sr.path).stem().string();
        std::fprintf(stderr, "[%zu/%zu] %s\n", k + 1, assigned.size(), sr.name.c_str());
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

            // Reference.
            auto t0 = std::chrono::steady_clock::now();
            ref::RenderOutputs out;
            out.wantSamples = true;
            const Image reference = ref::Render(scene, &out);
            sr.referenceMs = Ms(t0);
            sr.triangles = out.triangles.size();
            files.Forget();
            sr.referenceImage = files.Png(ToRgb(reference), sr.name + "_reference.png", true);
            if (options.exr) {
                sr.referenceExr = sr.name + "_reference.exr";
                WriteImage(reference, options.reportDir + "/" + sr.referenceExr);
            }
            std::fprintf(stderr, "  reference: %zu triangles, %.1f ms\n", sr.triangles, sr.referenceMs);
            CompareCoverageWithGl(options, out.triangles, reference, GlColoursOf(scene, out.stats.polygons.scanned),
                                  files, sr);

            // Every SIMD target this CPU runs, against the reference's error budget.
            simd::BoundsByArithmetic bounds(scene, out.triangles, out.shadows);
            std::vector<std::pair<std::string, Image>> frames;  // for the pixel readout
            std::vector<std::size_t> ambiguousPixels;
            RgbImage povImage;
            const auto shadowGeometry = simd::BuildShadowGeometry(scene);  // the same for every target
            for (const auto& t : simd::Targets()) {
                TargetReport tr;
                tr.target = t.name;
                if (!t.available) {
                    tr.status = "skipped: this CPU cannot run it";
                    sr.targets.push_back(tr);
                    continue;
                }
                t0 = std::chrono::steady_clock::now();
                simd::Renderer renderer(scene, t.target, simd::FrameFormat::kFloat, shadowGeometry, options.faults);
                renderer.RenderFrame();
                const Image simdImage = renderer.ToImage();
                tr.ms = Ms(t0);
                std::vector<double> ratio;
                const simd::Agreement a =
                    simd::CompareToReference(scene, out.triangles, reference, out.samples, simdImage,
                                             bounds.For(simd::ArithmeticOf(t.target)), &ratio);
                ambiguousPixels.insert(ambiguousPixels.end(), a.depthAmbiguousPixels.begin(),
                                       a.depthAmbiguousPixels.end());
                tr.histogram = RatioHistogram(ratio, reference);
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
                tr.ratioImage = files.Png(LogRatioMap(scene.width, scene.height, ratio),
                                          sr.name + "_budget_" + fileName + ".png", false);
                frames.emplace_back(t.name, simdImage);
                std::fprintf(stderr, "  simd %-7s %s, %.1f ms: %s\n", t.name, tr.status.c_str(), tr.ms,
                             tr.summary.c_str());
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
                // POV-Ray interpolates each triangle: scanned Gouraud or Phong polygons are compared
                // as their fans, and the scan's own difference from the fan is reported beside.
                const bool scannedShading = out.stats.polygons.scanned > 0 && scene.render.shading != Shading::kFlat;
                // Gouraud with shadows: POV-Ray's form of Gouraud (the vertex colours as its
                // pigment) has no per-light terms to shadow, so its colours are compared with the
                // reference's unshadowed, and its shadows in the shadow masks.
                const bool unshadowed = GouraudLightTerms(scene.render);
                const Scene colourScene = unshadowed ? WithoutShadows(scene) : scene;
                ref::RenderOutputs plainOut;
                Image plainReference;
                if (unshadowed) plainReference = ref::Render(colourScene, &plainOut);
                const Image& colourReference = unshadowed ? plainReference : reference;
                const ref::RenderOutputs& colourOut = unshadowed ? plainOut : out;
                ref::RenderOutputs fanOut;
                Image fanReference;
                if (scannedShading) {
                    fanReference = ref::Render(Triangulated(colourScene), &fanOut);
                    sr.scanVsFanImage = sr.name + "_scan_vs_fan.png";
                    sr.povPolygonNote = ScanVersusFan(colourReference, fanReference, out.stats.polygons.scanned,
                                                      options.reportDir + "/" + sr.scanVsFanImage);
                }
                const Scene povScene = WithPovSideRule(scannedShading ? Triangulated(colourScene) : colourScene);
                const Image* povReference = scannedShading ? &fanReference : &colourReference;
                const std::vector<ScreenTriangle>* povTriangles =
                    scannedShading ? &fanOut.triangles : &colourOut.triangles;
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
                povImage = pa.pov;
                sr.povImage = files.Png(pa.pov, sr.name + "_povray.png", true);
                sr.pov = {pa.result.failing, pa.result.edgePixels, pa.result.edgeMatched, pa.result.edgeUnmatched,
                          sideSamples,       pa.result.maxError,   pa.result.Summary()};
                if (povScene.render.twoSidedByNormal != scene.render.twoSidedByNormal)
                    sr.pov.summary +=
                        "; compared under POV-Ray's per-sample side rule: " + std::to_string(sideSamples) +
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
                std::fprintf(stderr, "  POV-Ray %s, %.0f ms: %s\n", sr.povStatus.c_str(), sr.povMs,
                             sr.pov.summary.c_str());
            }

            // Each covered pixel's channel bounds (computed by the comparisons, the same for every
            // one of slr's own targets; a kernel library's own are in its heat map), and the
            // targets' frames, for the readout.
            simd::ReferenceBounds& slrBounds = bounds.For(simd::ArithmeticOf(simd::BestTarget()));
            std::vector<float> channelBounds(std::size_t(scene.width) * std::size_t(scene.height) * 3, 0.0f);
            for (int j = 0; j < scene.height; ++j)
                for (int i = 0; i < scene.width; ++i) {
                    const std::size_t idx = reference.Index(i, j);
                    if (reference.triangle[idx] == kNoTriangle) continue;
                    const auto& b = slrBounds.Colour(idx, reference.triangle[idx], out.samples[idx], i, j);
                    for (int c = 0; c < 3; ++c) channelBounds[3 * idx + std::size_t(c)] = float(b.colour[c]);
                }
            std::vector<TargetFrame> targetFrames;
            for (const auto& [target, frame] : frames) targetFrames.push_back({target, &frame});
            sr.pixelScript = sr.name + "_pixels.js";
            WritePixelScript(options.reportDir + "/" + sr.pixelScript, sr.name, reference, povImage,
                             ClassifyPixels(reference, ambiguousPixels), channelBounds, targetFrames);

            // Shadows: the scene's method against POV-Ray's rule, sample by sample.
            if (scene.render.shadows.method != ShadowMethod::kNone) {
                const PovRayShadows povShadows(BuildWorldGeometry(scene), ExpandLights(scene.lights));
                const ShadowMaskAgreement masks = CompareShadowMasks(scene, out, reference, povShadows);
                sr.shadowMaskStatus = masks.Passed() ? "pass" : "FAIL";
                sr.shadowMasks = masks.Summary();
                std::fprintf(stderr, "  shadow masks %s: %s\n", sr.shadowMaskStatus.c_str(), sr.shadowMasks.c_str());
            }
        } catch (const InputError& e) {
            sr.error = e.what();
            std::fprintf(stderr, "  error: %s\n", e.what());
        }
        report.scenes.push_back(sr);
        WriteReport(report, options.reportDir);  // after every scene: a stopped run keeps its results
        writeSummary(false);
    }
    if (options.fuzzSeconds > 0) {
        std::fprintf(stderr, "fuzz: %.0f s campaign, seed %llu\n", options.fuzzSeconds,
                     static_cast<unsigned long long>(options.fuzzSeed));
        FuzzOptions fo;
        fo.seed = options.fuzzSeed;
        fo.seconds = options.fuzzSeconds;
        fo.outDir = options.reportDir + "/fuzz";
        fo.shard = options.shard;  // a sharded cross-check shards its campaign alike
        fo.shards = options.shards;
        fo.faults = options.faults;
        const FuzzReport fr = RunFuzz(fo);
        ReportSection sec;
        sec.svg = TimelineSvg(fr.timeline);
        sec.title = "Fuzz campaign (slr fuzz --seed " + std::to_string(options.fuzzSeed) + ", " +
                    std::to_string(int(options.fuzzSeconds)) + " s)";
        sec.passed = fr.stats.failures == 0;
        sec.lines = fr.SummaryLines();
        for (const auto& [sig, b] : fr.buckets) {
            const std::string rel =
                std::filesystem::relative(b.reducedScene.empty() ? b.firstCaseDir + "/scene.json" : b.reducedScene,
                                          options.reportDir)
                    .string();
            sec.links.push_back(
                {sig + ": " + (b.reducedScene.empty() ? "case" : "reduced case") + " (" + b.command + ")", rel});
        }
        for (const auto& l : sec.lines) std::fprintf(stderr, "  %s\n", l.c_str());
        report.sections.push_back(sec);
    }
    WriteReport(report, options.reportDir);
    writeSummary(true);
    const bool passed = report.Passed();
    std::fprintf(stderr, "crosscheck: %s; report: %s/index.html\n", passed ? "all passed" : "FAILURES",
                 options.reportDir.c_str());
    return passed ? 0 : 1;
}

}  // namespace slr
