// SPDX-License-Identifier: MIT
// The vertex stage's per-vertex part on batches of doubles (VertexProjectionKernel): transform,
// the clip test, perspective division, viewport and snapping, in the shared stage's operations
// and order (core/vertex_stage.cpp, Projector), so that every lane is bit for bit what the
// scalar stage computes.
// Part of the span kernel body (simd/span_kernel_impl.h): templates on Arch only, included
// only from simd/arch/*.cpp (docs/design.md, "one target per object").
#pragma once

#include <cstdint>
#include <cstring>
#include <utility>

#include "simd/span_kernel.h"

namespace slr::simd {
namespace detail {

// The double lanes of a target: xsimd's batch; the scalar build specialises it (one lane).
template <class Arch>
struct DoubleLanes {
    using D = xsimd::batch<double, Arch>;
    using I64 = xsimd::batch<std::int64_t, Arch>;
    // round-half-even(v) as an int64 for |v| < 2^51: v + 1.5 2^52 lies in [2^52, 2^53), where
    // doubles are the integers, so the addition rounds v as std::nearbyint does (the default
    // rounding mode), and the sum's low mantissa bits are the integer (two's complement, as
    // the subtraction of the constant's bits makes it).
    static void StoreRounded(std::int64_t* out, const D& v) {
        const D shifted = v + D(6755399441055744.0);
        (xsimd::bitwise_cast<I64>(shifted) - I64(std::int64_t(0x4338000000000000))).store_unaligned(out);
    }
    static D Floor(const D& v) { return xsimd::floor(v); }
    static D Min(const D& a, const D& b) { return xsimd::min(a, b); }
    static D Max(const D& a, const D& b) { return xsimd::max(a, b); }
    static D Abs(const D& v) { return xsimd::abs(v); }
    static D Select(const xsimd::batch_bool<double, Arch>& m, const D& a, const D& b) { return xsimd::select(m, a, b); }
};

template <class Arch>
void ProjectVerticesT(const VertexProjectionInput& in) {
    using L = DoubleLanes<Arch>;
    using D = typename L::D;
    constexpr int kLanes = int(D::size);
    static_assert(kLanes <= kRowPadding);
    const double* m = in.viewProjection;  // column-major: m[4 c + r]
    auto row = [&](int r, const D& x, const D& y, const D& z) {
        // GLM's mat4 * vec4 with w = 1: (m0 x + m1 y) + (m2 z + m3 1), m3 1 = m3 exactly.
        return (D(m[r]) * x + D(m[4 + r]) * y) + (D(m[8 + r]) * z + D(m[12 + r]));
    };
    const D guard = D(in.guard), width = D(in.width), height = D(in.height), half = D(0.5);
    const D scale = D(double(kVertexProjectionSubpixels));
    // Each output batch through the stack into the records (lane by lane: a chunk's last
    // records may be followed by another thread's).
    alignas(64) double lanes[5][kLanes];
    alignas(64) std::int64_t ints[3][kLanes];
    for (int i = 0; i < in.count; i += kLanes) {
        const int n = in.count - i < kLanes ? in.count - i : kLanes;
        const D px = D::load_unaligned(in.x + i), py = D::load_unaligned(in.y + i), pz = D::load_unaligned(in.z + i);
        const D cx = row(0, px, py, pz), cy = row(1, px, py, pz), cz = row(2, px, py, pz), cw = row(3, px, py, pz);
        // glm::dot(p - eye, forward): (t.x + t.y) + t.z.
        const D viewDepth = ((px - D(in.eye[0])) * D(in.forward[0]) + (py - D(in.eye[1])) * D(in.forward[1])) +
                            (pz - D(in.eye[2])) * D(in.forward[2]);
        const auto inside = (cz + cw >= D(0.0)) & (L::Abs(cx) <= guard * cw) & (L::Abs(cy) <= guard * cw);
        const D invW = D(1.0) / cw;
        const D xNdc = cx * invW, yNdc = cy * invW, zNdc = cz * invW;
        const D sx = (xNdc * half + half) * width;
        const D sy = (half - yNdc * half) * height;
        L::StoreRounded(ints[0], sx * scale);
        L::StoreRounded(ints[1], sy * scale);
        L::StoreRounded(ints[2], L::Select(inside, D(0.0), D(1.0)));
        sx.store_unaligned(lanes[0]);
        sy.store_unaligned(lanes[1]);
        (zNdc * half + half).store_unaligned(lanes[2]);
        invW.store_unaligned(lanes[3]);
        viewDepth.store_unaligned(lanes[4]);
        for (int l = 0; l < n; ++l) {
            ProjectedVertex& v = in.out[i + l];
            v.x = ints[0][l], v.y = ints[1][l], v.needsClipping = ints[2][l];
            v.sx = lanes[0][l], v.sy = lanes[1][l], v.zWin = lanes[2][l], v.q = lanes[3][l], v.viewDepth = lanes[4][l];
        }
    }
}

}  // namespace detail

template <class Arch>
void VertexProjectionKernel::operator()(Arch, const VertexProjectionInput& in) const {
    detail::ProjectVerticesT<Arch>(in);
}

}  // namespace slr::simd
