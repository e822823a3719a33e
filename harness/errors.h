// SPDX-License-Identifier: MIT
// The error every bad input becomes: one line naming what is wrong; the CLI exits with 2.
#pragma once

#include <stdexcept>
#include <string>

namespace slr {

// Bad input: a malformed scene or mesh, a missing file, an invalid option, a failing POV-Ray.
// what() is one line: "<JSON path or file:line>: <reason>".
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace slr
