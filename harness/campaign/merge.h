// SPDX-License-Identifier: MIT
// `slr merge DIR...`: the shards of one campaign (the output folders of `slr fuzz --shard` or
// `slr crosscheck --shard` runs, e.g. the tasks of a Slurm job array) combined into one summary
// and one report, with every shard that is missing, stopped early or crashed listed by index.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace slr {

struct MergeOptions {
    std::vector<std::string> dirs;  // each holds a shard's summary.json
    std::string out = "merged";     // summary.json and index.html of the whole campaign
    int shards = 0;                 // shards expected; 0: as the summaries say
    std::string junit;              // also write the merged verdicts as JUnit XML here (harness/report/junit.h)
};

// Exit statuses: every expected shard complete and nothing failed; a failure (a failing case or
// scene, a crashed shard); a shard missing or incomplete (its results are not all there, so a
// pass would not mean the campaign passed). The last wins over the second.
constexpr int kMergePassed = 0, kMergeFailed = 1, kMergeIncomplete = 2;

struct MergeResult {
    nlohmann::json summary;          // as written to OUT/summary.json
    std::vector<std::string> lines;  // what `slr merge` prints
    int exitStatus = kMergePassed;
};

// Reads the shards, writes OUT/summary.json and OUT/index.html (a cross-check's report with the
// shards' images copied beside it; a fuzz campaign's page). Throws InputError for summaries
// that do not belong together (other seeds, kinds or shard counts; a shard index twice) or that
// are not slr's.
//
// Fuzz campaigns: cases and every count add up, maxima are taken; failures are grouped by
// signature with the count of cases behind each and the smallest reduced repro (fewest
// triangles, then lights) of any shard; a shard that crashed (OUT/crashed-case.txt) is a
// failure of its own. Cross-checks: the scenes in suite order, each with its shard's verdicts.
MergeResult MergeShards(const MergeOptions& options);

// The command: prints the summary, returns its exit status.
int RunMerge(const MergeOptions& options);

}  // namespace slr
