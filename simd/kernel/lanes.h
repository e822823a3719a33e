// SPDX-License-Identifier: MIT
// The lane types and operations of a target, and twin batches.
// Part of the span kernel body (simd/span_kernel_impl.h): templates on Arch only, included
// only from simd/arch/*.cpp (docs/design.md section 6, "one target per object").
#pragma once

#include <cstdint>
#include <type_traits>

#include "simd/span_kernel.h"

namespace slr::simd::detail {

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
    // xsimd 8.1's neon64 float division is ARMv7's (a reciprocal estimate and Newton steps,
    // 2.85u) and its fnma is a separate multiply and subtract, where AArch64 has a correctly
    // rounded fdiv and a fused fmls: neon64 calls those, so that its arithmetic is what the
    // error budget assumes of every target (docs/design.md section 6).
    static constexpr bool kNeon64 = std::is_base_of<xsimd::neon64, Arch>::value;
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
        else if constexpr (kNeon64)
            return F(vfmsq_f32(c, a, b));
        else
            return xsimd::fnma(a, b, c);
    }
    // a / b, correctly rounded.
    static F Div(const F& a, const F& b) {
        if constexpr (kNeon64)
            return F(vdivq_f32(a, b));
        else
            return a / b;
    }
    // 1/sqrt(x): the hardware estimate (rsqrt14 on AVX-512: 2^-14; rsqrtps elsewhere:
    // 1.5 * 2^-12) and one Newton step y (3/2 - x y^2 / 2), which squares the relative error
    // (to < 0.1u resp. 3.4u) and adds 4 roundings: <= 5u resp. 9u (error_budget.h step 4).
    // NEON's frsqrte is good to about 2^-8 only: one frsqrts step (e (3 - x e^2) / 2, fused)
    // first takes it to 1.5 (2^-8)^2 + 3u < 2^-15, and the Newton step then to < 0.01u + 4
    // roundings: <= 5u.
    static F InvSqrt(const F& x) {
        F y;
        if constexpr (kAvx512) {
            y = F(_mm512_rsqrt14_ps(x));
        } else if constexpr (kNeon64) {
            const F e = F(vrsqrteq_f32(x));
            y = e * F(vrsqrtsq_f32(x * e, e));
        } else {
            y = xsimd::rsqrt(x);
        }
        const F h = F(0.5f) * x * y;
        return y * Fnma(h, y, F(1.5f));
    }
    // xsimd 8.1 emulates the float gather lane by lane (an insert per lane) on AVX2 and
    // AVX-512 alike; the instruction is native on both.
    static constexpr bool kAvx2 = std::is_base_of<xsimd::avx2, Arch>::value && !kAvx512;
    // The lanes of `live` at least (the others' values are unspecified): AVX-512's gather skips
    // the others, whose texels would be fetched for nothing. (AVX2's masked form takes its mask
    // as a vector: more instructions per pixel than the fetches it saves.)
    static F Gather(const float* base, const I& index, [[maybe_unused]] const M& live) {
        if constexpr (kAvx512)
            return F(_mm512_mask_i32gather_ps(F(0.0f), live, index, base, 4));
        else if constexpr (kAvx2)
            return F(_mm256_i32gather_ps(base, index, 4));
        else
            return F::gather(base, index);
    }
    static F Abs(const F& x) { return xsimd::abs(x); }
    static I Min(const I& a, const I& b) { return xsimd::min(a, b); }
    static I Max(const I& a, const I& b) { return xsimd::max(a, b); }
    static I Floor(const F& x) {
        if constexpr (kNeon64)
            return ToInt(F(vrndmq_f32(x)));
        else
            return xsimd::to_int(xsimd::floor(x));
    }
    static M IntEq(const I& a, const I& b) { return xsimd::bool_cast(a == b); }
    static I AsInt(const F& x) { return xsimd::bitwise_cast<I>(x); }
    static F AsFloat(const I& x) { return xsimd::bitwise_cast<F>(x); }
    // Truncation. x86's cvttps2dq gives INT_MIN for NaN and out-of-range lanes; NEON's fcvtzs
    // saturates and gives 0 for NaN, so neon64 makes those lanes INT_MIN too (a shadow-map
    // lookup with a tiny w reaches them).
    static I ToInt(const F& x) {
        if constexpr (kNeon64) {
            const M inRange = (x >= F(-2147483648.0f)) & (x < F(2147483648.0f));
            return xsimd::select(xsimd::bool_cast(inRange), I(vcvtq_s32_f32(x)), I(INT32_MIN));
        } else {
            return xsimd::to_int(x);
        }
    }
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
    // AVX-512 only (PackShortSpans, shade.h): the lanes of `bits` loaded from p, the others
    // kept from v; v's lanes of m and `bits` stored to p. Masked lanes are neither read nor
    // written (nor fault).
