// SPDX-License-Identifier: MIT
// `slr crosscheck`, the main job: every renderer on every scene, compared, with an HTML report.
#pragma once

#include <string>
#include <vector>

#include "harness/povray.h"

namespace slr {

struct CrosscheckOptions {
    std::vector<std::string> scenes;  // empty: the bundled suite (scenes/*.json)
    std::string reportDir = "report";
    bool povray = true;
    PovRunOptions pov;
    double fuzzSeconds = 20;  // the short fuzz campaign; 0 skips it
    unsigned fuzzSeed = 1;
};

// Returns the exit status: 0 all passed, 1 something failed. Progress goes to stderr.
int RunCrosscheck(const CrosscheckOptions& options);

// The bundled scene files: ./scenes if it exists, else the source tree's.
std::vector<std::string> BundledScenes();

}  // namespace slr
