// SPDX-License-Identifier: MIT
#include "harness/fuzz/crash_recorder.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iterator>

#include "harness/fuzz/fuzz.h"
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

namespace slr {
namespace {

char gCrashPath[4096];
// One record per checking thread (--jobs): a crash in a checking thread writes its own case; a
// crash elsewhere (a thread of a renderer's pool, drawing for one of them) writes every case
// being checked, since any of them may be the one.
struct CrashRecord {
    char text[2048];
    std::atomic<std::size_t> length{0};
};
constexpr int kMaxCrashRecords = 256;  // --jobs at most
CrashRecord gCrashRecords[kMaxCrashRecords];
std::atomic<int> gCrashRecordCount{0};
thread_local int tCrashRecord = -1;  // this thread's record, if it checks cases
constexpr int kFatalSignals[] = {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT};
struct sigaction gPreviousActions[std::size(kFatalSignals)];

bool gDieOfSignal = false;  // DieOfFatalSignals: end with the signal itself, not a sanitizer's exit

extern "C" void RecordCrashedCase(int sig) {
    const int fd = open(gCrashPath, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
        char text[32] = "died of signal ";
        std::size_t n = std::strlen(text);
        if (sig >= 10) text[n++] = char('0' + sig / 10);
        text[n++] = char('0' + sig % 10);
        text[n++] = '\n';
        ssize_t ignored = write(fd, text, n);
        const int own = tCrashRecord;
        for (int r = 0; r < gCrashRecordCount.load(); ++r)
            if (own < 0 || r == own) ignored = write(fd, gCrashRecords[r].text, gCrashRecords[r].length.load());
        (void)ignored;
        close(fd);
    }
    for (std::size_t k = 0; k < std::size(kFatalSignals); ++k)
        if (kFatalSignals[k] == sig) {
            if (gDieOfSignal)
                signal(sig, SIG_DFL);
            else
                sigaction(sig, &gPreviousActions[k], nullptr);
        }
    raise(sig);
}

}  // namespace

CrashRecorder::CrashRecorder(const std::string& outDir) {
    std::filesystem::create_directories(outDir);
    std::snprintf(gCrashPath, sizeof gCrashPath, "%s/crashed-case.txt", outDir.c_str());
    std::error_code ec;
    std::filesystem::remove(gCrashPath, ec);  // an earlier run's: this run has not crashed
    struct sigaction action {};
    action.sa_handler = RecordCrashedCase;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND | SA_NODEFER;
    for (std::size_t k = 0; k < std::size(kFatalSignals); ++k)
        sigaction(kFatalSignals[k], &action, &gPreviousActions[k]);
}

CrashRecorder::~CrashRecorder() {
    gCrashRecordCount = 0;
    for (std::size_t k = 0; k < std::size(kFatalSignals); ++k)
        sigaction(kFatalSignals[k], &gPreviousActions[k], nullptr);
}

void CrashRecorder::SetThreads(int count) { gCrashRecordCount = std::min(count, kMaxCrashRecords); }
void CrashRecorder::ThisThreadChecks(int slot) { tCrashRecord = slot; }

void CrashRecorder::Prepare(std::uint64_t seed, std::uint64_t index, int maxTriangles, const std::string& outDir,
                            const std::string& targetArgs) {
    CrashRecord& record = gCrashRecords[tCrashRecord];
    record.length = 0;  // (a crash meanwhile writes none of it)
    const int n =
        std::snprintf(record.text, sizeof record.text,
                      "while checking case %llu of seed %llu (--max-triangles %d). Its scene:\n"
                      "  slr fuzz --seed %llu --case %llu --max-triangles %d --save %s/crashed-case.json\n"
                      "and the crash again, e.g. under gdb:\n  slr fuzz --replay %s/crashed-case.json%s\n",
                      static_cast<unsigned long long>(index), static_cast<unsigned long long>(seed), maxTriangles,
                      static_cast<unsigned long long>(seed), static_cast<unsigned long long>(index), maxTriangles,
                      outDir.c_str(), outDir.c_str(), targetArgs.c_str());
    record.length = n < 0 ? 0 : std::min(std::size_t(n), sizeof record.text - 1);
}

void DieOfFatalSignals() {
    gDieOfSignal = true;
    for (int sig : kFatalSignals) signal(sig, SIG_DFL);
}

}  // namespace slr
