// SPDX-License-Identifier: MIT
// The `slr` command line (README.md): exit 0 pass, 1 a comparison failed, 2 bad input or usage.
#pragma once

namespace slr {

int RunCommandLine(int argc, char** argv);

}  // namespace slr
