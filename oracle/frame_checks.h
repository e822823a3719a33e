// SPDX-License-Identifier: MIT
// The oracles of one SIMD frame beyond the error budget's comparison (simd::CompareToReference):
// the display frame against the float frame quantised, the depth tests and shadow-volume
// decisions the reference left open against the renderer's own depths and volumes, and the
// vectorised front end against the shared scalar stage, bit for bit.
#pragma once

#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/scene.h"
#include "oracle/error_budget.h"
#include "oracle/verdict.h"
#include "reference/renderer.h"
#include "simd/renderer.h"

namespace slr {

// Bitwise equality: NaN is equal to itself, -0 differs from +0 (frames drawn the same way are the
// same bits).
template <class T>
bool SameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// The first pixel whose colour or depth is NaN or infinite; -1 if none.
std::ptrdiff_t FirstNonFinite(const Image& img);

// "pixel (i,j)" of pixel index p.
std::string PixelName(const Scene& scene, std::size_t p);

// The RGBA8 frame is the float frame quantised: colour by the kernel's rule, the background where
// nothing was drawn, coverage and depth as in the float frame.
FuzzFailure CheckDisplayFrame(const Scene& scene, const Image& exact, const Image& display, const char* target);

// The depth-test outcomes the reference's exact depths left open (a.depthAmbiguousPixels),
// decided by the renderer's own float depths.
FuzzFailure CheckDepthOutcomes(const Scene& scene, const simd::Renderer& renderer, const Image& img,
                               const simd::Agreement& a, const char* target, FuzzStats* stats);

// Shadow volumes: the samples whose decision the reference left open, shaded with the
// visibilities the renderer's own volumes give, within the budget without shadow allowance.
FuzzFailure CheckStencilDecisions(const Scene& scene, const simd::Renderer& renderer, const Image& img,
                                  const Image& reference, const ref::RenderOutputs& out,
                                  const simd::ErrorBudget& budget, const simd::Agreement& a, const char* target,
                                  FuzzStats* stats);

// The frame's triangles and set-up as the vectorised front end made them against the shared
// scalar stage's, bit for bit.
FuzzFailure CheckFrontEnd(const simd::Renderer& renderer, const char* target, FuzzStats* stats);

}  // namespace slr
