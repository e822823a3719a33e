// SPDX-License-Identifier: MIT
// The span kernel built with one float lane and plain scalar arithmetic (no vectorisation:
// -fno-tree-vectorize), from the same body as the SIMD targets.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "simd/span_kernel_impl.h"

namespace slr::simd {
namespace {

// One lane with the part of xsimd::batch's interface the kernel uses. Internal linkage: none of
// this can be merged with another target's code.
struct Mask {
    bool v;
    friend Mask operator&(Mask a, Mask b) { return {a.v && b.v}; }
    friend Mask operator|(Mask a, Mask b) { return {a.v || b.v}; }
    friend Mask operator!(Mask a) { return {!a.v}; }
};

struct Float {
    static constexpr std::size_t size = 1;
    float v;
    Float() = default;
    Float(float x) : v(x) {}  // broadcast, as xsimd::batch(float)
    static Float load_unaligned(const float* p) { return {*p}; }
    void store_unaligned(float* p) const { *p = v; }
    friend Float operator+(Float a, Float b) { return {a.v + b.v}; }
    friend Float operator-(Float a, Float b) { return {a.v - b.v}; }
    friend Float operator*(Float a, Float b) { return {a.v * b.v}; }
    friend Float operator/(Float a, Float b) { return {a.v / b.v}; }
    friend Float operator-(Float a) { return {-a.v}; }
    friend Mask operator<(Float a, Float b) { return {a.v < b.v}; }
    friend Mask operator>(Float a, Float b) { return {a.v > b.v}; }
    friend Mask operator==(Float a, Float b) { return {a.v == b.v}; }
    friend Mask operator>=(Float a, Float b) { return {a.v >= b.v}; }
    friend Mask operator<=(Float a, Float b) { return {a.v <= b.v}; }
};
struct Int {
    static constexpr std::size_t size = 1;
    std::int32_t v;
    Int() = default;
    Int(std::int32_t x) : v(x) {}
    static Int load_unaligned(const std::int32_t* p) { return {*p}; }
    void store_unaligned(std::int32_t* p) const { *p = v; }
    friend Int operator+(Int a, Int b) { return {a.v + b.v}; }
    friend Int operator-(Int a, Int b) { return {a.v - b.v}; }
    friend Int operator&(Int a, Int b) { return {a.v & b.v}; }
    friend Int operator|(Int a, Int b) { return {a.v | b.v}; }
    friend Int operator>>(Int a, int s) { return {a.v >> s}; }
    friend Int operator*(Int a, Int b) { return {a.v * b.v}; }
    friend Int operator<<(Int a, int s) { return {std::int32_t(std::uint32_t(a.v) << s)}; }
    friend Mask operator==(Int a, Int b) { return {a.v == b.v}; }
};

struct Double {
    static constexpr std::size_t size = 1;
    double v;
    Double() = default;
    Double(double x) : v(x) {}
    static Double load_unaligned(const double* p) { return {*p}; }
    void store_unaligned(double* p) const { *p = v; }
    friend Double operator+(Double a, Double b) { return {a.v + b.v}; }
    friend Double operator-(Double a, Double b) { return {a.v - b.v}; }
    friend Double operator*(Double a, Double b) { return {a.v * b.v}; }
    friend Double operator/(Double a, Double b) { return {a.v / b.v}; }
    friend Mask operator>=(Double a, Double b) { return {a.v >= b.v}; }
    friend Mask operator<=(Double a, Double b) { return {a.v <= b.v}; }
};

}  // namespace

namespace detail {
template <>
struct Lanes<ScalarArch> {
    using F = Float;
    using I = Int;
    using M = Mask;
    // a*b + c with two roundings, as xsimd::fma on sse2 (the error budget covers both).
    static F Fma(F a, F b, F c) { return {a.v * b.v + c.v}; }
    static F Fms(F a, F b, F c) { return {a.v * b.v - c.v}; }
    static F Fnma(F a, F b, F c) { return {c.v - a.v * b.v}; }
    static F InvSqrt(F a) { return {1.0f / std::sqrt(a.v)}; }
    static F Div(F a, F b) { return {a.v / b.v}; }
    static I AsInt(F a) {
        std::int32_t i;
        std::memcpy(&i, &a.v, sizeof i);
        return {i};
    }
    static F AsFloat(I a) {
        float f;
        std::memcpy(&f, &a.v, sizeof f);
        return {f};
    }
    // Truncation with x86's answer for NaN and out-of-range values (INT_MIN), on any processor
    // (a plain cast is undefined there, and AArch64's fcvtzs saturates).
    static I ToInt(F a) { return {a.v >= -2147483648.0f && a.v < 2147483648.0f ? std::int32_t(a.v) : INT32_MIN}; }
    static F ToFloat(I a) { return {float(a.v)}; }
    static F Select(M m, F a, F b) { return m.v ? a : b; }
    static F Gather(const float* base, I index, M) { return {base[index.v]}; }  // (every lane)
    static F Abs(F x) { return {std::fabs(x.v)}; }
    static I Min(I a, I b) { return {std::min(a.v, b.v)}; }
    static I Max(I a, I b) { return {std::max(a.v, b.v)}; }
    static I Floor(F x) { return ToInt({std::floor(x.v)}); }
    static M IntEq(I a, I b) { return {a.v == b.v}; }
    static bool None(M m) { return !m.v; }
    static void Store(float* p, M m, F v) {
        if (m.v) *p = v.v;
    }
    static void StoreInt(std::int32_t* p, M m, I v) {
        if (m.v) *p = v.v;
    }
    static void Stream(float* p, F v) { *p = v.v; }
    static void StreamFence() {}
};
template <>
struct DoubleLanes<ScalarArch> {
    using D = Double;
    // (Only a vertex inside the guard band is used; any other gets 0, not an undefined cast.)
    static void StoreRounded(std::int64_t* out, D v) {
        *out = std::fabs(v.v) < 0x1p51 ? static_cast<std::int64_t>(std::nearbyint(v.v)) : 0;
    }
    static D Floor(D v) { return {std::floor(v.v)}; }
    static D Min(D a, D b) { return {std::min(a.v, b.v)}; }
    static D Max(D a, D b) { return {std::max(a.v, b.v)}; }
    static D Abs(D v) { return {std::fabs(v.v)}; }
    static D Select(Mask m, D a, D b) { return m.v ? a : b; }
};
}  // namespace detail

template struct TargetKernels<ScalarArch>;

}  // namespace slr::simd
