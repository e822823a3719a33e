// SPDX-License-Identifier: MIT
// Which part of a campaign this process runs: `--shard I/N`, or `auto` from a batch system's
// array variables (a Slurm job array, a Kubernetes Indexed Job).
#pragma once

#include <functional>
#include <string>

namespace slr {

struct Shard {
    int index = 0, count = 1;
    std::string source = "command line";  // or "Slurm array", "Kubernetes Indexed Job"
};

using EnvironmentLookup = std::function<const char*(const char* name)>;

// "I/N" (0 <= I < N); "auto": a Slurm job array's SLURM_ARRAY_TASK_ID and _COUNT, honouring
// _MIN and _STEP (task IDs min, min + step, ...: index (id - min) / step); "auto/N": a Kubernetes
// Indexed Job's JOB_COMPLETION_INDEX of N completions (or a Slurm array of N tasks). Anything
// else, or auto with neither set, throws InputError naming what is missing.
Shard ParseShard(const std::string& spec, const EnvironmentLookup& getenv);
Shard ParseShard(const std::string& spec);  // from this process's environment

}  // namespace slr
