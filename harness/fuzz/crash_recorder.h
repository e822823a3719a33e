// SPDX-License-Identifier: MIT
// A case that crashes the process (a fault that corrupts memory, say) is not lost: before each
// case its record is prepared, and a fatal signal writes it to OUT/crashed-case.txt with write(2)
// alone (nothing else is safe in a signal handler), then hands the signal on.
#pragma once

#include <cstdint>
#include <string>

namespace slr {

// Installs the handler for the campaign's length.
class CrashRecorder {
public:
    explicit CrashRecorder(const std::string& outDir);
    ~CrashRecorder();
    CrashRecorder(const CrashRecorder&) = delete;
    CrashRecorder& operator=(const CrashRecorder&) = delete;
    // Checking threads 0 .. count - 1.
    static void SetThreads(int count);
    static void ThisThreadChecks(int slot);
    // This thread's next case.
    // targetArgs: the --arch (and --kernel) options that select the campaign's targets.
    void Prepare(std::uint64_t seed, std::uint64_t index, int maxTriangles, const std::string& outDir,
                 const std::string& targetArgs);
};

}  // namespace slr
