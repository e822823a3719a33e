// SPDX-License-Identifier: MIT
// The static HTML report of a cross-check: a summary table and the evidence images.
#pragma once

#include <string>
#include <vector>

#include "harness/image_compare.h"
#include "simd/error_budget.h"

namespace slr {

struct TargetReport {
    std::string target, status;  // "pass", "FAIL", "skipped: ..."
    bool passed = false;
    double ms = 0;
    simd::Agreement agreement;
    std::string ratioImage;  // |simd - reference| / bound heat map
};

struct SceneReport {
    std::string name, path, settings, error;
    int width = 0, height = 0;
    std::size_t triangles = 0;
    double referenceMs = 0, povMs = 0;
    std::string referenceImage, povImage, povDiffImage, povStatus, povEdgeRule;
    CompareResult pov;
    std::size_t povShadowEdges = 0;  // POV-Ray edge pixels for a shadow boundary alone
    // Shadowed scenes: the scene's method against POV-Ray's shadow rule (ShadowMaskAgreement).
    std::string shadowMaskStatus, shadowMasks;  // status: "", "pass" or "FAIL"
    std::vector<TargetReport> targets;

    bool Passed() const;
};

// A section of extra results (e.g. the fuzz campaign), as pre-formatted lines.
struct ReportSection {
    std::string title;
    bool passed = true;
    std::vector<std::string> lines;
    std::vector<std::pair<std::string, std::string>> links;  // text, relative href
};

struct Report {
    std::string title;
    std::vector<std::string> targets;
    std::vector<SceneReport> scenes;
    std::vector<ReportSection> sections;
    bool Passed() const;
};

// Writes dir/index.html (self-contained: inline CSS, relative image links).
void WriteReport(const Report& report, const std::string& dir);

}  // namespace slr
