// SPDX-License-Identifier: MIT
// --kernel LIB.so for the benchmarks: a kernel library of slr's C ABI (include/slr/kernel_abi.h)
// whose targets are timed beside slr's own in the same run (their names: NAME:TARGET).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "simd/kernel_library.h"

namespace slr::bench {

// Loads every --kernel LIB / --kernel=LIB and removes them from argv (before Google
// Benchmark parses the rest); a library that cannot be loaded ends the program with its error.
inline void LoadKernelOptions(int& argc, char** argv) {
    int kept = 1;
    for (int i = 1; i < argc; ++i) {
        const char* path = nullptr;
        if (std::strcmp(argv[i], "--kernel") == 0 && i + 1 < argc)
            path = argv[++i];
        else if (std::strncmp(argv[i], "--kernel=", 9) == 0)
            path = argv[i] + 9;
        if (path == nullptr) {
            argv[kept++] = argv[i];
            continue;
        }
        try {
            simd::LoadKernelLibrary(path);
        } catch (const std::runtime_error& e) {
            std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
            std::exit(2);
        }
    }
    argc = kept;
}

}  // namespace slr::bench
