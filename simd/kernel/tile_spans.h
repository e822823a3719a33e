// SPDX-License-Identifier: MIT
// One triangle's spans in one tile on batches of doubles, a row per lane (TileSpansKernel,
// simd/span_kernel.h: the bounds and why they are exact).
// Part of the span kernel body (simd/span_kernel_impl.h): templates on Arch only, included
// only from simd/arch/*.cpp (docs/design.md, "one target per object").
#pragma once

#include <cstdint>
#include <type_traits>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "simd/kernel/vertex_projection.h"
#include "simd/span_kernel.h"

namespace slr::simd {
namespace detail {

// Lane k's number, k = 0 .. 15 (the widest batch of doubles is 8). A member of a template on
// Arch: an inline variable would be one symbol shared by every target's object
// (scripts/check-arch-objects.sh).
template <class Arch>
struct DoubleLaneNumbers {
    alignas(64) static constexpr double kValues[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
};

#if defined(__x86_64__)
// AVX-512: a batch of rows' spans written in one go. The rows with samples are compressed to
// the front of each field's lanes, and the fields interleaved into SpanInput's layout (seven
// 32-bit words per span) by two-source permutations from four vectors: (y | x0), (x1 | b1),
// (b2 | db1), (db2 | -): word o = 7 s + f of the output is field f of span s.
template <class Arch>
struct SpanInterleave {
    struct Tables {
        alignas(64) std::int32_t low[4][16] = {}, high[4][16] = {};  // from fields 0-3, 4-6
        std::uint16_t fromHigh[4] = {};
    };
    static constexpr Tables Make() {
        Tables t;
        for (int o = 0; o < 64; ++o) {
            const int span = o / 7, field = o % 7, j = o / 16, l = o % 16;
            if (span >= 8) continue;
            if (field < 4) {
                t.low[j][l] = field * 8 + span;
            } else {
                t.high[j][l] = (field - 4) * 8 + span;
                t.fromHigh[j] = std::uint16_t(t.fromHigh[j] | (1u << l));
            }
        }
        return t;
    }
    static constexpr Tables kTables = Make();
};

// Rows row .. row + rows - 1 (rows <= 8) with their bounds and barycentrics in lanes; returns
// how many had samples, written from out.
template <class Arch>
int StoreSpanBatch(__m512d first, __m512d last, __m512d b1, __m512d b2, int rows, int tileRow, int tileX0, float db1,
                   float db2, SpanInput* out) {
    static_assert(sizeof(SpanInput) == 7 * sizeof(std::int32_t));
    const __mmask8 valid = _mm512_mask_cmp_pd_mask(__mmask8((1u << rows) - 1u), first, last, _CMP_LE_OQ);
    if (valid == 0) return 0;
    const int n = __builtin_popcount(valid);
    const __m256i column0 = _mm256_set1_epi32(tileX0);
    // (In zmm: the 256-bit compress needs AVX-512VL, which the target does not assume.)
    auto pack = [valid](__m256i v) {
        return _mm512_castsi512_si256(_mm512_maskz_compress_epi32(__mmask16(valid), _mm512_castsi256_si512(v)));
    };
    const __m256i y = pack(_mm256_add_epi32(_mm256_set1_epi32(tileRow), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)));
    const __m256i x0 = pack(_mm256_sub_epi32(_mm512_cvttpd_epi32(first), column0));
    const __m256i x1 =
        pack(_mm256_sub_epi32(_mm256_add_epi32(_mm512_cvttpd_epi32(last), _mm256_set1_epi32(1)), column0));
    const __m256i fb1 = pack(_mm256_castps_si256(_mm512_cvtpd_ps(b1)));
    const __m256i fb2 = pack(_mm256_castps_si256(_mm512_cvtpd_ps(b2)));
    auto join = [](__m256i lo, __m256i hi) { return _mm512_inserti64x4(_mm512_castsi256_si512(lo), hi, 1); };
    const __m512i yx0 = join(y, x0), x1b1 = join(x1, fb1);
    const __m512i b2db1 = join(fb2, _mm256_castps_si256(_mm256_set1_ps(db1)));
    const __m512i db2Lanes = _mm512_castps_si512(_mm512_set1_ps(db2));
    const auto& t = SpanInterleave<Arch>::kTables;
    auto* words = reinterpret_cast<std::int32_t*>(out);
    const int total = 7 * n;
    for (int j = 0; j * 16 < total; ++j) {
        const __m512i low = _mm512_permutex2var_epi32(yx0, _mm512_load_si512(t.low[j]), x1b1);
        const __m512i high = _mm512_permutex2var_epi32(b2db1, _mm512_load_si512(t.high[j]), db2Lanes);
        const __m512i v = _mm512_mask_mov_epi32(low, __mmask16(t.fromHigh[j]), high);
        const int left = total - 16 * j;
        _mm512_mask_storeu_epi32(words + 16 * j, left >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << left) - 1u), v);
    }
    return n;
}
#endif

