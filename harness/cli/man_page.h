// SPDX-License-Identifier: MIT
// `slr help --man`: the manual page (roff, section 1) made from the command line's own
// definitions, so that it says what `slr SUBCOMMAND --help` says; the build writes it and
// `cmake --install` installs it as share/man/man1/slr.1.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace slr {

std::string ManPage(const CLI::App& app, const std::string& versionLine);

}  // namespace slr
