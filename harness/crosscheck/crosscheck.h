// SPDX-License-Identifier: MIT
// `slr crosscheck`, the main job: every renderer on every scene, compared, with an HTML report.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/vertex_stage.h"
#include "harness/io/image_compare.h"
#include "harness/povray/povray.h"
#include "simd/renderer.h"

namespace slr {

struct CrosscheckOptions {
    // Scene files, folders of them and @lists (ExpandSceneSuite); empty: the bundled suite.
    std::vector<std::string> scenes;
    int shard = 0, shards = 1;  // this run checks the suite's scenes i with i % shards == shard
    std::string reportDir = "report";
    bool povray = true;
    PovRunOptions pov;
    double fuzzSeconds = 20;               // the short fuzz campaign; 0 skips it
    std::string benchmarks = "out/bench";  // benchmarks/run.sh's output: linked from the report if there
    simd::Renderer::Stages faults;         // planted in the SIMD renderer (to see the report catch them)
    unsigned fuzzSeed = 1;
    bool gl = true;                    // hold coverage to Mesa's llvmpipe (harness/gl/gl_raster.h)
    bool exr = false;                  // also keep each reference as a float EXR (NAME_reference.exr)
    std::string junit;                 // also write the verdicts as JUnit XML here (harness/report/junit.h)
    std::vector<std::string> kernels;  // the --kernel libraries loaded (for the repro commands)
};

// The POV-Ray comparison of one scene: the reference (16-bit) against POV-Ray's render, edge
// pixels (next to another triangle or the background) allowed either side of the edge.
// With shadows, the reference is shaded under POV-Ray's shadow rule (harness/povray/pov_shadows.h), and
// pixels within POV-Ray's float reach of a shadow boundary are edge pixels too (counted apart).
struct PovAgreement {
    CompareResult result;
    RgbImage pov, diff;
    std::string povText;
    std::size_t shadowEdgePixels = 0;  // edge pixels for a shadow boundary alone
};
// reference and triangles: the reference renderer's image of the scene and its vertex stage output.
// The scanned frame against its fans' frame: where they differ (the direction of interpolation,
// the textbook's third weakness), as a note and a picture of |scan - fan| written to `picture`.
std::string ScanVersusFan(const Image& scanned, const Image& fan, std::size_t polygons, const std::string& picture);
PovAgreement CompareWithPovRay(const Scene& scene, const Image& reference, const std::vector<ScreenTriangle>& triangles,
                               const PovRunOptions& options);

// Returns the exit status: 0 all passed, 1 something failed. Progress goes to stderr. Besides
// REPORT/index.html, REPORT/summary.json holds every scene's results (report.h's ToJson), the
// shard and the scenes it was given, rewritten atomically after each scene ("complete" at the
// end), so that `slr merge` can combine shards and tell a shard that stopped early.
int RunCrosscheck(const CrosscheckOptions& options);

// The bundled scene files: ./scenes if it exists, else the source tree's.
std::vector<std::string> BundledScenes();

// The suite named by scene files, folders and lists: files as given, each folder's *.json
// sorted by name, @LIST a file naming one file or folder per line (relative to the list's
// folder; blank lines and # comments skipped), for suites too long for a command line. A path
// that is none of these throws InputError.
std::vector<std::string> ExpandSceneSuite(const std::vector<std::string>& paths);

}  // namespace slr
