// SPDX-License-Identifier: MIT
// The resolve of a tile into the frame (ResolveKernel).
// Part of the span kernel body (simd/span_kernel_impl.h): templates on Arch only, included
// only from simd/arch/*.cpp (docs/design.md section 6, "one target per object").
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

#include "simd/kernel/lanes.h"

namespace slr::simd {

template <class Arch>
void ResolveKernel::operator()(Arch, const ResolveInput& in) const {
    using L = detail::Lanes<Arch>;
    using B = typename L::F;
    using BI = typename L::I;
    constexpr int kLanes = int(B::size);
    static_assert(kLanes <= kRowPadding);
    const BI none(static_cast<std::int32_t>(kResolveNoTriangle));
    const bool rgba8 = in.rgba != nullptr;
    const B bg[3] = {B(in.background[0]), B(in.background[1]), B(in.background[2])};
    auto to8 = [](const B& v) {  // clamp (NaN to 0), scale, round half up (v >= 0: truncation)
        const B clamped = L::Select(v > B(1.0f), B(1.0f), L::Select(v > B(0.0f), v, B(0.0f)));
        return L::ToInt(clamped * B(255.0f) + B(0.5f));  // two roundings on every target
    };
    const BI bg8 = to8(bg[0]) | (to8(bg[1]) << 8) | (to8(bg[2]) << 16) | BI(std::int32_t(0xFF000000u));
    // Writes v's first n lanes to p: one streamed store where they are a whole batch at a batch
    // boundary, lane by lane otherwise. A tile whose side is no multiple of the batch starts
    // and ends inside batches, and the pixels beyond its own may be another thread's tile.
    auto put = [](auto* p, const auto& v, int n) {
        B bits;
        if constexpr (std::is_same_v<std::decay_t<decltype(v)>, B>)
            bits = v;
        else
            bits = L::AsFloat(v);
        if (n == kLanes) {
            L::Stream(reinterpret_cast<float*>(p), bits);
            return;
        }
        alignas(64) float lanes[kLanes];
        bits.store_unaligned(lanes);
        std::memcpy(p, lanes, std::size_t(n) * sizeof(float));
    };
    // The row's pixels in pieces up to each batch boundary of the frame (every plane has the
    // z plane's alignment: 64-byte bases, one stride).
    auto row = [&](std::ptrdiff_t dst, const auto& piece) {
        for (int i = 0; i < in.cols;) {
            const auto lane = reinterpret_cast<std::uintptr_t>(in.z + dst + i) / sizeof(float);
            const int n = std::min(in.cols - i, kLanes - int(lane % std::uintptr_t(kLanes)));
            piece(i, n);
            i += n;
        }
    };
    if (in.tile.id == nullptr) {  // nothing drawn: the background, depth 1, no triangle
        const B one(1.0f);
        for (int j = 0; j < in.rows; ++j) {
            const std::ptrdiff_t dst = j * in.frameStride;
            row(dst, [&](int i, int n) {
                put(in.z + dst + i, one, n);
                if (rgba8) {
                    put(in.rgba + dst + i, bg8, n);
                } else {
                    put(in.r + dst + i, bg[0], n);
                    put(in.g + dst + i, bg[1], n);
                    put(in.b + dst + i, bg[2], n);
                    put(in.id + dst + i, none, n);
                }
            });
        }
        L::StreamFence();
        return;
    }
    for (int j = 0; j < in.rows; ++j) {
        const std::ptrdiff_t src = j * in.tile.stride, dst = j * in.frameStride;
        row(dst, [&](int i, int n) {  // (a tile row has kRowPadding readable pixels past its end)
            const BI id = BI::load_unaligned(reinterpret_cast<const std::int32_t*>(in.tile.id + src + i));
            const auto uncovered = L::IntEq(id, none);
            const B r = B::load_unaligned(in.tile.r + src + i), g = B::load_unaligned(in.tile.g + src + i),
                    b = B::load_unaligned(in.tile.b + src + i);
            put(in.z + dst + i, B::load_unaligned(in.tile.z + src + i), n);
            if (rgba8) {
                const BI pixel = to8(r) | (to8(g) << 8) | (to8(b) << 16) | BI(std::int32_t(0xFF000000u));
                put(in.rgba + dst + i, L::Select(uncovered, L::AsFloat(bg8), L::AsFloat(pixel)), n);
            } else {
                put(in.r + dst + i, L::Select(uncovered, bg[0], r), n);
                put(in.g + dst + i, L::Select(uncovered, bg[1], g), n);
                put(in.b + dst + i, L::Select(uncovered, bg[2], b), n);
                put(in.id + dst + i, id, n);
            }
        });
    }
    L::StreamFence();  // the frame complete before another thread (or the caller) reads it
}

}  // namespace slr::simd
