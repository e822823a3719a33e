// SPDX-License-Identifier: MIT
// The reference against POV-Ray's render of the exported scene: interior pixels within 2/65535,
// edge pixels by the position-tolerant rule, shadow edges within POV-Ray's float reach.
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
#include "harness/crosscheck/crosscheck.h"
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

}  // namespace slr
