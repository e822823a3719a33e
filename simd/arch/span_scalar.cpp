// SPDX-License-Identifier: MIT
// The span kernel built with one float lane and plain scalar arithmetic (no vectorisation:
// -fno-tree-vectorize), from the same body as the SIMD targets.
#include <cmath>

#include "simd/span_kernel_impl.h"

namespace slr::simd {
namespace {

// One lane with the part of xsimd::batch's interface the kernel uses. Internal linkage: none of
// this can be merged with another target's code.
struct Mask {
    bool v;
    friend Mask operator&(Mask a, Mask b) { return {a.v && b.v}; }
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
};
struct Int {
    static constexpr std::size_t size = 1;
    std::int32_t v;
    Int() = default;
    Int(std::int32_t x) : v(x) {}
    static Int load_unaligned(const std::int32_t* p) { return {*p}; }
    void store_unaligned(std::int32_t* p) const { *p = v; }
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
    static F Sqrt(F a) { return {std::sqrt(a.v)}; }
    static F Exp2(F a) { return {std::exp2(a.v)}; }
    static F Log2(F a) { return {std::log2(a.v)}; }
    static F Select(M m, F a, F b) { return m.v ? a : b; }
    static I SelectInt(M m, I a, I b) { return m.v ? a : b; }
    static bool None(M m) { return !m.v; }
};
}  // namespace detail

SLR_DECLARE_SPAN_KERNEL(, ScalarArch)

}  // namespace slr::simd
