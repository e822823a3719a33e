// SPDX-License-Identifier: MIT
// Parameterising SIMD tests over every compiled target, skipping (visibly) what the CPU lacks.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "simd/dispatch.h"

namespace slr::simd {
inline void PrintTo(Target t, std::ostream* os) { *os << Info(t).name; }
}  // namespace slr::simd

namespace slr::test {

class TargetTest : public ::testing::TestWithParam<simd::Target> {
protected:
    void SetUp() override {
        if (!simd::Info(GetParam()).available)
            GTEST_SKIP() << "this CPU cannot run the " << simd::Info(GetParam()).name << " target";
    }
};

inline std::string TargetName(const ::testing::TestParamInfo<simd::Target>& info) {
    std::string name = simd::Info(info.param).name;
    for (char& c : name)
        if (c == '.') c = '_';
    return name;
}

#define SLR_INSTANTIATE_FOR_ALL_TARGETS(Suite) \
    INSTANTIATE_TEST_SUITE_P(Targets, Suite, ::testing::ValuesIn(simd::TargetsScalarFirst()), ::slr::test::TargetName)

}  // namespace slr::test
