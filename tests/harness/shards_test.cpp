// SPDX-License-Identifier: MIT
// --shard: I/N from the command line, auto from a Slurm job array (honouring its first ID and
// step), auto/N from a Kubernetes Indexed Job; a one-line error for anything else.
#include "harness/campaign/shards.h"

#include <map>
#include <string>

#include <gtest/gtest.h>

#include "harness/errors.h"

namespace slr::test {
namespace {

EnvironmentLookup Env(std::map<std::string, std::string> vars) {
    return [vars = std::move(vars)](const char* name) -> const char* {
        const auto it = vars.find(name);
        return it == vars.end() ? nullptr : it->second.c_str();
    };
}

std::string ErrorOf(const std::string& spec, const EnvironmentLookup& env) {
    try {
        ParseShard(spec, env);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(Shards, FromTheCommandLine) {
    const Shard s = ParseShard("3/8", Env({}));
    EXPECT_EQ(s.index, 3);
    EXPECT_EQ(s.count, 8);
    for (const char* bad : {"8/8", "-1/4", "1/0", "1", "a/b", "1/2x", "", "/"})
        EXPECT_NE(ErrorOf(bad, Env({})).find("--shard"), std::string::npos) << bad;
}

TEST(Shards, FromASlurmJobArray) {
    // --array=0-3: IDs 0..3.
    Shard s = ParseShard("auto", Env({{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
    EXPECT_EQ(s.index, 2);
    EXPECT_EQ(s.count, 4);
    EXPECT_EQ(s.source, "Slurm array");
    // --array=10-16:3: IDs 10, 13, 16 are shards 0, 1, 2 of 3.
    const auto stepped = [](const char* id) {
        return Env({{"SLURM_ARRAY_TASK_ID", id},
                    {"SLURM_ARRAY_TASK_COUNT", "3"},
                    {"SLURM_ARRAY_TASK_MIN", "10"},
                    {"SLURM_ARRAY_TASK_STEP", "3"}});
    };
    EXPECT_EQ(ParseShard("auto", stepped("10")).index, 0);
    EXPECT_EQ(ParseShard("auto", stepped("13")).index, 1);
    EXPECT_EQ(ParseShard("auto", stepped("16")).index, 2);
    EXPECT_NE(ErrorOf("auto", stepped("14")).find("is not one of the 3 task IDs"), std::string::npos);
    EXPECT_NE(ErrorOf("auto", stepped("19")).find("is not one of"), std::string::npos);
    EXPECT_NE(ErrorOf("auto", Env({{"SLURM_ARRAY_TASK_ID", "1"}})).find("SLURM_ARRAY_TASK_COUNT is not set"),
              std::string::npos);
    EXPECT_NE(
        ErrorOf("auto", Env({{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "2"}})).find("not an integer"),
        std::string::npos);
    // auto/N checks the array's size.
    EXPECT_EQ(ParseShard("auto/4", Env({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "4"}})).index, 1);
    EXPECT_NE(
        ErrorOf("auto/5", Env({{"SLURM_ARRAY_TASK_ID", "1"}, {"SLURM_ARRAY_TASK_COUNT", "4"}})).find("has 4 tasks"),
        std::string::npos);
}

TEST(Shards, FromAKubernetesIndexedJob) {
    const Shard s = ParseShard("auto/6", Env({{"JOB_COMPLETION_INDEX", "5"}}));
    EXPECT_EQ(s.index, 5);
    EXPECT_EQ(s.count, 6);
    EXPECT_EQ(s.source, "Kubernetes Indexed Job");
    EXPECT_NE(ErrorOf("auto/6", Env({{"JOB_COMPLETION_INDEX", "6"}})).find("not below"), std::string::npos);
    EXPECT_NE(ErrorOf("auto", Env({{"JOB_COMPLETION_INDEX", "0"}})).find("--shard auto/N"), std::string::npos);
}

TEST(Shards, AutoOutsideABatchSystemSaysSo) {
    EXPECT_NE(ErrorOf("auto", Env({})).find("neither a Slurm job array"), std::string::npos);
    EXPECT_NE(ErrorOf("auto/3", Env({})).find("JOB_COMPLETION_INDEX"), std::string::npos);
    EXPECT_NE(ErrorOf("auto/0", Env({})).find("N must be"), std::string::npos);
}

}  // namespace
}  // namespace slr::test