template <class Arch>
int TileSpansT(const TileSpansInput& in) {
#if defined(__x86_64__)
    constexpr bool kBatchStores = std::is_base_of<xsimd::avx512f, Arch>::value;
#else
    constexpr bool kBatchStores = false;
#endif
    if (!kBatchStores && in.rowEnd - in.rowBegin < in.minRows) return -1;
    using L = DoubleLanes<Arch>;
    using D = typename L::D;
    constexpr int kLanes = int(D::size);
    static_assert(kLanes <= 16);
    alignas(64) double lo[kLanes], hi[kLanes], b1[kLanes], b2[kLanes];
    const TriangleWalk& w = *in.walk;
    // The sloped edges: num = dx (ys - y0) + c with c = dy x0 - 128 dy - t (in int64, exact).
    D dx[3], y0[3], c[3], den[3];
    bool right[3];
    int sloped = 0;
    for (const SpanEdge& e : w.edges.edges) {
        if (e.dy == 0) continue;
        dx[sloped] = D(double(e.dx));
        y0[sloped] = D(double(e.y0));
        c[sloped] = D(double(std::int64_t(e.dy) * e.x0 - 128 * std::int64_t(e.dy) - e.threshold));
        den[sloped] = D(256.0 * double(e.dy > 0 ? e.dy : -e.dy));
        right[sloped] = e.dy > 0;
        ++sloped;
    }
    const D laneRow = D::load_unaligned(DoubleLaneNumbers<Arch>::kValues), xMin = D(double(in.xMin)),
            xMax = D(double(in.xMax));
    const D p0x = D(w.p0x), p0y = D(w.p0y), ex1 = D(w.ex1), ey1 = D(w.ey1), ex2 = D(w.ex2), ey2 = D(w.ey2),
            invArea = D(w.invArea), half = D(0.5);
    int n = 0;
    for (int row = in.rowBegin; row < in.rowEnd; row += kLanes) {
        const D j = D(double(row)) + laneRow;
        const D ys = j * D(256.0) + D(128.0);
        D first = xMin, last = xMax;
        for (int s = 0; s < sloped; ++s) {
            const D q = L::Floor((dx[s] * (ys - y0[s]) + c[s]) / den[s]);
            if (right[s])
                last = L::Min(last, q);
            else
                first = L::Max(first, D(0.0) - q);
        }
        const D px = first + half - p0x, py = j + half - p0y;
        const D b1Lanes = (px * ey2 - py * ex2) * invArea, b2Lanes = (ex1 * py - ey1 * px) * invArea;
        const int rows = in.rowEnd - row < kLanes ? in.rowEnd - row : kLanes;
#if defined(__x86_64__)
        if constexpr (kBatchStores) {
            n += StoreSpanBatch<Arch>(first, last, b1Lanes, b2Lanes, rows, row - in.tileY0, in.tileX0, w.db1, w.db2,
                                      in.out + n);
            continue;
        }
#endif
        b1Lanes.store_unaligned(b1);
        b2Lanes.store_unaligned(b2);
        first.store_unaligned(lo);
        last.store_unaligned(hi);
        for (int k = 0; k < rows; ++k) {
            if (lo[k] > hi[k]) continue;
            SpanInput& span = in.out[n++];
            span.y = row + k - in.tileY0;
            span.x0 = int(lo[k]) - in.tileX0;
            span.x1 = int(hi[k]) + 1 - in.tileX0;
            span.b1 = float(b1[k]);
            span.b2 = float(b2[k]);
            span.db1 = w.db1;
            span.db2 = w.db2;
        }
    }
    return n;
}

}  // namespace detail

template <class Arch>
int TileSpansKernel::operator()(Arch, const TileSpansInput& in) const {
    return detail::TileSpansT<Arch>(in);
}

}  // namespace slr::simd
