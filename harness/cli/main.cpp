// SPDX-License-Identifier: MIT
// Entry point of the `slr` executable.
#include "harness/cli/cli.h"

int main(int argc, char** argv) { return slr::RunCommandLine(argc, argv); }
