// SPDX-License-Identifier: MIT
// `slr fuzz` with the kernels under test in child processes (FuzzOptions::isolate): each child
// checks a batch of cases with the ordinary RunFuzz and says every case's start, each target it
// draws on, and every case's results to the parent on a pipe, one JSON object per line. A child
// that dies of a signal, or falls silent for longer than the case timeout (a hang: it is then
// killed), loses nothing but itself: the parent knows the case and the target, writes the case
// to disk, reduces it in further children while it still crashes, and starts the next batch
// after it.
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "harness/errors.h"
#include "harness/fuzz/fuzz.h"
#include "harness/io/scene_io.h"
#include "harness/report/summary_file.h"
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

namespace slr {
namespace {

int gEventFd = -1;  // in a child: the write end of the pipe to the parent

void WriteEvent(const nlohmann::json& event) {
    const std::string line = event.dump() + "\n";
    for (std::size_t done = 0; done < line.size();) {
        const ssize_t n = write(gEventFd, line.data() + done, line.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) _exit(4);  // the parent is gone: nobody to report to
        done += std::size_t(n);
    }
}

void SayTarget(const char* target) { WriteEvent({{"target", target}}); }

struct ChildEnd {
    bool signalled = false, hung = false;
    int signal = 0, status = 0;
};

// Reads the child's events until it closes the pipe, then reaps it. Silence for `timeout`
// seconds is a hang: SIGABRT (the child's crash recorder writes the case it was on), then
// SIGKILL if it has not died within 5 s.
ChildEnd Supervise(pid_t pid, int fd, double timeout, const std::function<void(const nlohmann::json&)>& onEvent) {
    ChildEnd end;
    std::string buffer;
    char chunk[65536];
    auto lastHeard = std::chrono::steady_clock::now();
    bool aborted = false, killed = false;
    for (;;) {
        pollfd p{fd, POLLIN, 0};
        const int ready = poll(&p, 1, 200);
        const double silent = std::chrono::duration<double>(std::chrono::steady_clock::now() - lastHeard).count();
        if (ready < 0 && errno == EINTR) continue;
        if (ready == 0) {
            if (!aborted && silent > timeout) {
                end.hung = true;
                aborted = true;
                kill(pid, SIGABRT);
            } else if (aborted && !killed && silent > timeout + 5) {
                killed = true;
                kill(pid, SIGKILL);
            }
            continue;
        }
        const ssize_t n = read(fd, chunk, sizeof chunk);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;  // the child closed the pipe: it ended
        lastHeard = std::chrono::steady_clock::now();
        buffer.append(chunk, std::size_t(n));
        for (std::size_t newline; (newline = buffer.find('\n')) != std::string::npos;) {
            const std::string line = buffer.substr(0, newline);
            buffer.erase(0, newline + 1);
            try {
                onEvent(nlohmann::json::parse(line));
            } catch (const nlohmann::json::exception&) {
                // a line the child did not finish (killed mid-write): nothing to take from it
            }
        }
    }
    close(fd);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    end.signalled = WIFSIGNALED(status);
    end.signal = end.signalled ? WTERMSIG(status) : 0;
    end.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return end;
}

std::string BucketDirName(const std::string& signature) {
    std::string name = signature;
    for (char& ch : name)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return name;
}

// Does `scene` still kill a child checking it on `target` with `signal`? (The reducer's test
// for a crashing case: the crash, not the output, is the failure.)
bool CrashesInChild(const Scene& scene, simd::Target target, const SimdFaults& faults, int signal, double timeout) {
    std::fflush(nullptr);
    int fds[2];
    if (pipe(fds) != 0) return false;
    const pid_t pid = fork();
    if (pid < 0) {
        close(fds[0]), close(fds[1]);
        return false;
    }
    if (pid == 0) {
        close(fds[0]);
        gEventFd = fds[1];
        gOnTarget = SayTarget;
        DieOfFatalSignals();
        CheckCase(scene, {target}, faults, Metamorphic::kAll);
        _exit(0);
    }
    close(fds[1]);
    const ChildEnd end = Supervise(pid, fds[0], timeout, [](const nlohmann::json&) {});
    return !end.hung && end.signalled && end.signal == signal;
}

// In the child: `batch` cases of the shard from its case `claimed` on, checked by RunFuzz, each
// case's start, targets and end said as events on the pipe.
[[noreturn]] void CheckBatchInChild(const FuzzOptions& options, const std::vector<simd::Target>& targets,
                                    std::uint64_t claimed, std::uint64_t batch, double elapsedSeconds,
                                    std::size_t failuresSoFar, const int fds[2]) {
    close(fds[0]);
    gEventFd = fds[1];
    gOnTarget = SayTarget;
    DieOfFatalSignals();
    FuzzOptions child = options;
    child.isolate = false;
    child.targets = targets;
    child.firstClaim = options.firstClaim + claimed;
    child.cases = options.onlyCase ? std::optional<std::uint64_t>() : std::optional<std::uint64_t>(batch);
    if (options.seconds) child.seconds = std::max(0.0, *options.seconds - elapsedSeconds);
    if (options.stopAfterFailures > 0) child.stopAfterFailures = options.stopAfterFailures - failuresSoFar;
    child.progress = false;
    child.writeSummary = false;
    child.onEvent = WriteEvent;
    try {
        RunFuzz(child);
    } catch (const std::exception& e) {
        WriteEvent({{"error", e.what()}});
        _exit(3);
    }
    _exit(0);
}

// What a batch's child said so far: the case it is on and the target it draws, an error, the
// cases done (their stats and failures added to the report as they end).
struct BatchEvents {
    std::optional<std::uint64_t> current;
    std::string currentTarget, error;
    std::uint64_t done = 0;
    template <class Tick>
    void On(const nlohmann::json& e, FuzzReport& report, Tick& tick) {
        if (e.contains("start")) {
            current = e["start"].get<std::uint64_t>();
            currentTarget.clear();
        } else if (e.contains("target")) {
            currentTarget = e["target"].get<std::string>();
        } else if (e.contains("error")) {
            error = e["error"].get<std::string>();
        } else if (e.contains("done")) {
            current.reset();
            ++done;
            report.stats.Add(FuzzStatsFromJson(e["stats"]));
            if (e.contains("failure")) {
                ++report.stats.failures;
                const auto& f = e["failure"];
                FuzzReport::Bucket& b = report.buckets[f["signature"].get<std::string>()];
                if (b.count++ == 0) {
                    b.firstCase = e["done"].get<std::uint64_t>();
                    b.firstCaseDir = f["dir"].get<std::string>();
                }
                if (f.contains("reduced") && b.reducedScene.empty()) {
                    b.reducedScene = f["reduced"]["scene"].get<std::string>();
                    b.reducedTriangles = f["reduced"]["triangles"].get<std::size_t>();
                    b.reducedLights = f["reduced"]["lights"].get<std::size_t>();
                    b.command = f["reduced"]["command"].get<std::string>();
                }
            }
            tick();
        }
    }
};

// A case whose child died (or hung and was killed) on `target`: counted, written to disk before
// anything else, and a crash reduced in children of its own while it still crashes.
void RecordKilledCase(const FuzzOptions& options, std::uint64_t index, const ChildEnd& end, const std::string& target,
                      const std::string& libraries, FuzzReport& report) {
    ++report.stats.cases;
    ++report.stats.failures;
    std::ostringstream kind;
    if (end.hung)
        kind << "kernel hung (over " << options.caseTimeout << " s)";
    else
        kind << "kernel crashed (signal " << end.signal << ", " << strsignal(end.signal) << ")";
    const std::string signature = kind.str() + " / " + target;
    // Written to disk before anything else happens.
    const Scene scene = GenerateFuzzCase(options.seed, index, options.maxTriangles);
    const std::string dir = options.outDir + "/" + BucketDirName(signature) + "/case-" + std::to_string(options.seed) +
                            "-" + std::to_string(index);
    std::filesystem::create_directories(dir);
    SaveSceneFile(scene, dir + "/scene.json");
    std::error_code ec;
    std::filesystem::rename(options.outDir + "/crashed-case.txt", dir + "/crash-record.txt", ec);
    const std::string replay = "slr fuzz --replay " + dir + "/scene.json --arch " + target + libraries;
    std::ofstream(dir + "/failure.txt") << signature << "\n"
                                        << "the checking process " << (end.hung ? "was killed" : "died")
                                        << " drawing case " << index << " on " << target << "\nseed " << options.seed
                                        << " case " << index << "\nagain: " << replay << "\n";
    FuzzReport::Bucket& b = report.buckets[signature];
    if (b.count++ == 0) {
        b.firstCase = index;
        b.firstCaseDir = dir;
        const auto t = simd::ParseTarget(target);
        // A crash is reduced while a child checking the smaller scene still dies of the same
        // signal; a hang is not (each try would take the whole timeout).
        if (options.reduce && !end.hung && t) {
            int steps = 0;
            const Scene reduced = ReduceCaseWhile(
                scene,
                [&](const Scene& candidate) {
                    return CrashesInChild(candidate, *t, options.faults, end.signal, options.caseTimeout);
                },
                &steps);
            SaveSceneFile(reduced, dir + "/reduced.json");
            b.reducedScene = dir + "/reduced.json";
            for (const auto& o : reduced.objects) b.reducedTriangles += o.mesh.indices.size();
            b.reducedLights = reduced.lights.size();
            b.command = "slr fuzz --replay " + dir + "/reduced.json --arch " + target + libraries +
                        (GlOracleInUse() ? " --gl" : "");
            std::ofstream(dir + "/repro.txt") << b.command << "\n";
        } else {
            b.command = replay;
        }
    }
}

}  // namespace

FuzzReport RunFuzzIsolated(const FuzzOptions& options) {
    FuzzReport report;
    std::vector<simd::Target> targets = options.targets;
    if (targets.empty())
        for (const auto& t : simd::Targets())
            if (t.available) targets.push_back(t.target);
    std::string libraries;  // the --kernel options that repro commands need
    for (simd::Target t : targets)
        if (simd::Info(t).library && libraries.find(simd::Info(t).archName) == std::string::npos)
            libraries += std::string(" --kernel ") + simd::Info(t).archName;
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    std::filesystem::create_directories(options.outDir);
    const std::string summaryPath = options.outDir + "/summary.json";
    report.timeline.push_back({0.0, 0, {}});
    WriteJsonAtomically(summaryPath, FuzzSummaryJson(options, report));
    const bool tty = isatty(2) != 0;
    double lastProgress = 0;
    auto tick = [&] {
        if (elapsed() - lastProgress < 1.0) return;
        lastProgress = elapsed();
        report.seconds = lastProgress;
        report.timeline.push_back({lastProgress, report.stats.cases, report.stats.maxErrorOverBound});
        WriteJsonAtomically(summaryPath, FuzzSummaryJson(options, report));
        if (!options.progress) return;
        std::fprintf(stderr, "%sfuzz: %zu cases (%.0f/s), %zu failing (isolated in child processes)", tty ? "\r" : "",
                     report.stats.cases, double(report.stats.cases) / lastProgress, report.stats.failures);
        if (!tty) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    };

    std::uint64_t claimed = 0;  // cases of the shard checked or crashed on
    auto more = [&] {
        if (options.onlyCase) return claimed < 1;
        if (options.cases && claimed >= *options.cases) return false;
        if (options.seconds && elapsed() >= *options.seconds) return false;
        return options.stopAfterFailures == 0 || report.stats.failures < options.stopAfterFailures;
    };
    while (more()) {
        std::uint64_t batch = std::uint64_t(std::max(1, options.batchCases));
        if (options.cases) batch = std::min(batch, *options.cases - claimed);
        std::fflush(nullptr);  // nothing buffered is written twice
        int fds[2];
        if (pipe(fds) != 0) throw InputError(std::string("fuzz: cannot make a pipe: ") + std::strerror(errno));
        const pid_t pid = fork();
        if (pid < 0) throw InputError(std::string("fuzz: cannot start a checking process: ") + std::strerror(errno));
        if (pid == 0) CheckBatchInChild(options, targets, claimed, batch, elapsed(), report.stats.failures, fds);
        close(fds[1]);
        BatchEvents events;
        const ChildEnd end =
            Supervise(pid, fds[0], options.caseTimeout, [&](const nlohmann::json& e) { events.On(e, report, tick); });
        const std::optional<std::uint64_t>& current = events.current;
        const std::string &currentTarget = events.currentTarget, &error = events.error;
        const std::uint64_t done = events.done;
        claimed += done;
        if (!end.signalled && !end.hung) {
            if (end.status == 3) throw InputError(error.empty() ? "fuzz: a checking process failed" : error);
            if (end.status != 0)
                throw InputError("fuzz: a checking process ended with status " + std::to_string(end.status));
            if (done == 0) break;  // out of time before a case began
            continue;
        }
        // The child died (or hung and was killed) while checking case `current` on currentTarget.
        if (!current)
            throw InputError("fuzz: a checking process died of signal " + std::to_string(end.signal) +
                             " between cases (not in a kernel under test)");
        const std::uint64_t index = *current;
        ++claimed;
        RecordKilledCase(options, index, end, currentTarget.empty() ? "reference" : currentTarget, libraries, report);
        lastProgress = -1;  // a summary with the crash in it at once
        tick();
    }
    if (options.progress && tty) std::fprintf(stderr, "\n");
    report.seconds = elapsed();
    report.complete = true;
    report.timeline.push_back({report.seconds, report.stats.cases, report.stats.maxErrorOverBound});
    WriteJsonAtomically(summaryPath, FuzzSummaryJson(options, report));
    return report;
}

}  // namespace slr
