// SPDX-License-Identifier: MIT
// Test-only: the span kernel with planted faults, for the baseline target (baseline flags).
#include "tests/fuzz/faulty_kernel.h"

#include "simd/span_kernel_impl.h"
#include "tests/fuzz/faulty_span_kernel.h"

namespace slr::test {

#if defined(__aarch64__)
using FaultArch = xsimd::neon64;
simd::Target FaultyKernelTarget() { return simd::Target::kNeon64; }
#else
using FaultArch = xsimd::sse2;
simd::Target FaultyKernelTarget() { return simd::Target::kSse2; }
#endif

simd::SpanFunction FaultyKernel(unsigned fault) {
    switch (fault) {
        case simd::kFaultDropAttenuation:
            return &FaultyShade<simd::kFaultDropAttenuation>;
        case simd::kFaultSpanEnd:
            return &FaultyShade<simd::kFaultSpanEnd>;
        case simd::kFaultNoRenormalize:
            return &FaultyShade<simd::kFaultNoRenormalize>;
        case simd::kFaultLaneMask:
            return &FaultyShade<simd::kFaultLaneMask>;
        case simd::kFaultDepthTie:
            return &FaultyShade<simd::kFaultDepthTie>;
        default:
            return nullptr;
    }
}

template <unsigned kFaults>
static void CallVertexLighting(const simd::KernelParams& p, const simd::VertexLightingInput& in) {
    simd::FaultyVertexLightingKernel<kFaults>{}(FaultArch{}, p, in);
}

simd::VertexLightingFunction FaultyVertexLighting(unsigned fault) {
    switch (fault) {
        case simd::kFaultDropAttenuation:
            return &CallVertexLighting<simd::kFaultDropAttenuation>;
        case simd::kFaultLaneMask:
            return &CallVertexLighting<simd::kFaultLaneMask>;
        default:
            return nullptr;
    }
}

// The tile resolve with the display frame's rounding planted wrong: channels truncated
// (v * 255) instead of rounded (v * 255 + 0.5). Only the RGBA8 frame differs.
static void TruncatingResolve(const simd::ResolveInput& in) {
    simd::TargetKernels<FaultArch>::Resolve(in);
    if (in.rgba == nullptr || in.tile.id == nullptr) return;
    for (int j = 0; j < in.rows; ++j)
        for (int i = 0; i < in.cols; ++i) {
            const std::ptrdiff_t src = j * in.tile.stride + i;
            if (in.tile.id[src] == simd::kResolveNoTriangle) continue;
            std::uint32_t pixel = 0xFF000000u;
            const float* planes[3] = {in.tile.r, in.tile.g, in.tile.b};
            for (int c = 0; c < 3; ++c) {
                const float v = planes[c][src];
                const float clamped = v > 1.0f ? 1.0f : (v > 0.0f ? v : 0.0f);
                pixel |= std::uint32_t(clamped * 255.0f) << (8 * c);
            }
            in.rgba[j * in.frameStride + i] = pixel;
        }
}

simd::ResolveFunction FaultyResolve() { return &TruncatingResolve; }

}  // namespace slr::test