#if defined(__AVX512F__)
    static F LoadLanes(const F& v, std::uint32_t bits, const float* p) {
        static_assert(kAvx512);
        return F(_mm512_mask_loadu_ps(v, static_cast<__mmask16>(bits), p));
    }
    static I LoadIntLanes(const I& v, std::uint32_t bits, const std::uint32_t* p) {
        static_assert(kAvx512);
        return I(_mm512_mask_loadu_epi32(v, static_cast<__mmask16>(bits), p));
    }
    static void StoreLanes(float* p, const M& m, std::uint32_t bits, const F& v) {
        static_assert(kAvx512);
        _mm512_mask_storeu_ps(p, static_cast<__mmask16>(m) & static_cast<__mmask16>(bits), v);
    }
    static void StoreIntLanes(std::uint32_t* p, const M& m, std::uint32_t bits, const I& v) {
        static_assert(kAvx512);
        _mm512_mask_storeu_epi32(p, static_cast<__mmask16>(m) & static_cast<__mmask16>(bits), v);
    }
#endif
    // A non-temporal store to a batch-aligned address (xsimd 8.1 has none; AArch64's STNP has
    // no intrinsic, so neon64 stores plainly and needs no fence).
    static void Stream(float* p, const F& v) {
#if defined(__aarch64__)
        v.store_aligned(p);
#else
        if constexpr (kAvx512)
            _mm512_stream_ps(p, v);
        else if constexpr (std::is_base_of<xsimd::avx, Arch>::value)
            _mm256_stream_ps(p, v);
        else
            _mm_stream_ps(p, v);
#endif
    }
    static void StreamFence() {
#if !defined(__aarch64__)
        _mm_sfence();
#endif
    }
};

// The lane numbers 0, 1, 2, ... as floats, for a batch of up to 32 lanes (a twin AVX-512 one)
// to load. A member of a template on Arch, so that each target's object has its own copy.
template <class Arch>
struct LaneNumbers {
    alignas(64) static constexpr float kValues[32] = {0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15,
                                                      16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31};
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

#define SLR_PAIR_BINARY(OP)                                              \
    template <class T>                                                   \
    inline auto operator OP(const Pair<T>& a, const Pair<T>& b) {        \
        return Pair<decltype(a.lo OP b.lo)>{a.lo OP b.lo, a.hi OP b.hi}; \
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
    static F Fnma(const F& a, const F& b, const F& c) { return {H::Fnma(a.lo, b.lo, c.lo), H::Fnma(a.hi, b.hi, c.hi)}; }
    static F InvSqrt(const F& x) { return {H::InvSqrt(x.lo), H::InvSqrt(x.hi)}; }
    static F Div(const F& a, const F& b) { return {H::Div(a.lo, b.lo), H::Div(a.hi, b.hi)}; }
    static F Gather(const float* base, const I& index, const M& live) {
        return {H::Gather(base, index.lo, live.lo), H::Gather(base, index.hi, live.hi)};
    }
    static F Abs(const F& x) { return {H::Abs(x.lo), H::Abs(x.hi)}; }
    static I Min(const I& a, const I& b) { return {H::Min(a.lo, b.lo), H::Min(a.hi, b.hi)}; }
    static I Max(const I& a, const I& b) { return {H::Max(a.lo, b.lo), H::Max(a.hi, b.hi)}; }
    static I Floor(const F& x) { return {H::Floor(x.lo), H::Floor(x.hi)}; }
    static M IntEq(const I& a, const I& b) { return {H::IntEq(a.lo, b.lo), H::IntEq(a.hi, b.hi)}; }
    static I AsInt(const F& x) { return {H::AsInt(x.lo), H::AsInt(x.hi)}; }
    static F AsFloat(const I& x) { return {H::AsFloat(x.lo), H::AsFloat(x.hi)}; }
    static I ToInt(const F& x) { return {H::ToInt(x.lo), H::ToInt(x.hi)}; }
    static F ToFloat(const I& x) { return {H::ToFloat(x.lo), H::ToFloat(x.hi)}; }
    static F Select(const M& m, const F& a, const F& b) {
        return {H::Select(m.lo, a.lo, b.lo), H::Select(m.hi, a.hi, b.hi)};
    }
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

}  // namespace slr::simd::detail
