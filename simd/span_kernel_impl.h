// SPDX-License-Identifier: MIT
// The span kernel body, written once on xsimd batches. Include only from simd/arch/*.cpp.
//
// Everything here is a template on Arch (ODR: an inline non-template function compiled with
// -mavx512f in one TU and without in another would be merged by the linker, TOOLCHAIN.md §2).
// The floating-point error of every step is bounded in oracle/error_budget.h; change one, change
// the other.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

#include "simd/span_kernel.h"

namespace slr::simd {
namespace detail {

// The lane types and operations of a target. The primary template is xsimd's; the scalar
// build (simd/arch/span_scalar.cpp) specialises it with a one-lane type of the same interface.
template <class Arch>
struct Lanes {
    using F = xsimd::batch<float, Arch>;
    using I = xsimd::batch<std::int32_t, Arch>;
    using M = xsimd::batch_bool<float, Arch>;
    // xsimd 8.1 has no AVX-512 fma kernel: its generic a*b+c is not fused under
    // -ffp-contract=off, so AVX-512 calls the intrinsics.
    static constexpr bool kAvx512 = std::is_base_of<xsimd::avx512f, Arch>::value;
    static F Fma(const F& a, const F& b, const F& c) {
        if constexpr (kAvx512)
            return F(_mm512_fmadd_ps(a, b, c));
        else
            return xsimd::fma(a, b, c);
    }
    static F Fms(const F& a, const F& b, const F& c) {
        if constexpr (kAvx512)
            return F(_mm512_fmsub_ps(a, b, c));
        else
            return xsimd::fms(a, b, c);
    }
    static F Fnma(const F& a, const F& b, const F& c) {
        if constexpr (kAvx512)
            return F(_mm512_fnmadd_ps(a, b, c));
        else
            return xsimd::fnma(a, b, c);
    }
    // 1/sqrt(x): the hardware estimate (rsqrt14 on AVX-512: 2^-14; rsqrtps elsewhere:
    // 1.5 * 2^-12) and one Newton step y (3/2 - x y^2 / 2), which squares the relative error
    // (to < 0.1u resp. 3.4u) and adds 4 roundings: <= 5u resp. 9u (error_budget.h step 4).
    static F InvSqrt(const F& x) {
        F y;
        if constexpr (kAvx512) {
            y = F(_mm512_rsqrt14_ps(x));
        } else {
            y = xsimd::rsqrt(x);
        }
        const F h = F(0.5f) * x * y;
        return y * Fnma(h, y, F(1.5f));
    }
    // xsimd 8.1 emulates the float gather lane by lane (an insert per lane) on AVX2 and
    // AVX-512 alike; the instruction is native on both.
    static constexpr bool kAvx2 = std::is_base_of<xsimd::avx2, Arch>::value && !kAvx512;
    static F Gather(const float* base, const I& index) {
        if constexpr (kAvx512)
            return F(_mm512_i32gather_ps(index, base, 4));
        else if constexpr (kAvx2)
            return F(_mm256_i32gather_ps(base, index, 4));
        else
            return F::gather(base, index);
    }
    static F Abs(const F& x) { return xsimd::abs(x); }
    static I Min(const I& a, const I& b) { return xsimd::min(a, b); }
    static I Max(const I& a, const I& b) { return xsimd::max(a, b); }
    static I Floor(const F& x) { return xsimd::to_int(xsimd::floor(x)); }
    static M IntEq(const I& a, const I& b) { return xsimd::bool_cast(a == b); }
    static I AsInt(const F& x) { return xsimd::bitwise_cast<I>(x); }
    static F AsFloat(const I& x) { return xsimd::bitwise_cast<F>(x); }
    static I ToInt(const F& x) { return xsimd::to_int(x); }
    static F ToFloat(const I& x) { return xsimd::to_float(x); }
    static F Select(const M& m, const F& a, const F& b) { return xsimd::select(m, a, b); }
    static bool None(const M& m) { return xsimd::none(m); }
    // Writes the lanes of m. AVX-512 has masked stores; elsewhere the row padding makes a
    // read-modify-write of the full batch safe.
    static void Store(float* p, const M& m, const F& v) {
        if constexpr (kAvx512)
            _mm512_mask_storeu_ps(p, m, v);
        else
            xsimd::select(m, v, F::load_unaligned(p)).store_unaligned(p);
    }
    static void StoreInt(std::int32_t* p, const M& m, const I& v) {
        if constexpr (kAvx512)
            _mm512_mask_storeu_epi32(p, m, v);
        else
            xsimd::select(xsimd::bool_cast(m), v, I::load_unaligned(p)).store_unaligned(p);
    }
    // A non-temporal store to a batch-aligned address (xsimd 8.1 has none).
    static void Stream(float* p, const F& v) {
        if constexpr (kAvx512)
            _mm512_stream_ps(p, v);
        else if constexpr (std::is_base_of<xsimd::avx, Arch>::value)
            _mm256_stream_ps(p, v);
        else
            _mm_stream_ps(p, v);
    }
    static void StreamFence() { _mm_sfence(); }
};

// Two batches as one value: every operation is issued for both halves back to back. A Phong
// batch is one dependency chain of ~200 cycles (barycentrics, normalisations, pow, colour) but
// only ~50 cycles of work, and the out-of-order window cannot reach far enough into the next
// iteration to overlap it; two halves in one instruction stream give it two chains at once.
// The arithmetic per lane is unchanged, so results are bit-identical to single batches.
template <class Arch>
struct Twin {};

template <class T>
struct Pair {
    static constexpr std::size_t size = 2 * T::size;
    T lo, hi;
    Pair() = default;
    Pair(const T& both) : lo(both), hi(both) {}  // the same batch in both halves
    Pair(const T& l, const T& h) : lo(l), hi(h) {}
    template <class S, class = std::enable_if_t<std::is_arithmetic<S>::value>>
    Pair(S x) : lo(x), hi(x) {}  // broadcast
    template <class P>
    static Pair load_unaligned(const P* p) {
        return {T::load_unaligned(p), T::load_unaligned(p + T::size)};
    }
    template <class P>
    void store_unaligned(P* p) const {
        lo.store_unaligned(p);
        hi.store_unaligned(p + T::size);
    }
};

#define SLR_PAIR_BINARY(OP)                                                               \
    template <class T>                                                                    \
    inline auto operator OP(const Pair<T>& a, const Pair<T>& b) {                         \
        return Pair<decltype(a.lo OP b.lo)>{a.lo OP b.lo, a.hi OP b.hi};                  \
    }
SLR_PAIR_BINARY(+)
SLR_PAIR_BINARY(-)
SLR_PAIR_BINARY(*)
SLR_PAIR_BINARY(/)
SLR_PAIR_BINARY(&)
SLR_PAIR_BINARY(|)
SLR_PAIR_BINARY(<)
SLR_PAIR_BINARY(>)
SLR_PAIR_BINARY(<=)
SLR_PAIR_BINARY(>=)
SLR_PAIR_BINARY(==)
#undef SLR_PAIR_BINARY
template <class T>
inline Pair<T> operator-(const Pair<T>& a) {
    return {-a.lo, -a.hi};
}
template <class T>
inline auto operator!(const Pair<T>& a) {
    return Pair<decltype(!a.lo)>{!a.lo, !a.hi};
}
template <class T>
inline Pair<T> operator>>(const Pair<T>& a, int s) {
    return {a.lo >> s, a.hi >> s};
}
template <class T>
inline Pair<T> operator<<(const Pair<T>& a, int s) {
    return {a.lo << s, a.hi << s};
}

template <class Arch>
struct Lanes<Twin<Arch>> {
    using H = Lanes<Arch>;
    using F = Pair<typename H::F>;
    using I = Pair<typename H::I>;
    using M = Pair<typename H::M>;
    static constexpr std::size_t kHalf = H::F::size;
    static F Fma(const F& a, const F& b, const F& c) { return {H::Fma(a.lo, b.lo, c.lo), H::Fma(a.hi, b.hi, c.hi)}; }
    static F Fms(const F& a, const F& b, const F& c) { return {H::Fms(a.lo, b.lo, c.lo), H::Fms(a.hi, b.hi, c.hi)}; }
    static F Fnma(const F& a, const F& b, const F& c) {
        return {H::Fnma(a.lo, b.lo, c.lo), H::Fnma(a.hi, b.hi, c.hi)};
    }
    static F InvSqrt(const F& x) { return {H::InvSqrt(x.lo), H::InvSqrt(x.hi)}; }
    static F Gather(const float* base, const I& index) { return {H::Gather(base, index.lo), H::Gather(base, index.hi)}; }
    static F Abs(const F& x) { return {H::Abs(x.lo), H::Abs(x.hi)}; }
    static I Min(const I& a, const I& b) { return {H::Min(a.lo, b.lo), H::Min(a.hi, b.hi)}; }
    static I Max(const I& a, const I& b) { return {H::Max(a.lo, b.lo), H::Max(a.hi, b.hi)}; }
    static I Floor(const F& x) { return {H::Floor(x.lo), H::Floor(x.hi)}; }
    static M IntEq(const I& a, const I& b) { return {H::IntEq(a.lo, b.lo), H::IntEq(a.hi, b.hi)}; }
    static I AsInt(const F& x) { return {H::AsInt(x.lo), H::AsInt(x.hi)}; }
    static F AsFloat(const I& x) { return {H::AsFloat(x.lo), H::AsFloat(x.hi)}; }
    static I ToInt(const F& x) { return {H::ToInt(x.lo), H::ToInt(x.hi)}; }
    static F ToFloat(const I& x) { return {H::ToFloat(x.lo), H::ToFloat(x.hi)}; }
    static F Select(const M& m, const F& a, const F& b) { return {H::Select(m.lo, a.lo, b.lo), H::Select(m.hi, a.hi, b.hi)}; }
    static bool None(const M& m) { return H::None(m.lo | m.hi); }
    static void Store(float* p, const M& m, const F& v) {
        H::Store(p, m.lo, v.lo);
        H::Store(p + kHalf, m.hi, v.hi);
    }
    static void StoreInt(std::int32_t* p, const M& m, const I& v) {
        H::StoreInt(p, m.lo, v.lo);
        H::StoreInt(p + kHalf, m.hi, v.hi);
    }
};

template <class Arch>
struct Vec3B {
    using B = typename Lanes<Arch>::F;
    B x, y, z;
};

template <class Arch>
[[gnu::always_inline]] inline typename Lanes<Arch>::F Dot(const Vec3B<Arch>& a, const Vec3B<Arch>& b) {
    using L = Lanes<Arch>;
    return L::Fma(a.x, b.x, L::Fma(a.y, b.y, a.z * b.z));
}

template <class Arch>
[[gnu::always_inline]] inline typename Lanes<Arch>::F InvSqrt(const typename Lanes<Arch>::F& x) {
    return Lanes<Arch>::InvSqrt(x);
}

template <class Arch>
[[gnu::always_inline]] inline Vec3B<Arch> Normalize(const Vec3B<Arch>& v) {
    const auto inv = InvSqrt<Arch>(Dot(v, v));
    return {v.x * inv, v.y * inv, v.z * inv};
}

// log2(x) for positive normal x, with |error| <= 6u |log2 x| (error_budget.h step 6).
// x = 2^e m with m in [sqrt(1/2), sqrt(2)); log2 m = (2/ln 2) atanh(t), t = (m-1)/(m+1),
// |t| <= 0.172, by its series to t^9 (truncation t^10/11 < 0.03u relative).
template <class Arch>
[[gnu::always_inline]] inline typename Lanes<Arch>::F Log2Positive(const typename Lanes<Arch>::F& x) {
    using L = Lanes<Arch>;
    using B = typename L::F;
    using BI = typename L::I;
    const BI bits = L::AsInt(x);
    const BI exponent = (bits >> 23) - BI(127);
    B m = L::AsFloat((bits & BI(0x007FFFFF)) | BI(0x3F800000));  // [1, 2)
    const auto high = m > B(1.41421356f);
    m = L::Select(high, m * B(0.5f), m);
    const B e = L::ToFloat(exponent) + L::Select(high, B(1.0f), B(0.0f));
    const B t = (m - B(1.0f)) / (m + B(1.0f));  // m - 1 is exact (Sterbenz)
    const B t2 = t * t;
    constexpr float c1 = 2.8853900817779268f;  // 2/ln 2
    constexpr float c3 = c1 / 3, c5 = c1 / 5, c7 = c1 / 7, c9 = c1 / 9;
    const B p = L::Fma(t2, L::Fma(t2, L::Fma(t2, L::Fma(t2, B(c9), B(c7)), B(c5)), B(c3)), B(c1));
    return L::Fma(p, t, e);
}

// 2^y for y <= ~0 (the spec exponent's range); relative error <= 3.5u + ln 2 |y_err|; results
// below 2^-126 (y < -126) flush to 0. y = k + f, |f| <= 1/2, 2^f by Taylor to degree 7
// (truncation (ln 2 / 2)^8 / 8! < 0.09u), times 2^k built in the exponent field (exact).
template <class Arch>
[[gnu::always_inline]] inline typename Lanes<Arch>::F Exp2NonPositive(const typename Lanes<Arch>::F& y) {
    using L = Lanes<Arch>;
    using B = typename L::F;
    using BI = typename L::I;
    // Round to nearest by adding and subtracting 1.5 * 2^23 (exact for |y| < 2^22; here
    // y >= n log2(2^-126) >= -1.3e6).
    const B k = (y + B(12582912.0f)) - B(12582912.0f);
    const B f = y - k;  // exact
    constexpr float c1 = 0.69314718055994531f, c2 = 0.24022650695910071f, c3 = 0.055504108664821580f,
                    c4 = 0.0096181291076284772f, c5 = 0.0013333558146428443f, c6 = 1.5403530393381609e-4f,
                    c7 = 1.5252733804059841e-5f;  // ln(2)^j / j!
    const B p = L::Fma(
        f,
        L::Fma(f, L::Fma(f, L::Fma(f, L::Fma(f, L::Fma(f, L::Fma(f, B(c7), B(c6)), B(c5)), B(c4)), B(c3)), B(c2)),
               B(c1)),
        B(1.0f));
    const auto tiny = k < B(-126.0f);
    const B scale = L::AsFloat((L::ToInt(L::Select(tiny, B(0.0f), k)) + BI(127)) << 23);
    return L::Select(tiny, B(0.0f), p * scale);
}

// pow(x, n) for n >= 1, 0 for x <= 0 (error_budget.h step 6). An integer n (the textbook's
// exponents are) by binary exponentiation: floor(log2 n) squarings and popcount(n) - 1
// products, a few multiplies in place of ~40 operations of exp2(n log2 x); relative error
// <= (n - 1) u to first order (each product adds u to the relative errors of its factors, and
// x^n expands to n - 1 products), and results below 2^-126 within 2^-125 (gradual underflow).
// Any other n by exp2(n log2 x): 0 for x below float's normal range (x^n < 2^-126 then);
// relative error <= (5 |n log2 x| + 6) u otherwise.
template <class Arch>
[[gnu::always_inline]] inline typename Lanes<Arch>::F PowPositive(const typename Lanes<Arch>::F& x, float n) {
    using L = Lanes<Arch>;
    using B = typename L::F;
    if (const unsigned e = PowIntegerExponent(n); e != 0) {
        B result = L::Select(x > B(0.0f), x, B(0.0f));  // the lowest set bit of e is x itself
        unsigned rest = e;
        while ((rest & 1u) == 0) rest >>= 1, result = result * result;
        B square = result;
        for (rest >>= 1; rest != 0; rest >>= 1) {
            square = square * square;
            if (rest & 1u) result = result * square;
        }
        return result;
    }
    const auto normal = x >= B(1.17549435e-38f);
    const B safe = L::Select(normal, x, B(1.0f));
    return L::Select(normal, Exp2NonPositive<Arch>(B(n) * Log2Positive<Arch>(safe)), B(0.0f));
}

// The fraction of the (2 pcf + 1)^2 shadow-map taps around P that see light sample l: P in
// texel space by its face's matrix (X/W, Y/W; depth D), nearest texel, biased compare. A cube
// map picks each lane's face by the major axis of P - light (as ref::CubeFace).
template <class Arch>
[[gnu::always_inline]] inline typename Lanes<Arch>::F MapVisibility(const ShadowMaps& maps, int l,
                                                                     const Vec3B<Arch>& p) {
    using L = Lanes<Arch>;
    using B = typename L::F;
    using BI = typename L::I;
    BI face(maps.firstFace[l]);
    // The face matrix's rows times (P, 1): w, the texel coordinates and the depth.
    B w, sx, sy, depth;
    if (maps.cube[l]) {
        const B dx = p.x - B(maps.lightPosition[3 * l]), dy = p.y - B(maps.lightPosition[3 * l + 1]),
                dz = p.z - B(maps.lightPosition[3 * l + 2]);
        const B ax = L::Abs(dx), ay = L::Abs(dy), az = L::Abs(dz);
        const auto xMajor = (ax >= ay) & (ax >= az), yMajor = (!xMajor) & (ay >= az);
        const B local = L::Select(
            xMajor, L::Select(dx >= B(0.0f), B(0.0f), B(1.0f)),
            L::Select(yMajor, L::Select(dy >= B(0.0f), B(2.0f), B(3.0f)), L::Select(dz >= B(0.0f), B(4.0f), B(5.0f))));
        face = face + L::ToInt(local);
        // Each face the lanes see (usually one or two), its rows broadcast and selected into
        // its lanes: cheaper than gathering 16 entries per lane.
        B x(0.0f), y(0.0f);
        w = depth = B(0.0f);
        for (int f = 0; f < 6; ++f) {
            const auto on = local == B(float(f));
            if (L::None(on)) continue;
            const float* m = maps.faceMatrix + 16 * (maps.firstFace[l] + f);
            x = L::Select(on, L::Fma(B(m[0]), p.x, L::Fma(B(m[1]), p.y, L::Fma(B(m[2]), p.z, B(m[3])))), x);
            y = L::Select(on, L::Fma(B(m[4]), p.x, L::Fma(B(m[5]), p.y, L::Fma(B(m[6]), p.z, B(m[7])))), y);
            w = L::Select(on, L::Fma(B(m[8]), p.x, L::Fma(B(m[9]), p.y, L::Fma(B(m[10]), p.z, B(m[11])))), w);
            depth = L::Select(on, L::Fma(B(m[12]), p.x, L::Fma(B(m[13]), p.y, L::Fma(B(m[14]), p.z, B(m[15])))), depth);
        }
        sx = x / w;
        sy = y / w;
    } else {
        const float* m = maps.faceMatrix + 16 * maps.firstFace[l];
        w = L::Fma(B(m[8]), p.x, L::Fma(B(m[9]), p.y, L::Fma(B(m[10]), p.z, B(m[11]))));
        sx = L::Fma(B(m[0]), p.x, L::Fma(B(m[1]), p.y, L::Fma(B(m[2]), p.z, B(m[3])))) / w;
        sy = L::Fma(B(m[4]), p.x, L::Fma(B(m[5]), p.y, L::Fma(B(m[6]), p.z, B(m[7])))) / w;
        depth = L::Fma(B(m[12]), p.x, L::Fma(B(m[13]), p.y, L::Fma(B(m[14]), p.z, B(m[15]))));
    }
    depth = depth - B(maps.bias);
    const BI ci = L::Floor(sx), cj = L::Floor(sy);
    const BI size(maps.size), last(maps.size - 1), zero(0);
    const BI faceBase = face * BI(maps.size * maps.size);
    auto tapLit = [&](int di, int dj) __attribute__((always_inline)) {
        const BI i = L::Min(L::Max(ci + BI(di), zero), last), j = L::Min(L::Max(cj + BI(dj), zero), last);
        return depth <= L::Gather(maps.depth, faceBase + j * size + i);
    };
    // Behind the light's camera (w <= 0): not in this map, lit.
    const auto behind = !(w > B(0.0f));
    if (maps.pcf == 0) return L::Select(behind | tapLit(0, 0), B(1.0f), B(0.0f));  // one tap: 0 or 1
    B lit(0.0f);
    for (int dj = -maps.pcf; dj <= maps.pcf; ++dj)
        for (int di = -maps.pcf; di <= maps.pcf; ++di) lit = lit + L::Select(tapLit(di, dj), B(1.0f), B(0.0f));
    const float taps = float((2 * maps.pcf + 1) * (2 * maps.pcf + 1));
    return L::Select(behind, B(1.0f), lit * B(1.0f / taps));
}

// How a shading pass finds each light's visibility, fixed per instantiation so that a frame
// without shadows pays nothing for them.
enum class Visibility : int {
    kAlways,  // no shadows
    kMaps,    // shadow-map lookup per lane
    kPlanes   // precomputed visibility planes (after a depth-only pass for volumes: shade winners)
};

// The depth-only pass (stencil shadow volumes need the scene's depth before shading): z and
// the winning triangle's id, nothing else. z is screen-linear, so no perspective variants.
template <class Arch, unsigned kFaults>
void DepthSpansT(const TriangleConstants& tri, const SpanInput* spans, int numSpans, const FrameView& frame) {
    using L = Lanes<Arch>;
    using B = typename L::F;
    using BI = typename L::I;
    constexpr int kLanes = int(B::size);
    alignas(64) static constexpr float kIota[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
    const B lane = B::load_unaligned(kIota);
    const B a0(tri.a0[kSlotZ]), d1(tri.d1[kSlotZ]), d2(tri.d2[kSlotZ]);
    const BI id(std::int32_t(tri.id));
    for (int si = 0; si < numSpans; ++si) {
        const SpanInput& span = spans[si];
        const std::ptrdiff_t row = span.y * frame.stride + span.x0;
        float* const outZ = frame.z + row;
        auto* const outId = reinterpret_cast<std::int32_t*>(frame.id + row);
        const int count = span.x1 - span.x0;
        const B spanB1(span.b1), spanB2(span.b2), spanDb1(span.db1), spanDb2(span.db2), end = B(float(count));
        for (int k = 0; k < count; k += kLanes) {
            const B t = B(float(k)) + lane;
            const B z = L::Fma(L::Fma(t, spanDb1, spanB1), d1, L::Fma(L::Fma(t, spanDb2, spanB2), d2, a0));
            const B stored = B::load_unaligned(outZ + k);
            const auto pass = (t < end) & ((kFaults & kFaultDepthTie) ? z <= stored : z < stored);
            if (L::None(pass)) continue;
            L::Store(outZ + k, pass, z);
            L::StoreInt(outId + k, pass, id);
        }
    }
}

// Which shadings run twin batches on a target (measured: benchmarks/span_bench.cpp).
template <class Arch>
constexpr bool TwinBatches(KernelShading shading) {
    if constexpr (Lanes<Arch>::F::size == 1) return false;  // the scalar build stays plain
    return shading != KernelShading::kGouraud;
}

template <class Arch, KernelShading kShading, bool kPerspectiveInterpolation, bool kPerspectiveCamera, bool kBlinn,
          Visibility kVisibility, unsigned kFaults>
void ShadeSpansT(const KernelParams& params, const TriangleConstants& tri, const SpanInput* spans, int numSpans,
                 const FrameView& frame) {
    using Batch = typename Lanes<Arch>::F;  // a single batch (the lambda below has its own B)
    constexpr int kBatchLanes = int(Batch::size);
    alignas(64) static constexpr float kIota[32] = {0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10,
                                                    11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21,
                                                    22, 23, 24, 25, 26, 27, 28, 29, 30, 31};
    static_assert(kBatchLanes <= 16 && kBatchLanes <= kRowPadding);
    // Twin batches (two per step) where a batch's chain is long and the registers allow; a
    // span's last batch or two go single unless both halves have live lanes, so short spans
    // do no extra work. The halves read and write at most kLanes past the span (as one batch).
    constexpr bool kTwin = TwinBatches<Arch>(kShading);

    const MaterialConstants& m = params.materials[tri.material];
    const LightTable& lights = params.lights;
    // A local copy: the frame stores cannot alias it, so its fields stay in registers.
    [[maybe_unused]] const ShadowMaps maps = params.maps;
    // Projected shadows fall on receivers only; volume planes apply to every triangle.
    [[maybe_unused]] const bool planesApply = tri.receiver || !params.receiversOnly;
    // Volumes shade after a depth-only pass: where this triangle won, without a second z-test.
    [[maybe_unused]] const bool winnersOnly = params.pass == KernelPass::kShadeWinners;

    // The slots this shading reads, kept in registers across the triangle's spans (the stores
    // through float pointers below could alias them in memory, so the compiler would reload
    // them every batch otherwise).
    constexpr int kFirstVarying = FirstVaryingSlot(kShading), kLastVarying = EndVaryingSlot(kShading);
    // Phong's many other live values leave no registers for this: it broadcasts from memory
    // (measured faster).
    constexpr bool kHold = kShading == KernelShading::kGouraud;
    Batch a0[kNumSlots], d1[kNumSlots], d2[kNumSlots];
    auto hold = [&](int s) { a0[s] = Batch(tri.a0[s]), d1[s] = Batch(tri.d1[s]), d2[s] = Batch(tri.d2[s]); };
    if constexpr (kHold) {
        hold(kSlotZ);
        if constexpr (kPerspectiveInterpolation) hold(kSlotQ);
#pragma GCC unroll 16
        for (int s = kFirstVarying; s < kLastVarying; ++s) hold(s);
    }

    for (int si = 0; si < numSpans; ++si) {
        const SpanInput& span = spans[si];
        const std::ptrdiff_t row = span.y * frame.stride + span.x0;
        float* const outR = frame.r + row;
        float* const outG = frame.g + row;
        float* const outB = frame.b + row;
        float* const outZ = frame.z + row;
        std::uint32_t* const outId = frame.id + row;
        const int count = span.x1 - span.x0 + ((kFaults & kFaultSpanEnd) ? 1 : 0);
        // Locals, which the frame stores cannot alias (span's fields could be reloaded).
        const float b1Start = span.b1, b2Start = span.b2, b1Step = span.db1, b2Step = span.db2;

        // One step of kLanes (Arch) or 2 kLanes (Twin<Arch>) samples from k.
        auto batch = [&](auto laneTag, int k) __attribute__((always_inline)) {
            using A = decltype(laneTag);  // Arch or Twin<Arch>
            using L = Lanes<A>;
            using B = typename L::F;
            using BI = typename L::I;
            constexpr int kLanes = int(B::size);
            const B lane = B::load_unaligned(kIota);
            const B spanB1(b1Start), spanB2(b2Start), spanDb1(b1Step), spanDb2(b2Step);
            const B end = B(float(count));
            const B t = B(float(k)) + lane;
            auto inSpan = t < end;
            if constexpr ((kFaults & kFaultLaneMask) != 0) inSpan = inSpan & (lane < B(float(kLanes - 1)));
            // Barycentrics of vertices 1 and 2, then every slot as a0 + b1 d1 + b2 d2.
            const B b1 = L::Fma(t, spanDb1, spanB1);
            const B b2 = L::Fma(t, spanDb2, spanB2);
            auto slot = [&](int s) {
                if constexpr (kHold)
                    return L::Fma(b1, B(d1[s]), L::Fma(b2, B(d2[s]), B(a0[s])));
                else
                    return L::Fma(b1, B(tri.d1[s]), L::Fma(b2, B(tri.d2[s]), B(tri.a0[s])));
            };

            const B z = slot(kSlotZ);
            auto pass = inSpan;
            if (kVisibility == Visibility::kPlanes && winnersOnly) {  // the depth-only pass decided
                const BI winner = BI::load_unaligned(reinterpret_cast<const std::int32_t*>(outId + k));
                pass = pass & L::IntEq(winner, BI(std::int32_t(tri.id)));
            } else if constexpr ((kFaults & kFaultDepthTie) != 0) {
                pass = pass & (z <= B::load_unaligned(outZ + k));
            } else {
                pass = pass & (z < B::load_unaligned(outZ + k));
            }
            if (L::None(pass)) return;

            B w(1.0f);
            if constexpr (kPerspectiveInterpolation) w = B(1.0f) / slot(kSlotQ);
            auto varying = [&](int s) {
                if constexpr (kPerspectiveInterpolation)
                    return slot(s) * w;
                else
                    return slot(s);
            };

            B r, g, b;
            if constexpr (kShading == KernelShading::kGouraud) {
                r = varying(kSlotColour);
                g = varying(kSlotColour + 1);
                b = varying(kSlotColour + 2);
            } else {
                const Vec3B<A> p{varying(kSlotPosition), varying(kSlotPosition + 1), varying(kSlotPosition + 2)};
                const Vec3B<A> face{B(tri.faceNormal[0]), B(tri.faceNormal[1]), B(tri.faceNormal[2])};
                Vec3B<A> n = face;
                if constexpr (kShading == KernelShading::kPhong) {
                    const Vec3B<A> ni{varying(kSlotNormal), varying(kSlotNormal + 1), varying(kSlotNormal + 2)};
                    const B len2 = Dot(ni, ni);
                    const auto degenerate = len2 == B(0.0f);  // opposite vertex normals: use the face
                    B inv = InvSqrt<A>(L::Select(degenerate, B(1.0f), len2));
                    if constexpr ((kFaults & kFaultNoRenormalize) != 0) inv = B(1.0f);
                    n = {L::Select(degenerate, face.x, ni.x * inv), L::Select(degenerate, face.y, ni.y * inv),
                         L::Select(degenerate, face.z, ni.z * inv)};
                }
                Vec3B<A> v;
                if constexpr (kPerspectiveCamera) {
                    v = Normalize<A>({B(params.eye[0]) - p.x, B(params.eye[1]) - p.y, B(params.eye[2]) - p.z});
                } else {
                    v = {B(params.viewVector[0]), B(params.viewVector[1]), B(params.viewVector[2])};
                }
                B nDotV = Dot(n, v);
                if (params.twoSided) {  // light the side facing the viewer
                    const auto away = nDotV < B(0.0f);
                    n = {L::Select(away, -n.x, n.x), L::Select(away, -n.y, n.y), L::Select(away, -n.z, n.z)};
                    nDotV = L::Select(away, -nDotV, nDotV);
                }
                r = B(m.ambient[0]);
                g = B(m.ambient[1]);
                b = B(m.ambient[2]);
                const int numLights = lights.numDirectional + lights.numPoint;
                for (int l = 0; l < numLights; ++l) {
                    Vec3B<A> toLight;
                    B attenuation(1.0f);
                    if (l < lights.numDirectional) {
                        toLight = {B(lights.x[l]), B(lights.y[l]), B(lights.z[l])};
                    } else {
                        const Vec3B<A> d{B(lights.x[l]) - p.x, B(lights.y[l]) - p.y, B(lights.z[l]) - p.z};
                        const B r2 = Dot(d, d);
                        const B invR = InvSqrt<A>(r2);
                        toLight = {d.x * invR, d.y * invR, d.z * invR};
                        if (lights.attenuation[l] > 0 && (kFaults & kFaultDropAttenuation) == 0)
                            attenuation = B(1.0f) / (r2 * invR + B(lights.attenuation[l]));
                    }
                    const B nDotL = Dot(n, toLight);
                    const auto lit = nDotL > B(0.0f);
                    if (L::None(lit & pass)) continue;
                    B base;
                    if constexpr (kBlinn) {
                        const Vec3B<A> h{toLight.x + v.x, toLight.y + v.y, toLight.z + v.z};
                        const B h2 = Dot(h, h);
                        base = L::Select(h2 > B(0.0f), Dot(n, h) * InvSqrt<A>(h2), B(0.0f));
                    } else {
                        // R.V with R = 2N(N.L) - L.
                        base = L::Fms(B(2.0f) * nDotL, nDotV, Dot(toLight, v));
                    }
                    const B spec = PowPositive<A>(base, m.n);
                    // Shadows scale the light's diffuse and specular terms by its visibility.
                    if constexpr (kVisibility == Visibility::kMaps) {
                        attenuation = attenuation * MapVisibility<A>(maps, l, p);
                    } else if constexpr (kVisibility != Visibility::kAlways) {
                        if (planesApply) attenuation = attenuation * B::load_unaligned(params.visibility[l] + row + k);
                    }
                    // Select rather than scale by 0: a light on the surface (r = 0) gives NaN
                    // lanes.
                    r = L::Select(
                        lit, L::Fma(attenuation * B(lights.r[l]), L::Fma(B(m.kd[0]), nDotL, B(m.ks[0]) * spec), r), r);
                    g = L::Select(
                        lit, L::Fma(attenuation * B(lights.g[l]), L::Fma(B(m.kd[1]), nDotL, B(m.ks[1]) * spec), g), g);
                    b = L::Select(
                        lit, L::Fma(attenuation * B(lights.b[l]), L::Fma(B(m.kd[2]), nDotL, B(m.ks[2]) * spec), b), b);
                }
            }

            L::Store(outR + k, pass, r);
            L::Store(outG + k, pass, g);
            L::Store(outB + k, pass, b);
            if (!(kVisibility == Visibility::kPlanes && winnersOnly)) {
                L::Store(outZ + k, pass, z);
                L::StoreInt(reinterpret_cast<std::int32_t*>(outId + k), pass, BI(std::int32_t(tri.id)));
            }
        };
        int k = 0;
        if constexpr (kTwin)
            for (; k + kBatchLanes < count; k += 2 * kBatchLanes) batch(Twin<Arch>{}, k);
        for (; k < count; k += kBatchLanes) batch(Arch{}, k);
    }
}

template <class Arch, KernelShading kShading, bool kPerspectiveInterpolation, bool kPerspectiveCamera,
          Visibility kVisibility, unsigned kFaults>
void SelectSpecular(const KernelParams& p, const TriangleConstants& t, const SpanInput* s, int n, const FrameView& f) {
    if (kShading == KernelShading::kGouraud || !p.blinn)
        ShadeSpansT<Arch, kShading, kPerspectiveInterpolation, kPerspectiveCamera, false, kVisibility, kFaults>(p, t, s,
                                                                                                                n, f);
    else
        ShadeSpansT<Arch, kShading, kPerspectiveInterpolation, kPerspectiveCamera, true, kVisibility, kFaults>(p, t, s,
                                                                                                               n, f);
}

template <class Arch, KernelShading kShading, Visibility kVisibility, unsigned kFaults>
void SelectInterpolation(const KernelParams& p, const TriangleConstants& t, const SpanInput* s, int n,
                         const FrameView& f) {
    if (p.perspectiveCamera) {
        if (p.perspectiveInterpolation)
            SelectSpecular<Arch, kShading, true, true, kVisibility, kFaults>(p, t, s, n, f);
        else
            SelectSpecular<Arch, kShading, false, true, kVisibility, kFaults>(p, t, s, n, f);
    } else {  // q = 1 everywhere: perspective interpolation is screen interpolation
        SelectSpecular<Arch, kShading, false, false, kVisibility, kFaults>(p, t, s, n, f);
    }
}

template <class Arch, KernelShading kShading, unsigned kFaults>
void SelectVisibility(const KernelParams& p, const TriangleConstants& t, const SpanInput* s, int n,
                      const FrameView& f) {
    switch (p.shadows) {
        case KernelShadows::kNone:
            SelectInterpolation<Arch, kShading, Visibility::kAlways, kFaults>(p, t, s, n, f);
            break;
        case KernelShadows::kMaps:
            SelectInterpolation<Arch, kShading, Visibility::kMaps, kFaults>(p, t, s, n, f);
            break;
        case KernelShadows::kPlanes:
            SelectInterpolation<Arch, kShading, Visibility::kPlanes, kFaults>(p, t, s, n, f);
            break;
    }
}

template <class Arch, unsigned kFaults>
void Shade(const KernelParams& params, const TriangleConstants& tri, const SpanInput* spans, int numSpans,
           const FrameView& frame) {
    if (params.pass == KernelPass::kDepthOnly) return DepthSpansT<Arch, kFaults>(tri, spans, numSpans, frame);
    switch (params.shading) {
        case KernelShading::kFlat:
            SelectVisibility<Arch, KernelShading::kFlat, kFaults>(params, tri, spans, numSpans, frame);
            break;
        case KernelShading::kGouraud:  // Gouraud has no shadows (the loader rejects them:
                                       // DESIGN.md)
            SelectInterpolation<Arch, KernelShading::kGouraud, Visibility::kAlways, kFaults>(params, tri, spans,
                                                                                             numSpans, frame);
            break;
        case KernelShading::kPhong:
            SelectVisibility<Arch, KernelShading::kPhong, kFaults>(params, tri, spans, numSpans, frame);
            break;
    }
}

}  // namespace detail

template <class Arch>
void PowKernel::operator()(Arch, const float* x, float n, float* out, int count) const {
    using B = typename detail::Lanes<Arch>::F;
    constexpr int kLanes = int(B::size);
    for (int i = 0; i + kLanes <= count; i += kLanes)
        detail::PowPositive<Arch>(B::load_unaligned(x + i), n).store_unaligned(out + i);
}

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
    const BI bg8(std::int32_t(in.background8));
    auto to8 = [](const B& v) {  // clamp (NaN to 0), scale, round half up (v >= 0: truncation)
        const B clamped = L::Select(v > B(1.0f), B(1.0f), L::Select(v > B(0.0f), v, B(0.0f)));
        return L::ToInt(clamped * B(255.0f) + B(0.5f));  // two roundings on every target
    };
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

template <class Arch>
void SpanKernel::operator()(Arch, const KernelParams& params, const TriangleConstants& tri, const SpanInput* spans,
                            int numSpans, const FrameView& frame) const {
    detail::Shade<Arch, kFaultNone>(params, tri, spans, numSpans, frame);
}

template <unsigned kFaults>
template <class Arch>
void FaultySpanKernel<kFaults>::operator()(Arch, const KernelParams& params, const TriangleConstants& tri,
                                           const SpanInput* spans, int numSpans, const FrameView& frame) const {
    detail::Shade<Arch, kFaults>(params, tri, spans, numSpans, frame);
}

}  // namespace slr::simd
