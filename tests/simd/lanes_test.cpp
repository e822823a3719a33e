// SPDX-License-Identifier: MIT
// The kernel's elementary operations (simd/kernel/lanes.h) do on every target what the error
// budget assumes: correctly rounded division, 1/sqrt within step 4's 9u, and floor and
// truncation with x86's answers (INT_MIN) for NaN and out-of-range lanes. A target whose
// library does otherwise (xsimd 8.1 on neon64: division by a reciprocal estimate, a saturating
// conversion) fails here even where the fuzzer's frames cannot tell.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "simd/dispatch.h"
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

// Every other operation of Lanes<Arch>, lane by lane on every target, against its definition:
// fused multiply-adds where the target declares them (its arithmetic, which the error budget
// reads) and two roundings elsewhere; the gather on the mask's lanes; integer min, max and
// equality; the bit casts (NaN payloads too); int to float; select; none per batch; masked
// stores that leave the other lanes; the streaming store; AVX-512's lane loads and stores.
TEST_P(KernelArithmetic, EveryLanesOperationOnEveryLane) {
    constexpr int kCount = 64;
    std::uint32_t state = 977;
    auto next = [&] { return state = state * 1664525u + 1013904223u; };
    auto uniform = [&](float lo, float hi) { return lo + (hi - lo) * float(next() >> 8) / float(1u << 24); };
    std::vector<float> a(kCount), b(kCount), c(kCount), table(97);
    std::vector<std::int32_t> ia(kCount), ib(kCount), mask(kCount), index(kCount);
    for (int i = 0; i < kCount; ++i) {
        a[i] = uniform(-8, 8), b[i] = uniform(-8, 8), c[i] = uniform(-64, 64);
        ia[i] = std::int32_t(next()) >> (next() % 31), ib[i] = i % 5 == 0 ? ia[i] : std::int32_t(next()) >> 8;
        index[i] = std::int32_t(next() % table.size());
        // Lanes 16-31 all clear and 48-63 all set (a batch of none and of all on every target).
        mask[i] = i >= 16 && i < 32 ? 0 : i >= 48 ? 1 : std::int32_t(next() % 2);
    }
    a[3] = -0.0f, a[5] = std::numeric_limits<float>::infinity(), a[7] = std::numeric_limits<float>::quiet_NaN();
    std::uint32_t payload = 0x7FA12345u;  // a NaN with a payload: the bit casts must keep it
    std::memcpy(&a[9], &payload, sizeof payload);
    for (std::size_t k = 0; k < table.size(); ++k) table[k] = float(k) * 0.5f - 7;
    std::vector<float> fma(kCount), fms(kCount), fnma(kCount), gathered(kCount), abs(kCount), select(kCount),
        toFloat(kCount), roundTrip(kCount), intEq(kCount), stored(kCount, 1234.5f), loaded(kCount, 0.0f),
        storedLanes(kCount, 1234.5f);
    std::vector<std::int32_t> mn(kCount), mx(kCount), asInt(kCount), none(kCount), storedInt(kCount, -77);
    alignas(64) float streamed[kCount];
    std::int32_t lanes = 0;
    simd::LanesProbeInput in;
    in.count = kCount, in.a = a.data(), in.b = b.data(), in.c = c.data(), in.ia = ia.data(), in.ib = ib.data();
    in.mask = mask.data(), in.index = index.data(), in.table = table.data(), in.bits = 0xA5C3u;
    in.fma = fma.data(), in.fms = fms.data(), in.fnma = fnma.data(), in.gathered = gathered.data();
    in.abs = abs.data(), in.select = select.data(), in.toFloat = toFloat.data(), in.bitsRoundTrip = roundTrip.data();
    in.intEq = intEq.data(), in.min = mn.data(), in.max = mx.data(), in.asInt = asInt.data(), in.none = none.data();
    in.batchLanes = &lanes, in.stored = stored.data(), in.storedInt = storedInt.data(), in.streamed = streamed;
    in.loadedLanes = loaded.data(), in.storedLanes = storedLanes.data();
    simd::GetLanesProbeFunction(GetParam())(in);
    ASSERT_TRUE(lanes >= 1 && 16 % lanes == 0) << lanes;
    const bool fused = simd::Info(GetParam()).arithmetic.fused_multiply_add;
    auto bits = [](float v) {
        std::uint32_t u;
        std::memcpy(&u, &v, sizeof u);
        return u;
    };
    auto same = [&](float x, float y) { return bits(x) == bits(y); };
    for (int i = 0; i < kCount; ++i) {
        SCOPED_TRACE(::testing::Message() << "lane " << i << ", a " << a[i] << ", b " << b[i] << ", c " << c[i]);
        if (i != 5 && i != 7 && i != 9) {  // (the fused forms of finite operands)
            const float product = a[i] * b[i];
            EXPECT_TRUE(same(fma[i], fused ? std::fma(a[i], b[i], c[i]) : product + c[i])) << fma[i];
            EXPECT_TRUE(same(fms[i], fused ? std::fma(a[i], b[i], -c[i]) : product - c[i])) << fms[i];
            EXPECT_TRUE(same(fnma[i], fused ? std::fma(-a[i], b[i], c[i]) : c[i] - product)) << fnma[i];
        }
        if (mask[i]) {
            EXPECT_EQ(gathered[i], table[std::size_t(index[i])]);
        }
        EXPECT_TRUE(same(abs[i], std::fabs(a[i])) || (std::isnan(a[i]) && std::isnan(abs[i]))) << abs[i];
        EXPECT_EQ(mn[i], std::min(ia[i], ib[i]));
        EXPECT_EQ(mx[i], std::max(ia[i], ib[i]));
        EXPECT_EQ(intEq[i], ia[i] == ib[i] ? 1.0f : 0.0f);
        EXPECT_EQ(std::uint32_t(asInt[i]), bits(a[i]));
        EXPECT_TRUE(same(roundTrip[i], a[i]));
        EXPECT_EQ(toFloat[i], float(ia[i]));
        EXPECT_TRUE(same(select[i], mask[i] ? a[i] : b[i]));
        EXPECT_TRUE(same(stored[i], mask[i] ? a[i] : 1234.5f));
        EXPECT_EQ(storedInt[i], mask[i] ? ia[i] : -77);
        EXPECT_TRUE(same(streamed[i], a[i]));
        if (GetParam() == simd::Target::kAvx512) {
            const bool bit = (in.bits >> (i % 16)) & 1u;
            EXPECT_TRUE(same(loaded[i], bit ? a[i] : -1.0f));
            EXPECT_TRUE(same(storedLanes[i], bit && mask[i] ? a[i] : 1234.5f));
        }
    }
    for (int batch = 0; batch < kCount / lanes; ++batch) {
        bool anySet = false;
        for (int l = 0; l < lanes; ++l) anySet |= mask[std::size_t(batch * lanes + l)] != 0;
        EXPECT_EQ(none[std::size_t(batch)], anySet ? 0 : 1) << "batch " << batch;
    }
}

SLR_INSTANTIATE_FOR_ALL_TARGETS(KernelArithmetic);

}  // namespace
}  // namespace slr::test
