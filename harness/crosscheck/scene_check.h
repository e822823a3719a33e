// SPDX-License-Identifier: MIT
// One scene of the cross-check, every comparison of it, as the report shows it.
#pragma once

#include <cstddef>
#include <string>

#include "harness/crosscheck/crosscheck.h"
#include "harness/report/report.h"
#include "harness/report/report_files.h"

namespace slr {

// The scene file at `path` (the suite's scene suiteIndex) through the reference, every SIMD target,
// the GL leg and POV-Ray (as options say), its pictures written through `files`. A scene that
// cannot be loaded or rendered is a report with its error, not an exception.
SceneReport CheckScene(const CrosscheckOptions& options, const std::string& path, std::size_t suiteIndex,
                       ReportFiles& files);

}  // namespace slr
