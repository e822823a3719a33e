// SPDX-License-Identifier: MIT
// One fuzz case through every oracle: the shared stage, scanned polygons, the GL leg, then per
// target the budget comparison, the depth and stencil decisions, the display frame; the two-thread
// frame; the metamorphic check. The first failure ends the case.
#include <algorithm>
#include <array>
#include <atomic>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>

#include "harness/errors.h"
#include "harness/fuzz/fuzz.h"
#include "harness/gl/gl_raster.h"
#include "oracle/error_budget.h"
#include "oracle/frame_checks.h"
#include "oracle/metamorphic.h"
#include "oracle/polygon_check.h"
#include "oracle/shared_stage_check.h"
#include "reference/renderer.h"
#include "simd/renderer.h"

namespace slr {

void (*gOnTarget)(const char* target) = nullptr;

namespace {

std::atomic<bool> gGlOracle{false};

std::string PixelDetail(const simd::Agreement& a) {
    std::ostringstream d;
    d << "pixel (" << a.failX << "," << a.failY << ")";
    if (a.failChannel >= 0) d << " channel " << a.failChannel;
    d << ": simd " << a.failSimd << ", reference " << a.failReference << ", bound " << a.failBound;
    return d.str();
}

// An object every edge of which (by position: seams count as shared) is shared by two faces.
bool HasClosedMesh(const Scene& scene) {
    for (const Object& o : scene.objects) {
        std::map<std::array<double, 6>, int> edges;
        for (const auto& t : o.mesh.indices)
            for (int k = 0; k < 3; ++k) {
                Vec3 a = o.mesh.positions[t[std::size_t(k)]], b = o.mesh.positions[t[std::size_t((k + 1) % 3)]];
                if (std::tie(b.x, b.y, b.z) < std::tie(a.x, a.y, a.z)) std::swap(a, b);
                ++edges[{a.x, a.y, a.z, b.x, b.y, b.z}];
            }
        if (!edges.empty() && std::all_of(edges.begin(), edges.end(), [](const auto& e) { return e.second == 2; }))
            return true;
    }
    return false;
}

// The oracles of the shared stages, before any SIMD frame: the shared vertex stage against the
// independent projection, scanned polygons' rows and coverage, and the GL leg's coverage.
FuzzFailure CheckSharedStages(const Scene& scene, const Image& reference, const ref::RenderOutputs& out,
                              FuzzStats* stats) {
    if (stats && scene.render.shadows.method != ShadowMethod::kNone) {
        const ShadowMethod m = scene.render.shadows.method;
        ++stats->shadowCases[m == ShadowMethod::kProjected ? "projected" : m == ShadowMethod::kMap ? "map" : "volume"];
        if (GouraudLightTerms(scene.render)) ++stats->shadowCases[kGouraudShadowCases];
    }
    if (stats && HasClosedMesh(scene)) ++stats->closedMeshCases;
    // The shared stage first: every later oracle takes its triangles as given.
    const SharedStageResult shared = CheckSharedStage(scene, out.triangles, &out.stats.vertex);
    if (stats) {
        stats->sharedStageVertices += shared.verticesChecked;
        stats->sharedStageTriangles += shared.trianglesChecked;
        stats->sharedStageAmbiguous += shared.ambiguous;
        stats->sharedStageExactCounts += shared.countsExact;
        stats->sharedStageNormals += shared.normalsChecked;
        stats->sharedStageAmbiguous += shared.ambiguousNormals;
    }
    if (!shared.failure.empty())
        return {"shared vertex stage differs from the independent projection", "reference", shared.failure};
    // Scanned polygons: the shared rows against the direct evaluation, and coverage: the fan's.
    if (!out.polygons.empty()) {
        const PolygonCheckResult polygons = CheckScannedPolygons(scene, out);
        if (stats) {
            auto& c = stats->polygons;
            const PolygonStats& ps = out.stats.polygons;
            ++c["cases"];
            c["scanned"] += ps.scanned, c["fanned_clipped"] += ps.clipped, c["fanned_not_convex"] += ps.notConvex;
            c["fanned_degenerate"] += ps.degenerate, c["culled"] += ps.culled;
            c["rows_checked"] += polygons.rows;
        }
        if (!polygons.failure.empty())
            return {"scanned polygon rows differ from the direct evaluation", "reference", polygons.failure};
        if (out.stats.polygons.scanned > 0) {
            const Image fan = ref::Render(Triangulated(scene));
            if (!SameBits(fan.triangle, reference.triangle)) {
                std::size_t p = 0;
                while (fan.triangle[p] == reference.triangle[p]) ++p;
                return {"scanned polygons cover other samples than their fans", "reference", PixelName(scene, p)};
            }
            if (stats) ++stats->polygons["fan_coverage_frames"];
        }
    }
    // A conformant rasterizer's coverage: what both renderers share (the fill rule, the sample
    // rows and positions, the snapped vertices) against llvmpipe's.
    if (gGlOracle) {
        std::string why;
        GlRasterizer* gl = GlRasterizer::Get(&why);
        const GlComparison g =
            gl ? gl->Compare(out.triangles, reference, GlColoursOf(scene, out.stats.polygons.scanned)) : GlComparison{};
        if (!g.ran) return {"GL leg could not draw the case", "llvmpipe", gl ? g.skipped : why};
        if (stats) {
            ++stats->gl["cases"];
            stats->gl["samples"] += g.samplesCompared, stats->gl["ties"] += g.ties;
            stats->gl["excluded_samples"] += g.excludedSamples;
            stats->gl["colour_samples"] += g.colourCompared;
        }
        if (g.Differing() > 0)
            return {"GL coverage differs", "llvmpipe",
                    std::to_string(g.Differing()) + " samples (" + std::to_string(g.coverageDiffers) + " coverage, " +
                        std::to_string(g.winnerDiffers) + " winner, " + std::to_string(g.depthDiffers) +
                        " depth); first " + g.firstDifference};
    }
    return {};
}

// One target's frames: the front end, the row padding, the budget comparison, the depth and
// stencil decisions the reference left open, and the display frame. first: the float frame.
FuzzFailure CheckTarget(const Scene& scene, simd::Target t, bool firstTarget, const Image& reference,
                        const ref::RenderOutputs& out, simd::BoundsByArithmetic& bounds,
                        const std::shared_ptr<const simd::ShadowGeometry>& shadowGeometry, const SimdFaults& faults,
                        Image& first, FuzzStats* stats) {
    const char* name = simd::Info(t).name;
    if (gOnTarget) gOnTarget(name);
    simd::Renderer renderer(scene, t, simd::FrameFormat::kFloat, shadowGeometry, faults);
    renderer.GuardRowPadding(true);
    renderer.RenderFrame();
    if (FuzzFailure f = CheckFrontEnd(renderer, name, stats); f.Failed()) return f;
    if (const std::string outside = renderer.PaddingViolation(); !outside.empty())
        return {"kernel wrote outside its spans (row padding)", name, outside};
    const Image img = renderer.ToImage();
    if (stats && firstTarget && renderer.tileSize() < std::max(scene.width, scene.height)) ++stats->multiTileCases;
    if (firstTarget) first = img;
    if (const std::ptrdiff_t p = FirstNonFinite(img); p >= 0)
        return {"non-finite colour or depth", name, PixelName(scene, std::size_t(p))};
    const simd::Agreement a =
        simd::CompareToReference(scene, out.triangles, reference, out.samples, img, bounds.For(simd::ArithmeticOf(t)));
    if (stats) {
        stats->covered += a.covered;
        stats->colourAmbiguous += a.colourAmbiguous;
        stats->depthAmbiguous += a.depthAmbiguous;
        stats->shadowAmbiguous += a.shadowAmbiguous;
        stats->shadowFlips += a.shadowFlips;
        stats->lightingFlips += a.lightingFlips;
        stats->mostShadowFlipsInCase = std::max(stats->mostShadowFlipsInCase, a.shadowFlips);
        double& worst = stats->maxErrorOverBound[name];
        worst = std::max(worst, a.maxErrorOverBound);
    }
    if (!a.Passed()) return {a.failKind, name, PixelDetail(a)};
    if (FuzzFailure f = CheckDepthOutcomes(scene, renderer, img, a, name, stats); f.Failed()) return f;
    if (FuzzFailure f = CheckStencilDecisions(scene, renderer, img, reference, out,
                                              bounds.For(simd::ArithmeticOf(t)).Budget(), a, name, stats);
        f.Failed())
        return f;
    // The display frame of the same scene on the same target.
    simd::Renderer display(scene, t, simd::FrameFormat::kRgba8, shadowGeometry, faults);
    display.RenderFrame();
    if (FuzzFailure f = CheckDisplayFrame(scene, img, display.ToImage(), name); f.Failed()) return f;
    if (stats) ++stats->rgba8Frames;
    return {};
}

// The first target's frame drawn on two threads, twice (the second frame draws from the
// renderer's other set of set-up data), is its one-thread frame bit for bit.
FuzzFailure CheckTwoThreads(const Scene& scene, simd::Target target, const Image& first,
                            const std::shared_ptr<const simd::ShadowGeometry>& shadowGeometry, const SimdFaults& faults,
                            FuzzStats* stats) {
    // One pool for every case: its helper stays awake from case to case (a new thread per
    // case would rarely start before the caller had drawn the frame alone).
    // (One per checking thread: a pool serves one frame at a time.)
    thread_local const auto pool = std::make_shared<simd::WorkerPool>(2);
    pool->RunAvailable([](int) {});  // wakes the helper while the renderer is set up
    simd::Renderer two(scene, target, simd::FrameFormat::kFloat, shadowGeometry, faults);
    two.UsePool(pool);
    for (int frame = 1; frame <= 2; ++frame) {
        two.RenderFrame();
        if (FuzzFailure f = CheckFrontEnd(two, simd::Info(target).name, stats); f.Failed()) return f;
        const Image img = two.ToImage();
        if (!SameBits(img.rgb, first.rgb) || !SameBits(img.triangle, first.triangle) ||
            !SameBits(img.depth, first.depth))
            return {"two threads drew another frame than one", simd::Info(target).name,
                    "frame " + std::to_string(frame) + " of a two-thread renderer"};
    }
    if (stats) ++stats->twoThreadCases, stats->twoThreadHelperCases += two.HelperRuns() > 0;
    return {};
}

}  // namespace

void UseGlOracle(bool on) {
    if (on) {
        std::string why;
        if (!GlRasterizer::Get(&why)) throw InputError("--gl: " + why);
    }
    gGlOracle = on;
}

bool GlOracleInUse() { return gGlOracle; }

FuzzFailure CheckCase(const Scene& scene, const std::vector<simd::Target>& targets, const SimdFaults& faults,
                      Metamorphic metamorphic, FuzzStats* stats) {
    ref::RenderOutputs out;
    out.wantSamples = true;
    const Image reference = ref::Render(scene, &out);
    if (FuzzFailure f = CheckSharedStages(scene, reference, out, stats); f.Failed()) return f;
    // Shared by the targets: the bounds, and the SIMD renderer's shadow geometry.
    simd::BoundsByArithmetic bounds(scene, out.triangles, out.shadows);
    const auto shadowGeometry = simd::BuildShadowGeometry(scene, out.shadows.get());
    Image first;  // the first target's one-thread frame
    for (simd::Target t : targets)
        if (FuzzFailure f = CheckTarget(scene, t, t == targets.front(), reference, out, bounds, shadowGeometry, faults,
                                        first, stats);
            f.Failed())
            return f;
    if (!targets.empty())
        if (FuzzFailure f = CheckTwoThreads(scene, targets.front(), first, shadowGeometry, faults, stats); f.Failed())
            return f;
    for (int which = 0; which < 3; ++which) {
        if (metamorphic != Metamorphic::kAll && int(metamorphic) != which) continue;
        FuzzFailure f = MetamorphicCheck(scene, reference, out, which, stats);
        f.check = metamorphic;
        if (f.Failed()) return f;
    }
    return {};
}

}  // namespace slr
