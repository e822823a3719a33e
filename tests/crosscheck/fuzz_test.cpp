// SPDX-License-Identifier: MIT
// The fuzzer's proof: planted faults are found within a bounded number of cases and reduced to
// at most 3 triangles and 1 light; generation is reproducible; sharding splits without overlap.
#include "harness/fuzz/fuzz.h"

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "harness/fuzz/planted_faults.h"
#include "harness/io/scene_io.h"
#include "oracle/shared_stage_check.h"
#include "reference/renderer.h"
#include "simd/renderer.h"
#include "tests/fuzz/faulty_kernel.h"

namespace slr::test {
namespace {

struct Planted {
    const char* name;
    unsigned kernelFault;
    const char* stageFault = "";  // one of PlantedFault's (harness/fuzz/planted_faults.h)
    bool truncatingResolve = false;
    const char* expectedKind = nullptr;  // the oracle that must find it (null: any)
    unsigned vertexLightingFault = 0;    // planted in Gouraud's vertex lighting instead
};

void PrintTo(const Planted& f, std::ostream* os) { *os << f.name; }

class FuzzFindsPlantedFault : public ::testing::TestWithParam<Planted> {};

TEST_P(FuzzFindsPlantedFault, AndReducesIt) {
    const Planted fault = GetParam();
    simd::Renderer::Stages faults = PlantedFault(fault.stageFault);
    faults.kernel = fault.kernelFault ? FaultyKernel(fault.kernelFault) : nullptr;
    if (fault.truncatingResolve) faults.resolve = FaultyResolve();
    if (fault.vertexLightingFault) faults.vertexLighting = FaultyVertexLighting(fault.vertexLightingFault);
    FuzzOptions o;
    o.seed = 7;
    o.cases = 3000;  // the bound: every fault is found far sooner (see the count below)
    o.targets = {FaultyKernelTarget()};
    o.outDir = (std::filesystem::temp_directory_path() / (std::string("slr-fuzz-test-") + fault.name)).string();
    std::filesystem::remove_all(o.outDir);
    o.progress = false;
    o.faults = faults;
    // Stop at the first failure: run in chunks of cases until one fails.
    FuzzReport report;
    std::uint64_t runUntil = 0;
    for (std::uint64_t chunk = 25; runUntil < *o.cases && report.stats.failures == 0; chunk *= 2) {
        runUntil = std::min<std::uint64_t>(*o.cases, runUntil + chunk);
        o.cases = runUntil;
        report = RunFuzz(o);
        o.cases = 3000;
    }
    ASSERT_GT(report.stats.failures, 0u) << fault.name << " was not found in " << report.stats.cases << " cases";
    ASSERT_FALSE(report.buckets.empty());
    const auto& bucket = report.buckets.begin()->second;
    if (fault.expectedKind) {
        EXPECT_EQ(report.buckets.begin()->first.rfind(fault.expectedKind, 0), 0u) << report.buckets.begin()->first;
    }
    ASSERT_FALSE(bucket.reducedScene.empty());
    EXPECT_LE(bucket.reducedTriangles, 3u) << fault.name;
    EXPECT_LE(bucket.reducedLights, 1u) << fault.name;
    // The reduced case is on disk, loads, and still fails with the faulty renderer.
    const Scene reduced = LoadSceneFile(bucket.reducedScene);
    EXPECT_TRUE(CheckCase(reduced, o.targets, o.faults, Metamorphic::kAll).Failed());
    EXPECT_TRUE(std::filesystem::exists(bucket.firstCaseDir + "/scene.json"));
    EXPECT_TRUE(std::filesystem::exists(bucket.firstCaseDir + "/repro.txt"));
    // The campaign's summary file says the same.
    std::ifstream summaryFile(o.outDir + "/summary.json");
    const nlohmann::json summary = nlohmann::json::parse(summaryFile);
    EXPECT_TRUE(summary["complete"].get<bool>());
    EXPECT_EQ(summary["cases"].get<std::size_t>(), report.stats.cases);
    EXPECT_EQ(summary["failing_cases"].get<std::size_t>(), report.stats.failures);
    const nlohmann::json& first = summary["failures"][report.buckets.begin()->first];
    EXPECT_EQ(first["first_case_dir"].get<std::string>(), bucket.firstCaseDir);
    EXPECT_NE(bucket.firstCaseDir.find("-" + std::to_string(first["first_case"].get<std::uint64_t>())),
              std::string::npos);
    EXPECT_EQ(first["reduced_triangles"].get<std::size_t>(), bucket.reducedTriangles);
    std::printf("[ %s ] found after %zu cases: '%s', reduced to %zu triangle(s), %zu light(s)\n", fault.name,
                report.stats.cases, report.buckets.begin()->first.c_str(), bucket.reducedTriangles,
                bucket.reducedLights);
    std::filesystem::remove_all(o.outDir);
}

INSTANTIATE_TEST_SUITE_P(
    Faults, FuzzFindsPlantedFault,
    ::testing::Values(Planted{"TieBreak", 0, "tie-break"}, Planted{"DroppedAttenuation", simd::kFaultDropAttenuation},
                      Planted{"SpanEndOffByOne", simd::kFaultSpanEnd},
                      Planted{"MissingRenormalisation", simd::kFaultNoRenormalize},
                      Planted{"WrongLaneMask", simd::kFaultLaneMask},
                      // Exact ties: coincident triangles whose float depths
                      // are equal (the reference calls them ambiguous).
                      Planted{"DepthTieToLater", simd::kFaultDepthTie, "", false,
                              "depth tie not won by the earlier triangle"},
                      // Only frames of several tile columns show it.
                      Planted{"TileSpanEnd", 0, "tile-span-end"},
                      Planted{"TruncatingResolve", 0, "", true, "RGBA8 frame is not the float frame quantised"},
                      Planted{"GouraudVertexAttenuation", 0, "", false, nullptr, simd::kFaultDropAttenuation},
                      Planted{"GouraudVertexLaneMask", 0, "", false, nullptr, simd::kFaultLaneMask},
                      // Only scanned polygons show it.
                      Planted{"PolygonSpanHalfPixel", 0, "polygon-half-pixel"},
                      // The vectorised vertex stage: found by the front-end oracle before any pixel is compared.
                      Planted{"SnapTruncates", 0, "snap-truncate", false, "vectorised front end differs"},
                      Planted{"SnapLanesExchanged", 0, "snap-lane-swap", false, "vectorised front end differs"}),
    [](const auto& param) { return std::string(param.param.name); });

// The shared-stage oracle passes the real vertex stage on generated cases, and finds each kind
// of perturbation of a triangle it checks: a vertex snapped one subpixel off, a wrong facing, a
// dropped triangle, a window depth off by 1e-6, a vertex normal turned by 1e-6, a vertex's exact
// projection off by 1e-4 px; and
// in the stage's counts of dropped triangles, one fewer of a kind than it predicts, or, where it
// checked every triangle, one more of any kind.
TEST(SharedStageCheck, PassesTheVertexStageAndFindsPerturbations) {
    std::size_t vertices = 0, normals = 0, perturbed = 0, countsPerturbed = 0, exactCases = 0;
    for (std::uint64_t i = 0; i < 200; ++i) {
        const Scene scene = GenerateFuzzCase(11, i);
        ref::RenderOutputs out;
        ref::Render(scene, &out);
        const SharedStageResult ok = CheckSharedStage(scene, out.triangles, &out.stats.vertex);
        ASSERT_TRUE(ok.failure.empty()) << "case " << i << ": " << ok.failure;
        vertices += ok.verticesChecked;
        normals += ok.normalsChecked;
        exactCases += ok.countsExact;
        using Field = std::size_t VertexStageStats::*;
        for (Field f : {&VertexStageStats::culledBack, &VertexStageStats::degenerate, &VertexStageStats::outside,
                        &VertexStageStats::clippedNear, &VertexStageStats::clippedGuard}) {
            VertexStageStats counts = out.stats.vertex;
            if (ok.predicted.*f > 0) {
                counts.*f = ok.predicted.*f - 1;
                EXPECT_FALSE(CheckSharedStage(scene, out.triangles, &counts).failure.empty())
                    << "case " << i << ": a count one short of the prediction";
                ++countsPerturbed;
            }
            if (ok.countsExact) {
                counts = out.stats.vertex;
                ++(counts.*f);
                EXPECT_FALSE(CheckSharedStage(scene, out.triangles, &counts).failure.empty())
                    << "case " << i << ": an exact count one over";
                ++countsPerturbed;
            }
        }
        std::size_t victim = out.triangles.size();
        for (std::size_t t = 0; t < out.triangles.size() && victim == out.triangles.size(); ++t)
            if (std::find(ok.checkedSources.begin(), ok.checkedSources.end(), out.triangles[t].source) !=
                ok.checkedSources.end())
                victim = t;
        if (victim == out.triangles.size()) continue;
        for (int kind = 0; kind < 6; ++kind) {
            std::vector<ScreenTriangle> t = out.triangles;
            ScreenTriangle& v = t[victim];
            switch (kind) {
                case 0:
                    v.v[0].x += 1;
                    break;
                case 1:
                    v.backFacing = !v.backFacing;
                    break;
                case 2:
                    t.erase(t.begin() + std::ptrdiff_t(victim));
                    break;
                case 3:
                    v.v[1].zWin += 1e-6;
                    break;
                case 4:  // a vertex normal turned by 1e-6 rad about an axis across it
                    v.v[0].varyings[kVaryingNormal] += 1e-6 * v.v[0].varyings[kVaryingNormal + 1];
                    v.v[0].varyings[kVaryingNormal + 1] -= 1e-6 * v.v[0].varyings[kVaryingNormal];
                    v.v[0].varyings[kVaryingNormal + 2] += 1e-6;
                    break;
                default:
                    v.v[2].sx += 1e-4;
                    break;
            }
            const SharedStageResult bad = CheckSharedStage(scene, t);
            EXPECT_FALSE(bad.failure.empty()) << "case " << i << ", perturbation " << kind;
            ++perturbed;
        }
    }
    EXPECT_GT(vertices, 1000u);
    EXPECT_GT(normals, vertices / 2);
    EXPECT_GT(perturbed, 500u);
    EXPECT_GT(exactCases, 50u);
    EXPECT_GT(countsPerturbed, 300u);
}

// A case that kills the process is not lost: the case being checked is on disk with the commands
// that write its scene and replay it. (A kernel that aborts on its third call stands in for a
// fault that corrupts memory.)
void AbortingKernel(const slr_kernel_params*, const slr_triangle*, const slr_span*, std::int32_t, const slr_frame*) {
    static int calls = 0;
    if (++calls == 3) std::abort();
}

TEST(FuzzCrash, TheCaseBeingCheckedIsWrittenToDisk) {
    GTEST_FLAG_SET(death_test_style, "threadsafe");
    const std::string out = (std::filesystem::temp_directory_path() / "slr-fuzz-crash").string();
    std::filesystem::remove_all(out);
    EXPECT_EXIT(
        {
            FuzzOptions o;
            o.seed = 5;
            o.cases = 50;
            o.targets = {FaultyKernelTarget()};
            o.outDir = out;
            o.progress = false;
            o.faults.kernel = &AbortingKernel;
            RunFuzz(o);
        },
        ::testing::KilledBySignal(SIGABRT), "");
    std::ifstream record(out + "/crashed-case.txt");
    ASSERT_TRUE(record.good());
    const std::string text((std::istreambuf_iterator<char>(record)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("died of signal 6"), std::string::npos) << text;
    EXPECT_NE(text.find("of seed 5"), std::string::npos) << text;
    EXPECT_NE(text.find("slr fuzz --seed 5 --case "), std::string::npos) << text;
    std::filesystem::remove_all(out);
}

TEST(FuzzGeneration, CasesAreReproducibleAndValid) {
    for (std::uint64_t i = 0; i < 50; ++i) {
        const Scene a = GenerateFuzzCase(3, i), b = GenerateFuzzCase(3, i);
        EXPECT_EQ(SceneToJson(a).dump(), SceneToJson(b).dump());
        EXPECT_NO_THROW(ParseScene(SceneToJson(a), "."));
    }
    EXPECT_NE(SceneToJson(GenerateFuzzCase(3, 0)).dump(), SceneToJson(GenerateFuzzCase(4, 0)).dump());
}

TEST(FuzzGeneration, ShardsPartitionTheCases) {
    // Shard I of N runs cases I, I+N, ...: the union of the shards is the unsharded campaign.
    std::vector<std::string> whole, sharded;
    for (std::uint64_t i = 0; i < 12; ++i) whole.push_back(SceneToJson(GenerateFuzzCase(5, i)).dump());
    for (int shard = 0; shard < 3; ++shard)
        for (std::uint64_t i = std::uint64_t(shard); i < 12; i += 3)
            sharded.push_back(SceneToJson(GenerateFuzzCase(5, i)).dump());
    std::sort(whole.begin(), whole.end());
    std::sort(sharded.begin(), sharded.end());
    EXPECT_EQ(whole, sharded);
}

// Cases the fuzzer found, kept as regression tests (tests/data/fuzz_regressions/*.json):
//  accumulation_rounding (seed 1, case 241): the budget missed that each light's fma rounds the running sum
//  (here dominated by the ambient term), not just the light's own term (error_budget.h step 8).
//  volume_near_cap_seen_from_inside (seed 5, case 20, reduced): the camera inside a closed tetrahedron's
//  shadow volume sees its lit near cap from behind; the stencil counted the cap as behind the surface there
//  and shadowed it (the cap is in front of the surface when seen from inside the volume).
//  volume_light_inside_closed_mesh (seed 1, case 11): a point light inside a closed tetrahedron; no triangle
//  faces the light, so the silhouette volume was empty and the receiver outside it lit.
// Both came from the closed meshes the generator builds since issue 15.
//  touching_distance_in_a_huge_scene (seed 45, case 95334, reduced): an occluder 6e-4 over a receiver in a
//  scene 1.5e5 across; the reference ignored hits within 1e-9 of a directional light's segment, which is
//  longer than the scene (ref::kTouchingDistance).
//  two_sided_edge_on_under_volumes, _point_light (seed 45, cases 42772 and 28977, reduced): a two-sided
//  surface seen edge-on, one side's light shadowed; the budget allowed the other side's colour without
//  shadows (error_budget.h step 9).
//  coincident_pair_edge_under_volumes (seed 53, case 42672, reduced): two coincident triangles, a sliver
//  seen almost edge-on with vertex normals facing the eye, under stencil volumes; the shadow tolerance was
//  divided by the interpolated N.V instead of the face's (error_budget.h step 13).
//  near_degenerate_world_triangle (seed 90, case 236774, reduced): a sliver whose cross product lies within
//  its own rounding of the 1e-12 cut-off for "no area"; the world stage dropped it, the shared-stage oracle
//  kept it (its window of doubt was 1e-6 of the cut-off, not the cross product's rounding) and predicted a
//  degenerate count the stage never made.
//  translated_edge_on_triangle_faces_the_other_way (seed 90, case 729032, reduced): a triangle seen edge-on
//  whose snapped area went through 0 under the translation check's move: it faced the other way, its corners
//  in the other order, and the check compared corner 1 with corner 2 (now counted, where a grid step of each
//  vertex reaches the area's sign).
//  window_depth_of_a_vertex_far_off_axis (seed 91, case 71758, reduced): a vertex 6e4 from the eye
//  but only 228 deep, beyond the far plane; the stage's z_clip cancels terms of a x 6e4 down to
//  a x 228, and the shared-stage oracle's depth tolerance had no term for that cancellation
//  (magnitude / depth), only for the point's distance along the view axis.
TEST(FuzzRegressions, FoundCasesPassEveryOracle) {
    std::vector<simd::Target> targets;
    for (const auto& t : simd::Targets())
        if (t.available) targets.push_back(t.target);
    int n = 0;
    for (const auto& e :
         std::filesystem::directory_iterator(std::string(SLR_SOURCE_DIR) + "/tests/data/fuzz_regressions")) {
        const Scene scene = LoadSceneFile(e.path().string());
        const FuzzFailure f = CheckCase(scene, targets, {}, Metamorphic::kAll);
        EXPECT_FALSE(f.Failed()) << e.path().filename() << ": " << f.Signature() << " " << f.detail;
        ++n;
    }
    EXPECT_GE(n, 1);
}

// Found by a 10^5-case campaign (seed 19, case 81785): two coincident triangles under shadow
// volumes, one shadowing the other at distance 0; translating the scene flipped that decision,
// which lies within rounding: the translation check counts such a pixel, it does not fail it.
TEST(FuzzRegressions, ATranslatedShadowDecisionWithinRoundingIsCounted) {
    const Scene scene = LoadSceneFile(std::string(SLR_SOURCE_DIR) +
                                      "/tests/data/fuzz_regressions/translated_coincident_pair_under_volumes.json");
    FuzzStats stats;
    const FuzzFailure f = CheckCase(scene, {}, {}, Metamorphic::kTranslate, &stats);
    EXPECT_FALSE(f.Failed()) << f.Signature() << " " << f.detail;
    EXPECT_GT(stats.metamorphicAmbiguous, 0u);
}

TEST(FuzzSmoke, FixedSeedsPassOnEveryTarget) {
    for (std::uint64_t seed : {1u, 2u}) {
        FuzzOptions o;
        o.seed = seed;
        o.cases = 300;
        o.progress = false;
        o.outDir = (std::filesystem::temp_directory_path() / "slr-fuzz-smoke").string();
        const FuzzReport r = RunFuzz(o);
        EXPECT_EQ(r.stats.failures, 0u) << r.SummaryLines().back();
        EXPECT_GT(r.stats.covered, 100000u);
        for (const auto& [t, worst] : r.stats.maxErrorOverBound) EXPECT_LE(worst, 1.0) << t;
    }
}

}  // namespace
}  // namespace slr::test
