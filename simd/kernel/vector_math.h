// SPDX-License-Identifier: MIT
// Vectors of batches, the reciprocal square root, log2, exp2 and pow on batches.
// Part of the span kernel body (simd/span_kernel_impl.h): templates on Arch only, included
// only from simd/arch/*.cpp (docs/design.md section 6, "one target per object").
#pragma once

#include <cstdint>

#include "simd/kernel/lanes.h"

namespace slr::simd::detail {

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
    const B t = L::Div(m - B(1.0f), m + B(1.0f));  // m - 1 is exact (Sterbenz)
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

}  // namespace slr::simd::detail
