// SPDX-License-Identifier: MIT
// `--kernel LIB.so`: a span kernel that slr did not write, loaded through the C ABI
// (include/slr/kernel_abi.h) and added to the target list, where every renderer, oracle,
// reducer, report and benchmark takes it like one of slr's own targets.
#pragma once

#include <string>
#include <vector>

#include "simd/dispatch.h"

namespace slr::simd {

// Loads the library (dlopen), checks its ABI version and resolves every target's shade
// entry, then adds its targets to Targets() as "NAME:TARGET" (NAME the library's own name for
// its kernel), after slr's own. Returns them, best first. Throws InputError-like
// std::runtime_error with one line naming the library and what is wrong: it cannot be
// loaded, has no slr_kernel_describe, was built for another ABI version, names no targets,
// a target without name or with a name twice, or a missing shade entry.
// Not thread safe: load before making renderers. A library is loaded once however often
// it is named; it stays loaded until the process ends.
std::vector<Target> LoadKernelLibrary(const std::string& path);

// The targets of loaded libraries this CPU runs (as the libraries say), best first.
std::vector<Target> LibraryTargets();

}  // namespace slr::simd
