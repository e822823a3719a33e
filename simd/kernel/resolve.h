// SPDX-License-Identifier: MIT
// The resolve of a tile into the frame (ResolveKernel).
// Part of the span kernel body (simd/span_kernel_impl.h): templates on Arch only, included
// only from simd/arch/*.cpp (docs/design.md section 6, "one target per object").
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "simd/kernel/lanes.h"

namespace slr::simd {

namespace detail {

// v's first n lanes to p: one streamed store where they are a whole batch at a batch boundary,
// lane by lane otherwise. A tile whose side is no multiple of the batch starts and ends inside
// batches, and the pixels beyond its own may be another thread's tile. (n == kLanes is a
// constant where ForEachFrameBatch knows it, so that the whole batches' loop has no branch.)
template <class Arch, class V, class N>
[[gnu::always_inline]] inline void PutLanes(void *p, const V &v, N n) {
    using L = Lanes<Arch>;
    using B = typename L::F;
    B bits;
    if constexpr (std::is_same_v<V, B>)
        bits = v;
    else
        bits = L::AsFloat(v);
    if (int(n) == int(B::size)) {
        L::Stream(static_cast<float *>(p), bits);
        return;
    }
    alignas(64) float lanes[B::size];
    bits.store_unaligned(lanes);
    std::memcpy(p, lanes, std::size_t(int(n)) * sizeof(float));
}

// piece(i, n) over a row's pixels [0, cols) in pieces up to each batch boundary of the frame
// (firstLane: the row's first pixel's index in its plane): a partial batch where the row starts
// inside one, the whole batches (n an integral constant), then what is left.
template <int kLanes, class Piece>
[[gnu::always_inline]] inline void ForEachFrameBatch(std::uintptr_t firstLane, int cols, const Piece &piece) {
    int i = std::min(cols, int((std::uintptr_t(kLanes) - firstLane % std::uintptr_t(kLanes)) % std::uintptr_t(kLanes)));
    if (i > 0) piece(0, i);
    for (; i + kLanes <= cols; i += kLanes) piece(i, std::integral_constant<int, kLanes>{});
    if (i < cols) piece(i, cols - i);
}

}  // namespace detail

template <class Arch>
void ResolveKernel::operator()(Arch, const ResolveInput &in) const {
    using L = detail::Lanes<Arch>;
    using B = typename L::F;
    using BI = typename L::I;
    constexpr int kLanes = int(B::size);
    static_assert(kLanes <= kRowPadding);
    const BI none(static_cast<std::int32_t>(kResolveNoTriangle));
    const bool rgba8 = in.rgba != nullptr;
    const B bg[3] = {B(in.background[0]), B(in.background[1]), B(in.background[2])};
    auto to8 = [](const B &v) __attribute__((always_inline)) {  // clamp (NaN to 0), scale, round half up
        const B clamped = L::Select(v > B(1.0f), B(1.0f), L::Select(v > B(0.0f), v, B(0.0f)));
        return L::ToInt(clamped * B(255.0f) + B(0.5f));  // two roundings on every target (v >= 0: truncation)
    };
    const BI bg8 = to8(bg[0]) | (to8(bg[1]) << 8) | (to8(bg[2]) << 16) | BI(std::int32_t(0xFF000000u));
    const BI alpha(std::int32_t(0xFF000000u));
    // Every plane has the z plane's alignment (64-byte bases, one stride).
    float *const z = in.z, *const r = in.r, *const g = in.g, *const b = in.b;
    std::uint32_t *const id = in.id, *const rgba = in.rgba;
    auto firstLane = [&](std::ptrdiff_t dst) { return reinterpret_cast<std::uintptr_t>(z + dst) / sizeof(float); };
    if (in.tile.id == nullptr) {  // nothing drawn: the background, depth 1, no triangle
        const B one(1.0f);
        for (int j = 0; j < in.rows; ++j) {
            const std::ptrdiff_t dst = j * in.frameStride;
            detail::ForEachFrameBatch<kLanes>(
                firstLane(dst), in.cols, [&](int i, auto n) __attribute__((always_inline)) {
                    detail::PutLanes<Arch>(z + dst + i, one, n);
                    if (rgba8) {
                        detail::PutLanes<Arch>(rgba + dst + i, bg8, n);
                    } else {
                        detail::PutLanes<Arch>(r + dst + i, bg[0], n);
                        detail::PutLanes<Arch>(g + dst + i, bg[1], n);
                        detail::PutLanes<Arch>(b + dst + i, bg[2], n);
                        detail::PutLanes<Arch>(id + dst + i, none, n);
                    }
                });
        }
        L::StreamFence();
        return;
    }
    const float *const tr = in.tile.r, *const tg = in.tile.g, *const tb = in.tile.b, *const tz = in.tile.z;
    const auto *const tid = reinterpret_cast<const std::int32_t *>(in.tile.id);
    for (int j = 0; j < in.rows; ++j) {
        const std::ptrdiff_t src = j * in.tile.stride, dst = j * in.frameStride;
        // (a tile row has kRowPadding readable pixels past its end)
        detail::ForEachFrameBatch<kLanes>(
            firstLane(dst), in.cols, [&](int i, auto n) __attribute__((always_inline)) {
                const BI tri = BI::load_unaligned(tid + src + i);
                const auto uncovered = L::IntEq(tri, none);
                const B cr = B::load_unaligned(tr + src + i), cg = B::load_unaligned(tg + src + i),
                        cb = B::load_unaligned(tb + src + i);
                detail::PutLanes<Arch>(z + dst + i, B::load_unaligned(tz + src + i), n);
                if (rgba8) {
                    const BI pixel = to8(cr) | (to8(cg) << 8) | (to8(cb) << 16) | alpha;
                    detail::PutLanes<Arch>(rgba + dst + i, L::Select(uncovered, L::AsFloat(bg8), L::AsFloat(pixel)), n);
                } else {
                    detail::PutLanes<Arch>(r + dst + i, L::Select(uncovered, bg[0], cr), n);
                    detail::PutLanes<Arch>(g + dst + i, L::Select(uncovered, bg[1], cg), n);
                    detail::PutLanes<Arch>(b + dst + i, L::Select(uncovered, bg[2], cb), n);
                    detail::PutLanes<Arch>(id + dst + i, tri, n);
                }
            });
    }
    L::StreamFence();  // the frame complete before another thread (or the caller) reads it
}

template <class Arch>
void ClearTileKernel::operator()(Arch, const ClearTileInput &in) const {
    using L = detail::Lanes<Arch>;
    using B = typename L::F;
    using BI = typename L::I;
    constexpr int kLanes = int(B::size);
    static_assert(kLanes <= kRowPadding);
    const B far(1.0f);
    const BI none(static_cast<std::int32_t>(kResolveNoTriangle));
    // Whole batches to the row's last pixel: the padding after it holds at least a batch.
    for (int j = 0; j < in.rows; ++j) {
        float *const z = in.z + j * in.stride;
        std::int32_t *const id = reinterpret_cast<std::int32_t *>(in.id + j * in.stride);
        for (int i = 0; i < in.cols; i += kLanes) {
            far.store_unaligned(z + i);
            none.store_unaligned(id + i);
        }
    }
}

}  // namespace slr::simd
