// SPDX-License-Identifier: MIT
// The kernel's elementary operations (simd/kernel/lanes.h) do on every target what the error
// budget assumes: correctly rounded division, 1/sqrt within step 4's 9u, and floor and
// truncation with x86's answers (INT_MIN) for NaN and out-of-range lanes. A target whose
// library does otherwise (xsimd 8.1 on neon64: division by a reciprocal estimate, a saturating
// conversion) fails here even where the fuzzer's frames cannot tell.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "tests/simd/target_param.h"

namespace slr::test {
namespace {

class KernelArithmetic : public TargetTest {
protected:
    struct Results {
        std::vector<float> quotient, invSqrt;
        std::vector<std::int32_t> floored, truncated;
    };
    static Results Run(simd::Target target, std::vector<float> a, std::vector<float> b) {
        while (a.size() % 16) a.push_back(1.0f), b.push_back(1.0f);
        Results r{std::vector<float>(a.size()), std::vector<float>(a.size()), std::vector<std::int32_t>(a.size()),
                  std::vector<std::int32_t>(a.size())};
        simd::GetArithmeticProbeFunction(target)(a.data(), b.data(), r.quotient.data(), r.invSqrt.data(),
                                                 r.floored.data(), r.truncated.data(), int(a.size()));
        return r;
    }
};

// Quotients against the correctly rounded float of the exact (double) quotient: a float
// quotient rounded once is exactly that float, so any other answer is a fault, however small.
TEST_P(KernelArithmetic, DivisionIsCorrectlyRounded) {
    std::vector<float> a, b;
    std::uint32_t state = 12345;
    auto next = [&] { return state = state * 1664525u + 1013904223u; };
    for (int i = 0; i < 20000; ++i) {
        // Mantissas across [1, 2), exponents across +-20, both signs.
        const float m1 = 1.0f + float(next() >> 9) * 0x1p-23f, m2 = 1.0f + float(next() >> 9) * 0x1p-23f;
        a.push_back(std::ldexp(m1, int(next() % 41) - 20) * (next() & 1 ? 1.0f : -1.0f));
        b.push_back(std::ldexp(m2, int(next() % 41) - 20));
    }
    const Results r = Run(GetParam(), a, b);
    int wrong = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        // double has 2p + 2 bits of float's p: its quotient rounded again to float is the
        // correctly rounded float quotient.
        const float expected = float(double(a[i]) / double(b[i]));
        if (r.quotient[i] != expected && ++wrong <= 5)
            ADD_FAILURE() << a[i] << " / " << b[i] << " = " << r.quotient[i] << ", correctly rounded " << expected;
    }
    EXPECT_EQ(wrong, 0);
}

// Step 4: 1/sqrt(x) within 9u (relative) over the normal range.
TEST_P(KernelArithmetic, InverseSquareRootWithinItsBound) {
    std::vector<float> a;
    for (int i = 0; i < 20000; ++i) a.push_back(std::exp2(-60.0f + 120.0f * float(i) / 20000.0f));
    const Results r = Run(GetParam(), a, std::vector<float>(a.size(), 1.0f));
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double exact = 1.0 / std::sqrt(double(a[i]));
        worst = std::max(worst, std::abs(double(r.invSqrt[i]) - exact) / exact);
    }
    EXPECT_LE(worst, 9 * 0x1p-24) << "worst relative error " << worst / 0x1p-24 << "u";
    RecordProperty("worst_u", std::to_string(worst / 0x1p-24));
}

TEST_P(KernelArithmetic, FloorAndTruncationAgreeWithX86AtTheEdges) {
    constexpr std::int32_t kMin = std::numeric_limits<std::int32_t>::min();
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const std::vector<float> a = {2.5f, -2.5f, -0.5f, 0.0f, 1e9f, -2147483648.0f, 2147483648.0f, -3e9f,
                                  3e9f, nan,   inf,   -inf, 7.0f, -7.0f,          0.999999f,     -1e-30f};
    const std::vector<std::int32_t> floor = {2,    -3,   -1,   0,    1000000000, kMin, kMin, kMin,
                                             kMin, kMin, kMin, kMin, 7,          -7,   0,    -1};
    const std::vector<std::int32_t> trunc = {2,    -2,   0,    0,    1000000000, kMin, kMin, kMin,
                                             kMin, kMin, kMin, kMin, 7,          -7,   0,    0};
    const Results r = Run(GetParam(), a, std::vector<float>(a.size(), 1.0f));
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(r.floored[i], floor[i]) << "floor(" << a[i] << ")";
        EXPECT_EQ(r.truncated[i], trunc[i]) << "trunc(" << a[i] << ")";
    }
}

SLR_INSTANTIATE_FOR_ALL_TARGETS(KernelArithmetic);

}  // namespace
}  // namespace slr::test
