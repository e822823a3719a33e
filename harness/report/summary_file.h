// SPDX-License-Identifier: MIT
// The summary files that `slr fuzz` and `slr crosscheck` keep in their output folders and that
// `slr merge` reads: written whole or not at all.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

namespace slr {

// Written beside the file, then renamed over it: a reader (or a merge after a shard killed
// mid-write) sees the whole previous document or the whole new one. Throws InputError if the
// file cannot be written.
void WriteJsonAtomically(const std::string& path, const nlohmann::json& document);

// Throws InputError naming the file: missing, unreadable, or not JSON.
nlohmann::json ReadJsonFile(const std::string& path);

}  // namespace slr
