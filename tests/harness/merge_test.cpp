// SPDX-License-Identifier: MIT
// slr merge: shards of a campaign combined equal the campaign run whole; a failing, crashed,
// missing or stopped shard is reported, never dropped; summaries that do not belong together
// are refused.
#include "harness/campaign/merge.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "harness/crosscheck/crosscheck.h"
#include "harness/errors.h"
#include "harness/fuzz/fuzz.h"
#include "harness/fuzz/planted_faults.h"
#include "harness/report/summary_file.h"

namespace slr::test {
namespace {

namespace fs = std::filesystem;

class Merge : public ::testing::Test {
protected:
    void SetUp() override {
        root_ = fs::temp_directory_path() /
                ("slr_merge_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
        fs::remove_all(root_);
        fs::create_directories(root_);
    }
    void TearDown() override { fs::remove_all(root_); }
    std::string Dir(const std::string& name) const { return (root_ / name).string(); }

    FuzzReport Fuzz(const std::string& out, int shard, int shards, std::uint64_t cases, SimdFaults faults = {},
                    int jobs = 1) const {
        FuzzOptions o;
        o.seed = 20261217;
        o.cases = cases;
        o.shard = shard;
        o.shards = shards;
        o.outDir = Dir(out);
        o.progress = false;
        o.faults = faults;
        o.jobs = jobs;
        return RunFuzz(o);
    }
    MergeResult MergeOf(const std::vector<std::string>& names, int shards = 0) const {
        MergeOptions m;
        for (const auto& n : names) m.dirs.push_back(Dir(n));
        m.out = Dir("merged");
        m.shards = shards;
        return MergeShards(m);
    }
    // Rewrites a shard's summary.json through edit.
    template <typename Edit>
    void EditSummary(const std::string& name, Edit edit) const {
        nlohmann::json j = ReadJsonFile(Dir(name) + "/summary.json");
        edit(j);
        WriteJsonAtomically(Dir(name) + "/summary.json", j);
    }

    fs::path root_;
};

// Every count of the campaign's oracles, except the one that depends on thread timing (how
// often the pool's helper was awake in time to draw).
nlohmann::json Deterministic(nlohmann::json j) {
    j["checked"].erase("two_thread_cases_with_helper");
    return {{"cases", j["cases"]},
            {"failing_cases", j["failing_cases"]},
            {"covered_samples", j["covered_samples"]},
            {"ambiguous", j["ambiguous"]},
            {"checked", j["checked"]},
            {"shadow_cases", j["shadow_cases"]},
            {"max_error_over_bound", j["max_error_over_bound"]}};
}

TEST_F(Merge, FourFuzzShardsEqualTheCampaignRunWhole) {
    Fuzz("whole", 0, 1, 24);
    for (int i = 0; i < 4; ++i) Fuzz("shard" + std::to_string(i), i, 4, 6);
    const MergeResult r = MergeOf({"shard0", "shard1", "shard2", "shard3"});
    EXPECT_EQ(r.exitStatus, kMergePassed);
    const nlohmann::json whole = ReadJsonFile(Dir("whole") + "/summary.json");
    EXPECT_EQ(Deterministic(r.summary), Deterministic(whole));
    EXPECT_EQ(r.summary["cases"], 24);
    EXPECT_TRUE(r.summary["missing_shards"].empty());
    // What was written is what was returned.
    EXPECT_EQ(ReadJsonFile(Dir("merged") + "/summary.json"), r.summary);
    EXPECT_TRUE(fs::exists(Dir("merged") + "/index.html"));
}

TEST_F(Merge, ThreadsCheckTheSameCasesAsOne) {
    Fuzz("one", 0, 1, 16, {}, 1);
    Fuzz("two", 0, 1, 16, {}, 2);
    EXPECT_EQ(Deterministic(ReadJsonFile(Dir("one") + "/summary.json")),
              Deterministic(ReadJsonFile(Dir("two") + "/summary.json")));
}

// The campaign's counts, added up across its checking threads, are what checking its cases one
// by one into a single record counts (no addition involved).
TEST_F(Merge, TheCampaignCountsWhatItsCasesCount) {
    FuzzStats direct;
    std::vector<simd::Target> targets;
    for (const auto& t : simd::Targets())
        if (t.available) targets.push_back(t.target);
    for (std::uint64_t i = 0; i < 8; ++i)
        CheckCase(GenerateFuzzCase(20261217, i), targets, {}, Metamorphic(i % 3), &direct);
    for (int jobs : {1, 2}) {
        const FuzzReport r = Fuzz("jobs" + std::to_string(jobs), 0, 1, 8, {}, jobs);
        const FuzzStats& s = r.stats;
        EXPECT_EQ(s.cases, 8u);
        EXPECT_GT(direct.covered, 0u);
        EXPECT_EQ(s.covered, direct.covered) << jobs;
        EXPECT_EQ(s.colourAmbiguous, direct.colourAmbiguous) << jobs;
        EXPECT_EQ(s.depthAmbiguous, direct.depthAmbiguous) << jobs;
        EXPECT_EQ(s.shadowAmbiguous, direct.shadowAmbiguous) << jobs;
        EXPECT_EQ(s.metamorphicAmbiguous, direct.metamorphicAmbiguous) << jobs;
        EXPECT_EQ(s.metamorphicSkipped, direct.metamorphicSkipped) << jobs;
        EXPECT_EQ(s.twoThreadCases, direct.twoThreadCases) << jobs;
        EXPECT_EQ(s.depthDecidedByKernel, direct.depthDecidedByKernel) << jobs;
        EXPECT_EQ(s.depthKernelTies, direct.depthKernelTies) << jobs;
        EXPECT_EQ(s.rgba8Frames, direct.rgba8Frames) << jobs;
        EXPECT_EQ(s.multiTileCases, direct.multiTileCases) << jobs;
        EXPECT_EQ(s.closedMeshCases, direct.closedMeshCases) << jobs;
        EXPECT_EQ(s.sharedStageVertices, direct.sharedStageVertices) << jobs;
        EXPECT_EQ(s.sharedStageTriangles, direct.sharedStageTriangles) << jobs;
        EXPECT_EQ(s.sharedStageAmbiguous, direct.sharedStageAmbiguous) << jobs;
        EXPECT_EQ(s.shadowCases, direct.shadowCases) << jobs;
        EXPECT_EQ(s.maxErrorOverBound, direct.maxErrorOverBound) << jobs;
    }
}

TEST_F(Merge, AFaultInOneShardIsReportedWithItsRepro) {
    const SimdFaults fault = PlantedFault("tile-span-end");
    Fuzz("shard0", 0, 3, 5);
    const FuzzReport bad = Fuzz("shard1", 1, 3, 5, fault);
    Fuzz("shard2", 2, 3, 5);
    ASSERT_GT(bad.stats.failures, 0u) << "the planted fault was not caught in its own shard";
    const MergeResult r = MergeOf({"shard0", "shard1", "shard2"});
    EXPECT_EQ(r.exitStatus, kMergeFailed);
    EXPECT_EQ(r.summary["failing_cases"], bad.stats.failures);
    ASSERT_EQ(r.summary["failures"].size(), bad.buckets.size());
    for (const auto& [sig, b] : bad.buckets) {
        const auto& f = r.summary["failures"][sig];
        EXPECT_EQ(f["cases"], b.count);
        EXPECT_EQ(f["shards"], std::vector<int>{1});
        EXPECT_EQ(f["reduced_scene"], b.reducedScene);
        EXPECT_TRUE(fs::exists(f["reduced_scene"].get<std::string>()));
    }
}

TEST_F(Merge, KeepsTheSmallestReproOfASignatureAndAddsItsCases) {
    for (int i = 0; i < 3; ++i) Fuzz("shard" + std::to_string(i), i, 3, 1);
    // The same signature in every shard, reduced to (triangles, lights) 5/1, 2/1 and 2/0.
    const int triangles[] = {5, 2, 2}, lights[] = {1, 1, 0}, cases[] = {3, 4, 5};
    for (int i = 0; i < 3; ++i)
        EditSummary("shard" + std::to_string(i), [&](nlohmann::json& j) {
            j["failing_cases"] = cases[i];
            j["failures"]["colour beyond its bound / avx2"] = {
                {"cases", cases[i]},
                {"first_case", 10 + i},
                {"first_case_dir", "d" + std::to_string(i)},
                {"reduced_scene", "r" + std::to_string(i) + ".json"},
                {"reduced_triangles", triangles[i]},
                {"reduced_lights", lights[i]},
                {"repro", "slr fuzz --replay r" + std::to_string(i) + ".json"}};
        });
    const MergeResult r = MergeOf({"shard0", "shard1", "shard2"});
    EXPECT_EQ(r.exitStatus, kMergeFailed);
    const auto& f = r.summary["failures"]["colour beyond its bound / avx2"];
    EXPECT_EQ(f["cases"], 12);
    EXPECT_EQ(f["reduced_scene"], "r2.json");
    EXPECT_EQ(f["smallest_from_shard"], 2);
    EXPECT_EQ(f["shards"], (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(r.summary["failing_cases"], 12);
}

TEST_F(Merge, MissingStoppedAndCrashedShardsAreListed) {
    for (int i : {0, 1, 3}) Fuzz("shard" + std::to_string(i), i, 4, 2);
    EditSummary("shard1", [](nlohmann::json& j) { j["complete"] = false; });  // killed by a time limit
    std::ofstream(Dir("shard3") + "/crashed-case.txt") << "died of signal 11\nwhile checking case 7 of seed 1\n";
    const MergeResult r = MergeOf({"shard0", "shard1", "shard2", "shard3"});
    EXPECT_EQ(r.exitStatus, kMergeIncomplete);
    EXPECT_EQ(r.summary["missing_shards"], std::vector<int>{2});
    EXPECT_EQ(r.summary["incomplete_shards"], std::vector<int>{1});
    EXPECT_EQ(r.summary["folders_without_summary"], std::vector<std::string>{Dir("shard2")});
    ASSERT_TRUE(r.summary["failures"].contains("crash (died of signal 11)"));
    EXPECT_EQ(r.summary["failures"]["crash (died of signal 11)"]["shards"], std::vector<int>{3});
    EXPECT_EQ(r.summary["failing_cases"], 1);
    // Given one folder, a merge still knows from its summary how many shards there were.
    const MergeResult one = MergeOf({"shard0"});
    EXPECT_EQ(one.summary["missing_shards"], (std::vector<int>{1, 2, 3}));
    EXPECT_EQ(one.exitStatus, kMergeIncomplete);
    // And a count given that the summaries contradict is an error.
    MergeOptions o;
    o.dirs = {Dir("shard0")};
    o.out = Dir("merged");
    o.shards = 2;
    EXPECT_THROW(MergeShards(o), InputError);
}

std::string MergeError(const MergeOptions& o) {
    try {
        MergeShards(o);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST_F(Merge, RefusesSummariesThatDoNotBelongTogether) {
    Fuzz("a", 0, 2, 1);
    Fuzz("b", 1, 2, 1);
    MergeOptions o;
    o.out = Dir("merged");
    o.dirs = {Dir("a"), Dir("a")};
    EXPECT_NE(MergeError(o).find("shard 0 again"), std::string::npos) << MergeError(o);
    EditSummary("b", [](nlohmann::json& j) { j["seed"] = 5; });
    o.dirs = {Dir("a"), Dir("b")};
    EXPECT_NE(MergeError(o).find("seed 5"), std::string::npos) << MergeError(o);
    EditSummary("b", [](nlohmann::json& j) { j["seed"] = 20261217, j["shards"] = 3; });
    EXPECT_NE(MergeError(o).find("3 shards"), std::string::npos) << MergeError(o);
    EditSummary("b", [](nlohmann::json& j) { j.erase("kind"); });
    EXPECT_NE(MergeError(o).find("no 'kind'"), std::string::npos) << MergeError(o);
    o.dirs = {Dir("nothing")};
    EXPECT_NE(MergeError(o).find("none of the 1 folders"), std::string::npos) << MergeError(o);
    o.dirs = {};
    EXPECT_NE(MergeError(o).find("give the shards"), std::string::npos) << MergeError(o);
}

// Three bundled scenes and a malformed one: split in two shards, merged, they are the suite
// checked whole, scene by scene; a shard stopped before its last scene leaves it "not checked".
TEST_F(Merge, CrosscheckShardsEqualTheSuiteCheckedWhole) {
    std::vector<std::string> suite = BundledScenes();
    ASSERT_GE(suite.size(), 3u);
    suite.resize(3);
    const std::string broken = Dir("broken.json");
    std::ofstream(broken) << "{\"format\": 1, \"image\": {\"width\": 1e400}}";
    suite.push_back(broken);
    auto run = [&](const std::string& out, int shard, int shards) {
        CrosscheckOptions o;
        o.scenes = suite;
        o.shard = shard;
        o.shards = shards;
        o.reportDir = Dir(out);
        o.povray = false;
        o.fuzzSeconds = 0;
        return RunCrosscheck(o);
    };
    EXPECT_EQ(run("whole", 0, 1), 1);  // the broken scene fails
    run("x0", 0, 2);
    run("x1", 1, 2);
    const MergeResult r = MergeOf({"x0", "x1"});
    EXPECT_EQ(r.exitStatus, kMergeFailed);
    const nlohmann::json whole = ReadJsonFile(Dir("whole") + "/summary.json");
    ASSERT_EQ(r.summary["scenes"].size(), whole["scenes"].size());
    for (std::size_t i = 0; i < whole["scenes"].size(); ++i) {
        nlohmann::json a = r.summary["scenes"][i], b = whole["scenes"][i];
        for (auto* s : {&a, &b}) {  // times differ from run to run
            s->erase("reference_ms");
            (*s)["povray"].erase("ms");
            for (auto& t : (*s)["targets"]) t.erase("ms");
        }
        EXPECT_EQ(a, b) << i;
        for (const auto& t : a["targets"]) {
            if (!t["ratio_image"].get<std::string>().empty()) {
                EXPECT_TRUE(fs::exists(Dir("merged") + "/" + t["ratio_image"].get<std::string>()));
            }
        }
    }
    EXPECT_EQ(r.summary["max_error_over_bound"], whole["max_error_over_bound"]);
    EXPECT_EQ(r.summary["failing_scenes"], 1);

    // Shard 1 (scenes 1 and 3) stopped after its first scene.
    EditSummary("x1", [](nlohmann::json& j) {
        j["complete"] = false;
        j["scenes"].erase(1);
    });
    const MergeResult stopped = MergeOf({"x0", "x1"});
    EXPECT_EQ(stopped.exitStatus, kMergeIncomplete);
    EXPECT_EQ(stopped.summary["incomplete_shards"], std::vector<int>{1});
    ASSERT_EQ(stopped.summary["unchecked_scenes"].size(), 1u);
    EXPECT_NE(stopped.summary["unchecked_scenes"][0].get<std::string>().find("broken.json"), std::string::npos);
}

// The suite a cross-check shards: files as given, folders sorted, @lists relative to their folder.
TEST_F(Merge, SceneSuitesFromFilesFoldersAndLists) {
    fs::create_directories(Dir("suite/more"));
    for (const char* f : {"suite/b.json", "suite/a.json", "suite/notes.txt", "suite/more/c.json"})
        std::ofstream(Dir(f)) << "{}";
    std::ofstream(Dir("suite/list.txt")) << "# the suite\nmore\n\nb.json  \n" << Dir("suite/a.json") << "\n";
    EXPECT_EQ(ExpandSceneSuite({Dir("suite")}), (std::vector<std::string>{Dir("suite/a.json"), Dir("suite/b.json")}));
    EXPECT_EQ(ExpandSceneSuite({"@" + Dir("suite/list.txt")}),
              (std::vector<std::string>{Dir("suite/more/c.json"), Dir("suite/b.json"), Dir("suite/a.json")}));
    EXPECT_EQ(ExpandSceneSuite({Dir("suite/b.json"), Dir("suite/more")}),
              (std::vector<std::string>{Dir("suite/b.json"), Dir("suite/more/c.json")}));
    EXPECT_THROW(ExpandSceneSuite({Dir("suite/none.json")}), InputError);
    EXPECT_THROW(ExpandSceneSuite({"@" + Dir("suite/none.txt")}), InputError);
    std::ofstream(Dir("suite/empty.txt")) << "# nothing\n";
    EXPECT_THROW(ExpandSceneSuite({"@" + Dir("suite/empty.txt")}), InputError);
    fs::create_directories(Dir("bare"));
    EXPECT_THROW(ExpandSceneSuite({Dir("bare")}), InputError);
}

}  // namespace
}  // namespace slr::test
