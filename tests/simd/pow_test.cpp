// SPDX-License-Identifier: MIT
// The span kernel's pow(x, n) keeps the relative error the error budget states (step 6).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "oracle/error_budget.h"
#include "tests/simd/target_param.h"

namespace slr::test {
namespace {

class KernelPow : public TargetTest {};

TEST_P(KernelPow, WithinTheStatedBound) {
    const simd::PowFunction pow = simd::GetPowFunction(GetParam());
    // Bases from 2^-40 (below float's normal range) to just above 1 (rounding can push R.V or
    // N.H there), densely near 1 where high exponents live, plus zero and negatives.
    std::vector<float> x;
    for (int i = 0; i < 40000; ++i) x.push_back(std::exp2(-40.0f * float(i) / 40000.0f));
    for (int i = 0; i < 20000; ++i) x.push_back(1.0f - float(i) * 0x1p-23f);
    for (int i = 0; i < 64; ++i) x.push_back(1.0f + float(i) * 0x1p-23f);
    x.push_back(0.0f);
    x.push_back(-0.5f);
    x.push_back(1.17549435e-38f);  // smallest normal
    x.push_back(1e-39f);           // subnormal
    while (x.size() % 16) x.push_back(0.5f);
    std::vector<float> out(x.size());
    double worst = 0;
    // Integers (binary exponentiation: powers of two, odd, many set bits) and others (exp2/log2).
    for (float n :
         {1.0f, 1.5f, 2.0f, 5.0f, 32.0f, 32.5f, 100.0f, 127.0f, 777.0f, 2000.0f, 2047.0f, 10000.0f, 1234.56f}) {
        pow(x.data(), n, out.data(), int(x.size()));
        for (std::size_t i = 0; i < x.size(); ++i) {
            if (x[i] <= 0) {
                ASSERT_EQ(out[i], 0.0f) << "x " << x[i];
                continue;
            }
            const double exact = std::pow(double(x[i]), double(n));
            const double got = out[i];
            if (exact < 0x1p-126 || x[i] < 1.17549435e-38f) {  // flushed or subnormal territory
                ASSERT_LE(std::abs(got - exact), 0x1p-125) << "x " << x[i] << " n " << n;
                continue;
            }
            const double bound = simd::PowRelativeBound(double(x[i]), n);
            const double rel = std::abs(got - exact) / exact;
            worst = std::max(worst, rel / bound);
            ASSERT_LE(rel, bound) << "x " << x[i] << " n " << n << " got " << got << " exact " << exact;
        }
    }
    std::printf("[ %s ] worst pow error: %.3f of the bound\n", simd::Info(GetParam()).name, worst);
}
SLR_INSTANTIATE_FOR_ALL_TARGETS(KernelPow);

}  // namespace
}  // namespace slr::test
