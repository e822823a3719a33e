// SPDX-License-Identifier: MIT
// The frame comparison: a SIMD frame against the reference's, pixel by pixel, within the error
// budget (error_budget.h), with the ambiguous outcomes counted.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "oracle/error_budget.h"
#include "reference/raster.h"
#include "reference/scanline.h"

namespace slr::simd {

std::string Agreement::Summary() const {
    std::ostringstream s;
    s << covered << " covered pixels: " << colourFailures << " colour, " << coverageMismatches << " coverage, "
      << depthMismatches << " depth, " << viewDepthFailures << " view-depth failures; ambiguous: " << depthAmbiguous
      << " depth, " << colourAmbiguous << " colour, " << shadowAmbiguous
      << " shadow; decisions flipped: " << shadowFlips << " shadow, " << lightingFlips << " lighting";
    if (shadowFlips + lightingFlips > 0) s << " (max |error| " << maxFlipError << ", within the budget's allowance)";
    s << "; max |error| " << maxAbsError << ", max error/bound " << maxErrorOverBound << " (flips apart)";
    if (!failKind.empty())
        s << "; first failure: " << failKind << " at (" << failX << "," << failY << ") channel " << failChannel
          << " simd " << failSimd << " reference " << failReference << " bound " << failBound;
    return s.str();
}

Agreement CompareToReference(const Scene& scene, const std::vector<ScreenTriangle>& triangles, const Image& reference,
                             const std::vector<ref::SampleVaryings>& samples, const Image& simd,
                             std::vector<double>* ratio, std::shared_ptr<const ref::ShadowModel> shadows) {
    ReferenceBounds bounds(scene, triangles, std::move(shadows));
    return CompareToReference(scene, triangles, reference, samples, simd, bounds, ratio);
}

Agreement CompareToReference(const Scene& scene, const std::vector<ScreenTriangle>& triangles, const Image& reference,
                             const std::vector<ref::SampleVaryings>& samples, const Image& simd,
                             ReferenceBounds& bounds, std::vector<double>* ratio) {
    Agreement a;
    if (ratio) ratio->assign(std::size_t(scene.width) * std::size_t(scene.height), 0.0);
    auto mark = [&](std::size_t idx, double value) {
        if (ratio) (*ratio)[idx] = std::max((*ratio)[idx], value);
    };
    const ErrorBudget& budget = bounds.Budget();
    // The failure reported is the first of the gravest kind (in this order), not merely the
    // first in scan order: the fuzzer's reducer keeps a step only if the kind stays the same,
    // and with scan order alone removing a light could put a colour failure before a coverage
    // one and stop the reduction.
    static constexpr const char* kGravity[] = {"simd wrote a triangle id the frame does not have",
                                               "simd wrote a sample its triangle does not cover",
                                               "coverage differs",
                                               "depth test outcome differs",
                                               "colour beyond its bound",
                                               "view depth beyond its bound"};
    auto rank = [](const std::string& kind) {
        return int(std::find(std::begin(kGravity), std::end(kGravity), kind) - std::begin(kGravity));
    };
    auto fail = [&](const char* kind, int i, int j, int c, double s, double r, double bound) {
        if (!a.failKind.empty() && rank(a.failKind) <= rank(kind)) return;
        a.failKind = kind;
        a.failX = i, a.failY = j, a.failChannel = c;
        a.failSimd = s, a.failReference = r, a.failBound = bound;
    };
    auto covers = [&](std::uint32_t t, int i, int j) {
        return ref::SampleCovered(ref::SetupCoverage(triangles[t], scene.height), i, j);
    };
    for (int j = 0; j < scene.height; ++j) {
        for (int i = 0; i < scene.width; ++i) {
            ++a.pixels;
            const std::size_t idx = reference.Index(i, j);
            const std::uint32_t r = reference.triangle[idx], s = simd.triangle[idx];
            if (r != kNoTriangle) ++a.covered;
            if (s != kNoTriangle && s >= triangles.size()) {  // (an unwritten or corrupt id plane)
                ++a.coverageMismatches;
                mark(idx, 2);
                fail("simd wrote a triangle id the frame does not have", i, j, -1, s, r, 0);
                continue;
            }
            if (s != kNoTriangle && !covers(s, i, j)) {
                ++a.coverageMismatches;
                mark(idx, 2);
                fail("simd wrote a sample its triangle does not cover", i, j, -1, s, r, 0);
                continue;
            }
            if (r != s) {
                if (r == kNoTriangle || s == kNoTriangle) {
                    // One depth test against the far clear value went the other way.
                    const std::uint32_t t = r == kNoTriangle ? s : r;
                    if (std::abs(budget.ExactWindowDepth(t, i, j) - 1.0) <= budget.WindowDepth(t)) {
                        ++a.depthAmbiguous;
                        a.depthAmbiguousPixels.push_back(idx);
                    } else {
                        ++a.coverageMismatches;
                        mark(idx, 2);
                        fail("coverage differs", i, j, -1, s, r, 0);
                    }
                } else {
                    const double zr = budget.ExactWindowDepth(r, i, j), zs = budget.ExactWindowDepth(s, i, j);
                    const double tol = budget.WindowDepth(r) + budget.WindowDepth(s);
                    if (std::abs(zr - zs) <= tol) {
                        ++a.depthAmbiguous;
                        a.depthAmbiguousPixels.push_back(idx);
                    } else {
                        ++a.depthMismatches;
                        mark(idx, 2);
                        fail("depth test outcome differs", i, j, -1, zs, zr, tol);
                    }
                }
                continue;
            }
            if (r == kNoTriangle) continue;
            const SampleBudget& b = bounds.Colour(idx, r, samples[idx], i, j);
            a.colourAmbiguous += b.ambiguous;
            a.shadowAmbiguous += b.shadowAmbiguous;
            if (b.shadowAmbiguous) a.shadowAmbiguousPixels.push_back(idx);
            bool flipped = false;
            double flipError = 0;
            for (int c = 0; c < 3; ++c) {
                const double err = std::abs(double(simd.rgb[3 * idx + c]) - reference.rgb[3 * idx + c]);
                if (err > b.colourWithoutFlips[c] && err <= b.colour[c]) flipped = true;
                flipError = std::max(flipError, err);
            }
            if (flipped) {
                ++(b.shadowAmbiguous ? a.shadowFlips : a.lightingFlips);
                a.maxFlipError = std::max(a.maxFlipError, flipError);
            }
            for (int c = 0; c < 3; ++c) {
                const double sv = simd.rgb[3 * idx + c], rv = reference.rgb[3 * idx + c];
                const double err = std::abs(sv - rv);
                a.maxAbsError = std::max(a.maxAbsError, err);
                if (b.colour[c] > 0 && !flipped) a.maxErrorOverBound = std::max(a.maxErrorOverBound, err / b.colour[c]);
                mark(idx, b.colour[c] > 0 ? err / b.colour[c] : (err > 0 ? 2.0 : 0.0));
                if (!(err <= b.colour[c])) {
                    ++a.colourFailures;
                    fail("colour beyond its bound", i, j, c, sv, rv, b.colour[c]);
                }
            }
            const double dr = reference.depth[idx], ds = simd.depth[idx];
            const double dtol = budget.ViewDepth(r, dr);
            if (!(std::abs(dr - ds) <= dtol)) {
                ++a.viewDepthFailures;
                fail("view depth beyond its bound", i, j, -1, ds, dr, dtol);
            }
        }
    }
    return a;
}

}  // namespace slr::simd
