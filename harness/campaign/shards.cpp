// SPDX-License-Identifier: MIT
#include "harness/campaign/shards.h"

#include <cerrno>
#include <cstdlib>
#include <optional>

#include "harness/errors.h"

namespace slr {
namespace {

// A whole decimal integer or nothing ("12", not "12x" or "").
std::optional<long long> Integer(const std::string& text) {
    if (text.empty()) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (errno != 0 || *end != '\0') return std::nullopt;
    return v;
}

long long Variable(const EnvironmentLookup& getenv, const char* name, std::optional<long long> otherwise) {
    const char* value = getenv(name);
    if (value == nullptr) {
        if (otherwise) return *otherwise;
        throw InputError(std::string("--shard auto: ") + name + " is not set");
    }
    const auto v = Integer(value);
    if (!v) throw InputError(std::string("--shard auto: ") + name + "='" + value + "' is not an integer");
    return *v;
}

Shard FromSlurm(const EnvironmentLookup& getenv) {
    const long long id = Variable(getenv, "SLURM_ARRAY_TASK_ID", std::nullopt);
    const long long count = Variable(getenv, "SLURM_ARRAY_TASK_COUNT", std::nullopt);
    const long long first = Variable(getenv, "SLURM_ARRAY_TASK_MIN", 0);
    const long long step = Variable(getenv, "SLURM_ARRAY_TASK_STEP", 1);
    if (step < 1 || count < 1) throw InputError("--shard auto: SLURM_ARRAY_TASK_STEP and _COUNT must be >= 1");
    if (id < first || (id - first) % step != 0 || (id - first) / step >= count)
        throw InputError("--shard auto: SLURM_ARRAY_TASK_ID " + std::to_string(id) + " is not one of the " +
                         std::to_string(count) + " task IDs from " + std::to_string(first) + " by " +
                         std::to_string(step));
    return {int((id - first) / step), int(count), "Slurm array"};
}

}  // namespace

Shard ParseShard(const std::string& spec, const EnvironmentLookup& getenv) {
    const std::size_t slash = spec.find('/');
    const std::string head = spec.substr(0, slash), tail = slash == std::string::npos ? "" : spec.substr(slash + 1);
    if (head == "auto") {
        if (slash == std::string::npos) {
            if (getenv("SLURM_ARRAY_TASK_ID")) return FromSlurm(getenv);
            if (getenv("JOB_COMPLETION_INDEX"))
                throw InputError(
                    "--shard auto: JOB_COMPLETION_INDEX is set (a Kubernetes Indexed Job): give the "
                    "number of completions, --shard auto/N");
            throw InputError(
                "--shard auto: neither a Slurm job array (SLURM_ARRAY_TASK_ID) nor a Kubernetes Indexed "
                "Job (JOB_COMPLETION_INDEX) is set; use --shard I/N outside them");
        }
        const auto count = Integer(tail);
        if (!count || *count < 1 || *count > (1 << 30)) throw InputError("--shard auto/N: N must be an integer >= 1");
        if (getenv("JOB_COMPLETION_INDEX")) {
            const long long index = Variable(getenv, "JOB_COMPLETION_INDEX", std::nullopt);
            if (index < 0 || index >= *count)
                throw InputError("--shard auto/" + tail + ": JOB_COMPLETION_INDEX " + std::to_string(index) +
                                 " is not below the " + tail + " completions");
            return {int(index), int(*count), "Kubernetes Indexed Job"};
        }
        if (getenv("SLURM_ARRAY_TASK_ID")) {
            const Shard s = FromSlurm(getenv);
            if (s.count != *count)
                throw InputError("--shard auto/" + tail + ": the Slurm array has " + std::to_string(s.count) +
                                 " tasks");
            return s;
        }
        throw InputError("--shard auto/" + tail + ": JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) is not set");
    }
    const auto index = Integer(head), count = Integer(tail);
    if (!index || !count || *count < 1 || *count > (1 << 30) || *index < 0 || *index >= *count)
        throw InputError("--shard: expected I/N with 0 <= I < N, auto or auto/N, got '" + spec + "'");
    return {int(*index), int(*count), "command line"};
}

Shard ParseShard(const std::string& spec) {
    return ParseShard(spec, [](const char* name) { return static_cast<const char*>(std::getenv(name)); });
}

}  // namespace slr
