// SPDX-License-Identifier: MIT
// The target list and its entry points: names, the best target, and every target's vertex
// lighting entry on a case whose colours are exact in float.
#include "simd/dispatch.h"

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/simd/target_param.h"

namespace slr::test {
namespace {

TEST(Dispatch, TargetsAreListedBestFirstWithTheirNames) {
    const auto& targets = simd::Targets();
#if defined(__aarch64__)
    ASSERT_EQ(targets.size(), 2u);
    EXPECT_EQ(targets.front().target, simd::Target::kNeon64);
#else
    ASSERT_EQ(targets.size(), 5u);
    EXPECT_EQ(targets.front().target, simd::Target::kAvx512);
#endif
    EXPECT_EQ(targets.back().target, simd::Target::kScalar);
    std::set<std::string> names;
    for (const auto& t : targets) {
        EXPECT_TRUE(names.insert(t.name).second) << t.name;
        EXPECT_EQ(simd::ParseTarget(t.name), t.target) << t.name;
        EXPECT_EQ(simd::ParseTarget(t.archName), t.target) << t.archName;
        EXPECT_EQ(std::string(simd::Info(t.target).name), t.name);
    }
#if defined(__aarch64__)
    EXPECT_TRUE(simd::Info(simd::Target::kNeon64).available);  // every AArch64 CPU
    EXPECT_FALSE(simd::ParseTarget("sse2").has_value());       // not compiled in
#else
    EXPECT_TRUE(simd::Info(simd::Target::kSse2).available);  // every x86-64 CPU
    EXPECT_FALSE(simd::ParseTarget("neon64").has_value());   // not compiled in
#endif
    EXPECT_TRUE(simd::Info(simd::Target::kScalar).available);
    EXPECT_FALSE(simd::ParseTarget("").has_value());
}

TEST(Dispatch, BestIsTheFirstTargetThisCpuRuns) {
    simd::Target first = simd::Target::kScalar;
    for (const auto& t : simd::Targets())
        if (t.available) {
            first = t.target;
            break;
        }
    EXPECT_EQ(simd::BestTarget(), first);
    EXPECT_EQ(simd::ParseTarget("best"), first);
}

TEST(Dispatch, EveryRunnableTargetHasItsOwnEntries) {
    std::set<simd::SpanFunction> spans;
    std::set<simd::VertexLightingFunction> lighting;
    for (const auto& t : simd::Targets()) {
        if (!t.available) {
            EXPECT_THROW(simd::GetSpanFunction(t.target), std::runtime_error) << t.name;
            continue;
        }
        EXPECT_TRUE(spans.insert(simd::GetSpanFunction(t.target)).second) << t.name;
        EXPECT_TRUE(lighting.insert(simd::GetVertexLightingFunction(t.target)).second) << t.name;
        EXPECT_NE(simd::GetResolveFunction(t.target), nullptr);
        EXPECT_NE(simd::GetPowFunction(t.target), nullptr);
    }
}

// 19 vertices (a partial batch on every target) in two runs of materials, a directional light
// along +z and normals +z: N.L = 1, N.V = 1, R.V = 1 exactly, so the front colour is
// ambient + Ip (kd + ks) and the back (N = -z, unlit) the ambient, exactly in float.
class VertexLighting : public TargetTest {};

TEST_P(VertexLighting, LightsEveryVertexWithItsMaterial) {
    constexpr int kCount = 19, kFirstRun = 11;
    std::vector<float> x(kCount + simd::kRowPadding, 0.0f), y = x, z = x, nx = x, ny = x,
                                                            nz(kCount + simd::kRowPadding, 1.0f);
    std::vector<std::int32_t> material(kCount + simd::kRowPadding, 0);
    for (int v = 0; v < kCount; ++v) x[std::size_t(v)] = float(v), material[std::size_t(v)] = v < kFirstRun ? 0 : 1;
    simd::MaterialConstants materials[2] = {};
    materials[0] = {{0.25f, 0.25f, 0.25f}, {0.5f, 0.25f, 0.125f}, {0.0f, 0.0f, 0.0f}, 8.0f};
    materials[1] = {{0.125f, 0.0f, 0.5f}, {0.25f, 0.5f, 0.25f}, {0.25f, 0.25f, 0.25f}, 3.0f};
    const float lx = 0, ly = 0, lz = 1, ir = 1, ig = 0.5f, ib = 2, att = 0;
    simd::KernelParams params;
    params.lights.numDirectional = 1;
    params.lights.x = &lx, params.lights.y = &ly, params.lights.z = &lz;
    params.lights.r = &ir, params.lights.g = &ig, params.lights.b = &ib, params.lights.attenuation = &att;
    params.materials = materials;
    params.perspectiveCamera = false;
    params.viewVector[0] = 0, params.viewVector[1] = 0, params.viewVector[2] = 1;
    std::vector<float> out[6];
    for (auto& o : out) o.assign(kCount + simd::kRowPadding, -1.0f);
    simd::VertexLightingInput in;
    in.x = x.data(), in.y = y.data(), in.z = z.data(), in.nx = nx.data(), in.ny = ny.data(), in.nz = nz.data();
    in.material = material.data();
    in.count = kCount;
    in.frontR = out[0].data(), in.frontG = out[1].data(), in.frontB = out[2].data();
    in.backR = out[3].data(), in.backG = out[4].data(), in.backB = out[5].data();
    simd::GetVertexLightingFunction(GetParam())(params, in);
    const float intensity[3] = {ir, ig, ib};
    for (int v = 0; v < kCount; ++v) {
        const simd::MaterialConstants& m = materials[v < kFirstRun ? 0 : 1];
        for (int c = 0; c < 3; ++c) {
            EXPECT_EQ(out[c][std::size_t(v)], m.ambient[c] + intensity[c] * (m.kd[c] + m.ks[c])) << v << " " << c;
            EXPECT_EQ(out[3 + c][std::size_t(v)], m.ambient[c]) << v << " " << c;
        }
    }
    for (auto& o : out) EXPECT_EQ(o[kCount], -1.0f) << "written past the last vertex";
}
SLR_INSTANTIATE_FOR_ALL_TARGETS(VertexLighting);

}  // namespace
}  // namespace slr::test
