// SPDX-License-Identifier: MIT
// Verdicts as JUnit XML (`--junit FILE` of slr fuzz, crosscheck and merge), the format that
// GitLab, Jenkins, Buildkite and GitHub's test reporters read. Written from the same summary
// JSON that the run keeps in its output folder, so a merged campaign's file is made the same way
// as one shard's.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

namespace slr {

// summary: a "fuzz" or "crosscheck" summary (one run's or a merge's). One <testcase> per
// comparison: a cross-check's scene x (each SIMD target, POV-Ray, the shadow masks) and its fuzz
// campaign; a fuzz campaign's failure signatures (each with its first case, one-line repro and
// reduced scene) and the campaign itself (fails when it did not run to its end, or a shard is
// missing). outDir: where the run's files are, to read a failing case's failure.txt for the
// failure's text. Written atomically; throws InputError if it cannot be.
void WriteJunitFile(const nlohmann::json& summary, const std::string& outDir, const std::string& path);

// The document itself.
std::string JunitXml(const nlohmann::json& summary, const std::string& outDir);

}  // namespace slr
