// SPDX-License-Identifier: MIT
// Kernel libraries through the C ABI (include/slr/kernel_abi.h): slr's own kernel loaded as a
// library draws the built-in targets' frames bit for bit; a planted fault in a loaded kernel is
// caught and reduced by the fuzzer; malformed libraries are refused with one line naming the
// fault; the error budget follows the declared arithmetic, with the stated fallback.
// (A binary of its own: loading adds targets to the process's target list.)
#include "simd/kernel_library.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "harness/fuzz/fuzz.h"
#include "harness/io/scene_io.h"
#include "oracle/error_budget.h"
#include "simd/dispatch.h"
#include "simd/renderer.h"

namespace slr::test {
namespace {

std::vector<simd::Target> OwnTargets() {
    std::vector<simd::Target> out;
    for (const auto& t : simd::Targets())
        if (!t.library) out.push_back(t.target);
    return out;
}

simd::Target LibraryTarget(const std::string& name) {
    const auto t = simd::ParseTarget(name);
    if (!t) throw std::runtime_error(name + " is not a target");
    return *t;
}

TEST(KernelLibrary, SlrsOwnKernelLoadsWithEveryTarget) {
    const std::vector<simd::Target> own = OwnTargets();
    const std::vector<simd::Target> added = simd::LoadKernelLibrary(SLR_OWN_KERNEL_LIBRARY);
    ASSERT_EQ(added.size(), own.size());
    for (std::size_t k = 0; k < own.size(); ++k) {
        const simd::TargetInfo& a = simd::Info(added[k]);
        const simd::TargetInfo& o = simd::Info(own[k]);
        EXPECT_TRUE(a.library);
        EXPECT_EQ(std::string(a.name), std::string("slr:") + o.name);
        EXPECT_EQ(a.available, o.available) << a.name;
        EXPECT_TRUE(simd::ArithmeticOf(added[k]) == simd::ArithmeticOf(own[k])) << a.name;
        EXPECT_TRUE(simd::ArithmeticOf(added[k]).fallbacks.empty()) << a.name;
    }
    // Loading it again (by another spelling of its path) adds nothing.
    const std::size_t count = simd::Targets().size();
    const std::string again = (std::filesystem::path(SLR_OWN_KERNEL_LIBRARY).parent_path() / "." /
                               std::filesystem::path(SLR_OWN_KERNEL_LIBRARY).filename())
                                  .string();
    EXPECT_EQ(simd::LoadKernelLibrary(again), added);
    EXPECT_EQ(simd::Targets().size(), count);
    // The stages a library does not provide are slr's best target's.
    EXPECT_EQ(simd::GetResolveFunction(added.front()), simd::GetResolveFunction(simd::BestTarget()));
    EXPECT_THROW(simd::GetPowFunction(added.front()), std::logic_error);
}

bool SameFrame(const Image& a, const Image& b) {
    auto same = [](const auto& x, const auto& y) {
        return x.size() == y.size() && std::equal(x.begin(), x.end(), y.begin(),
                                                  [](auto p, auto q) { return std::memcmp(&p, &q, sizeof p) == 0; });
    };
    return same(a.rgb, b.rgb) && same(a.depth, b.depth) && same(a.triangle, b.triangle);
}

// Every bundled scene (every shading, shadow method and pass), on every target this CPU runs,
// float and RGBA8 frames. A library's Gouraud vertex colours are lit by slr's best target
// (dispatch.h), so the built-in target is given the same for the comparison.
TEST(KernelLibrary, FramesThroughTheLibraryAreTheBuiltInTargetsBitForBit) {
    simd::LoadKernelLibrary(SLR_OWN_KERNEL_LIBRARY);
    int scenes = 0;
    for (const auto& entry : std::filesystem::directory_iterator(std::string(SLR_SOURCE_DIR) + "/scenes")) {
        if (entry.path().extension() != ".json") continue;
        const Scene scene = LoadSceneFile(entry.path().string());
        ++scenes;
        for (simd::Target own : OwnTargets()) {
            if (!simd::Info(own).available) continue;
            const simd::Target lib = LibraryTarget(std::string("slr:") + simd::Info(own).name);
            for (auto format : {simd::FrameFormat::kFloat, simd::FrameFormat::kRgba8}) {
                simd::Renderer::Stages sameStages;
                sameStages.vertexLighting = simd::GetVertexLightingFunction(lib);
                simd::Renderer a(scene, own, format, sameStages), b(scene, lib, format);
                a.RenderFrame();
                b.RenderFrame();
                EXPECT_TRUE(SameFrame(a.ToImage(), b.ToImage()))
                    << entry.path().filename() << " " << simd::Info(lib).name << " format " << int(format);
            }
        }
    }
    EXPECT_GE(scenes, 10);
}

// A fault in a loaded kernel (one sample past a span's end written) is found and reduced like
// a fault in slr's own (tests/crosscheck/fuzz_test.cpp).
TEST(KernelLibrary, PlantedFaultInALoadedKernelIsCaughtAndReduced) {
    simd::LoadKernelLibrary(SLR_FAULTY_KERNEL_LIBRARY);
    for (const char* target : {"faulty:span-end", "faulty:lane-mask"}) {
        FuzzOptions o;
        o.seed = 7;
        o.cases = 400;
        o.stopAfterFailures = 1;
        o.targets = {LibraryTarget(target)};
        o.outDir = (std::filesystem::temp_directory_path() / "slr-kernel-abi-fault").string();
        std::filesystem::remove_all(o.outDir);
        o.progress = false;
        const FuzzReport report = RunFuzz(o);
        ASSERT_EQ(report.stats.failures, 1u) << target;
        const auto& bucket = report.buckets.begin()->second;
        EXPECT_NE(report.buckets.begin()->first.find(target), std::string::npos) << report.buckets.begin()->first;
        EXPECT_LE(bucket.reducedTriangles, 3u) << target;
        EXPECT_TRUE(std::filesystem::exists(bucket.reducedScene)) << target;
        std::filesystem::remove_all(o.outDir);
    }
}

#ifdef SLR_PERTURBED_KERNEL_LIBRARY
// slr's kernel with every division and inverse square root at the error it declares
// (tests/kernel_abi/perturbed_kernel_library.cpp) stays within the budget derived from that
// declaration: at slr's own declared errors, and at 6144u for the division or the inverse
// square root, where that operation's terms dominate the budget and the kernel comes within a
// few thousandths of it. A budget that drops one of those terms fails there (the catalogue's
// budget_*_dropped faults), where campaigns of slr's own kernels, which never use their
// declared errors to the full, pass it.
struct PerturbedCampaign {
    std::size_t failures = 0;
    double maxErrorOverBound = 0;
    std::string firstFailure;
};
PerturbedCampaign RunPerturbed(const char* library, const std::string& target) {
    simd::LoadKernelLibrary(library);
    FuzzOptions o;
    o.seed = 31;
    o.cases = 3000;
    o.stopAfterFailures = 1;
    o.targets = {LibraryTarget(target)};
    o.outDir = (std::filesystem::temp_directory_path() / ("slr-" + target.substr(0, target.find(':')))).string();
    std::filesystem::remove_all(o.outDir);
    o.progress = false;
    const FuzzReport report = RunFuzz(o);
    std::filesystem::remove_all(o.outDir);
    PerturbedCampaign c{report.stats.failures, 0, report.buckets.empty() ? "" : report.buckets.begin()->first};
    for (const auto& [name, worst] : report.stats.maxErrorOverBound)
        c.maxErrorOverBound = std::max(c.maxErrorOverBound, worst);
    return c;
}

TEST(PerturbedKernel, PassesTheBudgetAtItsDeclaredErrors) {
    const PerturbedCampaign c = RunPerturbed(SLR_PERTURBED_KERNEL_LIBRARY, "perturbed:sse2");
    EXPECT_EQ(c.failures, 0u) << c.firstFailure;
}

TEST(PerturbedKernel, AtALargeDeclaredDivisionErrorNearlyReachesItsBudget) {
    const PerturbedCampaign c = RunPerturbed(SLR_PERTURBED_DIVISION_KERNEL_LIBRARY, "perturbed_division:sse2");
    EXPECT_EQ(c.failures, 0u) << c.firstFailure;
    EXPECT_GT(c.maxErrorOverBound, 0.9);  // the division's terms are what the kernel spends
}

TEST(PerturbedKernel, AtALargeDeclaredInverseSquareRootErrorNearlyReachesItsBudget) {
    const PerturbedCampaign c = RunPerturbed(SLR_PERTURBED_INV_SQRT_KERNEL_LIBRARY, "perturbed_inv_sqrt:sse2");
    EXPECT_EQ(c.failures, 0u) << c.firstFailure;
    EXPECT_GT(c.maxErrorOverBound, 0.9);
}
#endif

std::string Malformed(const char* kind) {
    return std::string(SLR_MALFORMED_KERNEL_DIR) + "/libslr_malformed_" + kind + ".so";
}

std::string LoadError(const std::string& path) {
    try {
        simd::LoadKernelLibrary(path);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

TEST(KernelLibrary, MalformedLibrariesAreRefusedWithOneLineNamingTheFault) {
    const std::size_t count = simd::Targets().size();
    const struct {
        std::string path, says;
    } cases[] = {
        {Malformed("version"), "built for kernel ABI version 3, this slr has version 2"},
        {Malformed("no_entry"), "its shade entry not_exported_shade is not exported"},
        {Malformed("no_targets"), "lists no targets"},
        {Malformed("twice"), "target 'one' is listed twice"},
        {"/nonexistent/libkernel.so", "no such file"},
        {std::string(SLR_SOURCE_DIR) + "/include/slr/kernel_abi.h", "cannot be loaded"},
    };
    for (const auto& c : cases) {
        const std::string error = LoadError(c.path);
        EXPECT_NE(error.find("--kernel " + c.path + ": "), std::string::npos) << error;
        EXPECT_NE(error.find(c.says), std::string::npos) << error;
        EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    }
    EXPECT_EQ(simd::Targets().size(), count);  // a refused library adds no target
    // A library none of whose targets this CPU runs loads, but its kernels are refused.
    const std::vector<simd::Target> none = simd::LoadKernelLibrary(Malformed("none_runs"));
    ASSERT_EQ(none.size(), 2u);
    EXPECT_FALSE(simd::Info(none[0]).available);
    EXPECT_THROW(simd::GetSpanFunction(none[0]), std::runtime_error);
    const std::vector<simd::Target> runnable = simd::LibraryTargets();
    EXPECT_TRUE(
        std::none_of(runnable.begin(), runnable.end(), [&](simd::Target t) { return t == none[0] || t == none[1]; }));
}

TEST(KernelArithmetic, SlrsDeclarationIsTheDerivedBudget) {
    for (simd::Target t : OwnTargets()) {
        const simd::KernelArithmetic a = simd::KernelArithmetic::Declared(simd::SlrKernelArithmetic(t));
        EXPECT_TRUE(a == simd::KernelArithmetic{}) << simd::Info(t).name;
        EXPECT_TRUE(a.fallbacks.empty());
    }
    EXPECT_EQ(simd::KernelArithmetic{}.NormalizeRoundoffs(), simd::kNormalizeRoundoffs);  // 9 + 1.5 + 1, rounded up
    EXPECT_EQ(simd::KernelArithmetic{}.PowRelative(0.5, 2.5f), simd::PowRelativeBound(0.5, 2.5f));
    EXPECT_EQ(simd::KernelArithmetic{}.PowRelative(0.5, 7.0f), simd::PowRelativeBound(0.5, 7.0f));
}

TEST(KernelArithmetic, UndeclaredFieldsTakeTheStatedFallbackAndAreNamed) {
    const simd::KernelArithmetic a = simd::KernelArithmetic::Declared(slr_kernel_arithmetic{});
    EXPECT_EQ(a.divisionError, 0x1p13);  // 2^-11 relative in units of u = 2^-24
    EXPECT_EQ(a.invSqrtError, 0x1p13);
    EXPECT_EQ(a.powLogSlope, 0x1p13);
    EXPECT_EQ(a.powConstant, 0x1p13);
    EXPECT_FALSE(a.powIntegerProducts);
    EXPECT_EQ(a.fallbacks,
              (std::vector<std::string>{"division_error", "inv_sqrt_error", "pow_log_slope/pow_constant"}));
    EXPECT_EQ(a.NormalizeRoundoffs(), 8195);  // 8192 + 2.5, rounded up
    // pow without integer products: the log formula for every n.
    EXPECT_DOUBLE_EQ(a.PowRelative(0.5, 4.0f), (0x1p13 * 4 + 0x1p13) * 0x1p-24);
    // A partial declaration: what is declared is taken, the rest falls back.
    slr_kernel_arithmetic partial{};
    partial.inv_sqrt_error = 3;
    const simd::KernelArithmetic p = simd::KernelArithmetic::Declared(partial);
    EXPECT_EQ(p.invSqrtError, 3);
    EXPECT_EQ(p.NormalizeRoundoffs(), 6);
    EXPECT_EQ(p.fallbacks, (std::vector<std::string>{"division_error", "pow_log_slope/pow_constant"}));
    // What the reports say of it (slr archs, fuzz summaries, the cross-check's target rows).
    EXPECT_EQ(p.Description(),
              "division 8192u, 1/sqrt 3u, pow 8192u |n log2 x| + 8192u; undeclared, so the "
              "fallback 2^-11: division_error, pow_log_slope/pow_constant");
    EXPECT_EQ(simd::KernelArithmetic{}.Description(),
              "division 1u, 1/sqrt 9u, pow 5u |n log2 x| + 6u, integer n by products");
}

// The bound grows with the declared errors: a sample's bound under the fallback is at least
// slr's at every covered sample of a lit Phong scene that neither finds ambiguous, and larger
// at most. (Where a light's N.L lies within its error, step 9 allows the light's whole term
// instead, a bound of another form, and one that the fallback's larger errors reach more often.)
TEST(KernelArithmetic, TheBoundFollowsTheDeclaration) {
    const Scene scene = LoadSceneFile(std::string(SLR_SOURCE_DIR) + "/scenes/three_terms.json");
    ref::RenderOutputs out;
    out.wantSamples = true;
    const Image reference = ref::Render(scene, &out);
    simd::BoundsByArithmetic bounds(scene, out.triangles, out.shadows);
    simd::ReferenceBounds& slr = bounds.For(simd::KernelArithmetic{});
    simd::ReferenceBounds& fallback = bounds.For(simd::KernelArithmetic::Declared(slr_kernel_arithmetic{}));
    ASSERT_NE(&slr, &fallback);
    EXPECT_EQ(&bounds.For(simd::KernelArithmetic{}), &slr);  // one per arithmetic
    std::size_t covered = 0, larger = 0, ambiguous = 0;
    for (int j = 0; j < scene.height; j += 3)
        for (int i = 0; i < scene.width; i += 3) {
            const std::size_t idx = reference.Index(i, j);
            if (reference.triangle[idx] == kNoTriangle) continue;
            const auto& a = slr.Colour(idx, reference.triangle[idx], out.samples[idx], i, j);
            const auto& b = fallback.Colour(idx, reference.triangle[idx], out.samples[idx], i, j);
            if (a.ambiguous || b.ambiguous) {
                ++ambiguous;
                continue;
            }
            ++covered;
            for (int c = 0; c < 3; ++c) EXPECT_GE(b.colour[c], a.colour[c]) << i << "," << j;
            larger += b.colour[0] > a.colour[0];
        }
    EXPECT_GT(covered, 100u);
    EXPECT_GT(larger, covered / 2);
    EXPECT_LT(ambiguous, covered / 4);
}

}  // namespace
}  // namespace slr::test

namespace slr::test {
namespace {

// A campaign of seed 3 on one target of the misbehaving kernel library, in a fresh folder.
FuzzOptions MisbehavingCampaign(const char* target, std::uint64_t cases) {
    simd::LoadKernelLibrary(SLR_MISBEHAVING_KERNEL_LIBRARY);
    FuzzOptions o;
    o.seed = 3;
    o.cases = cases;
    o.targets = {LibraryTarget(target)};
    o.outDir = (std::filesystem::temp_directory_path() / (std::string("slr-") + target)).string();
    std::replace(o.outDir.begin(), o.outDir.end(), ':', '-');
    std::filesystem::remove_all(o.outDir);
    o.progress = false;
    return o;
}

// A kernel that crashes, or hangs, on every case it draws: the isolated campaign checks every
// case regardless, each a failure of its own kind with its scene on disk; the crash is reduced.
TEST(IsolatedFuzz, AKernelThatCrashesIsAFailingCaseNotTheEndOfTheCampaign) {
    FuzzOptions o = MisbehavingCampaign("misbehaving:crash", 6);
    o.isolate = true;
    o.batchCases = 4;
    const FuzzReport report = RunFuzz(o);
    EXPECT_TRUE(report.complete);
    EXPECT_EQ(report.stats.cases, 6u);
    ASSERT_EQ(report.buckets.size(), 1u);
    const auto& [signature, bucket] = *report.buckets.begin();
    EXPECT_EQ(signature, "kernel crashed (signal 11, Segmentation fault) / misbehaving:crash");
    EXPECT_EQ(report.stats.failures, bucket.count);
    EXPECT_GE(bucket.count, 5u);  // every case whose frame covers a sample
    EXPECT_TRUE(std::filesystem::exists(bucket.firstCaseDir + "/scene.json"));
    EXPECT_TRUE(std::filesystem::exists(bucket.firstCaseDir + "/crash-record.txt"));
    EXPECT_EQ(bucket.reducedTriangles, 1u);
    EXPECT_NE(bucket.command.find("--kernel "), std::string::npos) << bucket.command;
    // The summary on disk says the same.
    std::ifstream summary(o.outDir + "/summary.json");
    const nlohmann::json j = nlohmann::json::parse(summary);
    EXPECT_EQ(j["cases"], 6);
    EXPECT_EQ(j["failures"][signature]["cases"], bucket.count);
    std::filesystem::remove_all(o.outDir);
}

TEST(IsolatedFuzz, AKernelThatHangsIsKilledAfterTheTimeout) {
    FuzzOptions o = MisbehavingCampaign("misbehaving:hang", 2);
    o.isolate = true;
    o.caseTimeout = 0.5;
    const auto start = std::chrono::steady_clock::now();
    const FuzzReport report = RunFuzz(o);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 30.0);
    EXPECT_EQ(report.stats.cases, 2u);
    ASSERT_EQ(report.buckets.size(), 1u);
    EXPECT_EQ(report.buckets.begin()->first, "kernel hung (over 0.5 s) / misbehaving:hang");
    EXPECT_TRUE(std::filesystem::exists(report.buckets.begin()->second.firstCaseDir + "/scene.json"));
    std::filesystem::remove_all(o.outDir);
}

// A kernel that writes past its spans into the row padding, where no frame pixel shows it, is
// found by the canary there.
TEST(IsolatedFuzz, AWriteIntoTheRowPaddingIsFound) {
    FuzzOptions o = MisbehavingCampaign("misbehaving:padding", 50);
    o.stopAfterFailures = 1;
    const FuzzReport report = RunFuzz(o);
    ASSERT_EQ(report.buckets.size(), 1u);
    EXPECT_EQ(report.buckets.begin()->first, "kernel wrote outside its spans (row padding) / misbehaving:padding");
    EXPECT_LE(report.buckets.begin()->second.reducedTriangles, 1u);
    std::filesystem::remove_all(o.outDir);
}

// Isolation changes where the cases run, not what they find: the same counts as in-process.
TEST(IsolatedFuzz, SameResultsAsInProcess) {
    simd::LoadKernelLibrary(SLR_OWN_KERNEL_LIBRARY);
    FuzzOptions o;
    o.seed = 11;
    o.cases = 60;
    o.batchCases = 25;
    simd::LoadKernelLibrary(SLR_FAULTY_KERNEL_LIBRARY);
    o.targets = {LibraryTarget("slr:sse2"), LibraryTarget("faulty:lane-mask")};
    o.outDir = (std::filesystem::temp_directory_path() / "slr-isolated-same").string();
    o.progress = false;
    std::filesystem::remove_all(o.outDir);
    const FuzzReport inProcess = RunFuzz(o);
    std::filesystem::remove_all(o.outDir);
    o.isolate = true;
    const FuzzReport isolated = RunFuzz(o);
    // (Whether the pool's helper thread took part in a two-thread frame is up to the scheduler.)
    FuzzStats fromChildren = isolated.stats, fromHere = inProcess.stats;
    fromChildren.twoThreadHelperCases = fromHere.twoThreadHelperCases = 0;
    EXPECT_EQ(FuzzStatsJson(fromChildren).dump(), FuzzStatsJson(fromHere).dump());
    ASSERT_EQ(isolated.buckets.size(), inProcess.buckets.size());
    for (const auto& [signature, b] : inProcess.buckets) {
        ASSERT_TRUE(isolated.buckets.count(signature)) << signature;
        EXPECT_EQ(isolated.buckets.at(signature).count, b.count);
        EXPECT_EQ(isolated.buckets.at(signature).firstCase, b.firstCase);
        EXPECT_EQ(isolated.buckets.at(signature).reducedTriangles, b.reducedTriangles);
    }
    EXPECT_GT(inProcess.stats.failures, 0u);
    std::filesystem::remove_all(o.outDir);
}

}  // namespace
}  // namespace slr::test
