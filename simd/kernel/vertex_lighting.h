// SPDX-License-Identifier: MIT
// Gouraud's vertex colours on batches of vertices (VertexLightingKernel), by the span kernel's
// own lighting function.
// Part of the span kernel body (simd/span_kernel_impl.h): templates on Arch only, included
// only from simd/arch/*.cpp (docs/design.md, "one target per object").
#pragma once

#include <cstdint>
#include <cstring>

#include "simd/kernel/lighting.h"

namespace slr::simd {
namespace detail {

template <class Arch, bool kBlinn, unsigned kFaults>
void LightVerticesT(const KernelParams& params, const VertexLightingInput& in) {
    using L = Lanes<Arch>;
    using B = typename L::F;
    constexpr int kLanes = int(B::size);
    static_assert(kLanes <= kRowPadding);
    const B lane = B::load_unaligned(LaneNumbers<Arch>::kValues);
    // Writes v's first n lanes to p: whole batches directly, a run's last one lane by lane (the
    // values past it may be another thread's).
    auto put = [](float* p, const B& v, int n) {
        if (n == kLanes) return v.store_unaligned(p);
        alignas(64) float lanes[kLanes];
        v.store_unaligned(lanes);
        std::memcpy(p, lanes, std::size_t(n) * sizeof(float));
    };
    auto always = [](int, const B& attenuation) { return attenuation; };  // Gouraud has no shadows
    // Runs of vertices of one material (an object's), in batches.
    for (int first = 0; first < in.count;) {
        const std::int32_t material = in.material[first];
        int end = first + 1;
        while (end < in.count && in.material[end] == material) ++end;
        const MaterialConstants& m = params.materials[material];
        for (int k = first; k < end; k += kLanes) {
            int n = end - k < kLanes ? end - k : kLanes;
            if constexpr ((kFaults & kFaultLaneMask) != 0) n = n < kLanes ? n : kLanes - 1;
            const auto pass = lane < B(float(n));
            const Vec3B<Arch> p{B::load_unaligned(in.x + k), B::load_unaligned(in.y + k), B::load_unaligned(in.z + k)};
            const Vec3B<Arch> normal{B::load_unaligned(in.nx + k), B::load_unaligned(in.ny + k),
                                     B::load_unaligned(in.nz + k)};
            Vec3B<Arch> v;
            if (params.perspectiveCamera)
                v = Normalize<Arch>({B(params.eye[0]) - p.x, B(params.eye[1]) - p.y, B(params.eye[2]) - p.z});
            else
                v = {B(params.viewVector[0]), B(params.viewVector[1]), B(params.viewVector[2])};
            const B nDotV = Dot(normal, v);
            const Vec3B<Arch> front =
                Illuminate<Arch, kBlinn, kFaults>(params.lights, m, p, normal, v, nDotV, pass, always);
            put(in.frontR + k, front.x, n);
            put(in.frontG + k, front.y, n);
            put(in.frontB + k, front.z, n);
            if (in.backR) {  // the other side: -N (so N.V negated too)
                const Vec3B<Arch> back = Illuminate<Arch, kBlinn, kFaults>(
                    params.lights, m, p, {-normal.x, -normal.y, -normal.z}, v, -nDotV, pass, always);
                put(in.backR + k, back.x, n);
                put(in.backG + k, back.y, n);
                put(in.backB + k, back.z, n);
            }
        }
        first = end;
    }
}

}  // namespace detail

template <class Arch>
void VertexLightingKernel::operator()(Arch, const KernelParams& params, const VertexLightingInput& in) const {
    if (params.blinn)
        detail::LightVerticesT<Arch, true, kFaultNone>(params, in);
    else
        detail::LightVerticesT<Arch, false, kFaultNone>(params, in);
}

template <unsigned kFaults>
template <class Arch>
void FaultyVertexLightingKernel<kFaults>::operator()(Arch, const KernelParams& params,
                                                     const VertexLightingInput& in) const {
    if (params.blinn)
        detail::LightVerticesT<Arch, true, kFaults>(params, in);
    else
        detail::LightVerticesT<Arch, false, kFaults>(params, in);
}

}  // namespace slr::simd
