// SPDX-License-Identifier: MIT
#include "oracle/frame_checks.h"

#include <cmath>
#include <sstream>

#include "oracle/front_end_check.h"

namespace slr {
namespace {

// The display frame's rule (simd/span_kernel_impl.h, ResolveKernel): clamp to [0, 1] in float
// (NaN to 0), times 255, plus 0.5, truncated.
int Quantise(double v) {
    const float f = float(v);
    const float clamped = f > 1.0f ? 1.0f : (f > 0.0f ? f : 0.0f);
    return int(clamped * 255.0f + 0.5f);
}

}  // namespace

std::ptrdiff_t FirstNonFinite(const Image& img) {
    for (std::size_t p = 0; p < img.triangle.size(); ++p) {
        if (img.triangle[p] == kNoTriangle) continue;
        if (!std::isfinite(img.depth[p])) return std::ptrdiff_t(p);
        for (std::size_t c = 0; c < 3; ++c)
            if (!std::isfinite(img.rgb[3 * p + c])) return std::ptrdiff_t(p);
    }
    return -1;
}

std::string PixelName(const Scene& scene, std::size_t p) {
    return "pixel (" + std::to_string(p % std::size_t(scene.width)) + "," +
           std::to_string(p / std::size_t(scene.width)) + ")";
}

// The RGBA8 frame is the float frame quantised: colour by Quantise, the background where
// nothing was drawn, coverage and depth as in the float frame.
FuzzFailure CheckDisplayFrame(const Scene& scene, const Image& exact, const Image& display, const char* target) {
    for (std::size_t p = 0; p < exact.triangle.size(); ++p) {
        const bool covered = exact.triangle[p] != kNoTriangle;
        if ((display.triangle[p] != kNoTriangle) != covered)
            return {"RGBA8 frame's coverage differs from the float frame's", target, PixelName(scene, p)};
        if (covered && std::memcmp(&display.depth[p], &exact.depth[p], sizeof(double)) != 0)
            return {"RGBA8 frame's depth differs from the float frame's", target,
                    PixelName(scene, p) + ": " + std::to_string(display.depth[p]) + " vs " +
                        std::to_string(exact.depth[p])};
        for (std::size_t c = 0; c < 3; ++c) {
            const int expected = Quantise(covered ? exact.rgb[3 * p + c] : scene.background[c]);
            const long got = std::lround(display.rgb[3 * p + c] * 255.0);
            if (got != expected)
                return {"RGBA8 frame is not the float frame quantised", target,
                        PixelName(scene, p) + " channel " + std::to_string(c) + ": " + std::to_string(got) +
                            ", float " + std::to_string(exact.rgb[3 * p + c]) + " quantises to " +
                            std::to_string(expected)};
        }
    }
    return {};
}

// The depth-test outcomes the reference's exact depths left open (a.depthAmbiguousPixels),
// decided by the renderer's own float depths: the nearest candidate wins, and of equal ones the
// first drawn (the kernel's test is strictly less, in submission order); against the cleared
// depth 1, strictly less too.
FuzzFailure CheckDepthOutcomes(const Scene& scene, const simd::Renderer& renderer, const Image& img,
                               const simd::Agreement& a, const char* target, FuzzStats* stats) {
    for (std::size_t p : a.depthAmbiguousPixels) {
        const int i = int(p % std::size_t(scene.width)), j = int(p / std::size_t(scene.width));
        const auto candidates = renderer.DepthCandidates(i, j);
        std::uint32_t expected = kNoTriangle;
        float nearest = 1.0f;
        bool tie = false;
        for (const auto& c : candidates) {
            if (c.z < nearest) {
                nearest = c.z, expected = c.triangle, tie = false;
            } else if (c.z == nearest && expected != kNoTriangle) {
                tie = true;
            }
        }
        if (stats) ++stats->depthDecidedByKernel, stats->depthKernelTies += tie;
        if (img.triangle[p] != expected) {
            std::ostringstream d;
            d << PixelName(scene, p) << ": drawn " << (img.triangle[p] == kNoTriangle ? -1 : int(img.triangle[p]))
              << ", the kernel's depths there choose " << (expected == kNoTriangle ? -1 : int(expected)) << " (";
            for (const auto& c : candidates) d << " triangle " << c.triangle << " z " << c.z;
            d << " )";
            return {tie ? "depth tie not won by the earlier triangle" : "depth test not won by the nearer kernel depth",
                    target, d.str()};
        }
    }
    return {};
}

// Shadow volumes: at the samples whose shadow decision the reference left open
// (a.shadowAmbiguousPixels), the frame's colour is the reference's shaded with the
// visibilities the renderer's own volumes give under the stencil rule
// (Renderer::VolumeVisibility, from its own float depths), within the budget without any
// shadow allowance. A decision its volumes do not make (a depth compare loosened by an ulp, a
// count's sign) fails here, where the budget's allowance of either decision passes it.
FuzzFailure CheckStencilDecisions(const Scene& scene, const simd::Renderer& renderer, const Image& img,
                                  const Image& reference, const ref::RenderOutputs& out,
                                  const simd::ErrorBudget& budget, const simd::Agreement& a, const char* target,
                                  FuzzStats* stats) {
    if (scene.render.shadows.method != ShadowMethod::kVolume || a.shadowAmbiguousPixels.empty()) return {};
    // ExpandLights' order from the kernel's (the directional samples first, each kind in order).
    const std::vector<LightSample> samples = ExpandLights(scene.lights);
    std::vector<std::size_t> kernelIndex(samples.size());
    std::size_t next = 0;
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t l = 0; l < samples.size(); ++l)
            if (samples[l].directional == (pass == 0)) kernelIndex[l] = next++;
    for (std::size_t p : a.shadowAmbiguousPixels) {
        if (img.triangle[p] != reference.triangle[p]) continue;  // (another surface: the depth oracle's)
        const int i = int(p % std::size_t(scene.width)), j = int(p / std::size_t(scene.width));
        const std::vector<float> decided = renderer.VolumeVisibility(i, j);
        if (decided.size() != samples.size()) return {};
        std::vector<double> vis(samples.size());
        for (std::size_t l = 0; l < samples.size(); ++l) vis[l] = decided[kernelIndex[l]];
        Vec3 expected(0);
        const simd::SampleBudget b = budget.Colour(reference.triangle[p], out.samples[p], i, j, &vis, &expected);
        if (stats) ++stats->stencilDecided;
        for (int c = 0; c < 3; ++c) {
            const double got = img.rgb[3 * p + std::size_t(c)];
            if (!(std::abs(got - expected[c]) <= b.colour[c])) {
                std::ostringstream d;
                d << PixelName(scene, p) << " channel " << c << ": simd " << got << ", the reference under the "
                  << "stencil's decisions (visibility";
                for (double v : vis) d << " " << v;
                d << ") " << expected[c] << " within " << b.colour[c];
                return {"shadow decision its own volumes do not make", target, d.str()};
            }
        }
    }
    return {};
}

// The front-end oracle: the frame's triangles and set-up as the vectorised front end made them
// against the shared scalar stage's, bit for bit.
FuzzFailure CheckFrontEnd(const simd::Renderer& renderer, const char* target, FuzzStats* stats) {
    std::size_t compared = 0;
    if (const std::string d = simd::CompareFrontEndWithScalar(renderer, &compared); !d.empty())
        return {"vectorised front end differs from the shared scalar stage", target, d};
    if (stats) stats->frontEndTriangles += compared;
    return {};
}

}  // namespace slr
