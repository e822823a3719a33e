// SPDX-License-Identifier: MIT
// What the oracles of one fuzz case conclude: the first failure (or none), and the counts of
// what they checked and what they could not decide, summed over a campaign.
#pragma once

#include <cstddef>
#include <map>
#include <string>

namespace slr {

// The metamorphic checks; a campaign runs one per case in rotation (case index % 3).
enum class Metamorphic { kSplit = 0, kReorder = 1, kTranslate = 2, kAll = 3 };

// What one case's oracles found: empty kind = passed.
struct FuzzFailure {
    std::string kind;                       // e.g. "colour beyond its bound", "split objects differ"
    std::string target;                     // SIMD target, or "reference" for metamorphic checks
    std::string detail;                     // pixel, channel, both values, bound
    Metamorphic check = Metamorphic::kAll;  // the metamorphic check that ran
    std::string Signature() const { return kind + " / " + target; }
    bool Failed() const { return !kind.empty(); }
};

// FuzzStats::shadowCases' count of the shadowed cases with Gouraud shading.
inline constexpr const char* kGouraudShadowCases = "gouraud";

struct FuzzStats {
    std::size_t cases = 0, failures = 0, covered = 0, colourAmbiguous = 0, depthAmbiguous = 0, shadowAmbiguous = 0,
                metamorphicAmbiguous = 0, metamorphicSkipped = 0, twoThreadCases = 0;
    // Decision flips (simd::Agreement::shadowFlips, lightingFlips) over every target, and the
    // most shadow flips in one case on one target.
    std::size_t shadowFlips = 0, mostShadowFlipsInCase = 0, lightingFlips = 0;
    // Depth-test outcomes the reference's exact depths could not decide, decided by the SIMD
    // kernel's own depths (the nearer wins; at equal float depths the earlier triangle), and
    // how many of those were exact float ties.
    std::size_t depthDecidedByKernel = 0, depthKernelTies = 0;
    // Shadow-ambiguous samples of volume scenes checked under the renderer's own stencil decisions.
    std::size_t stencilDecided = 0;
    std::size_t rgba8Frames = 0;     // RGBA8 frames checked against the float frame quantised
    std::size_t multiTileCases = 0;  // cases whose frame has more than one tile
    std::size_t closedMeshCases = 0;
    // The shared stage against the independent projection (shared_stage_check.h).
    std::size_t sharedStageVertices = 0, sharedStageTriangles = 0, sharedStageAmbiguous = 0;
    std::size_t sharedStageExactCounts = 0;  // cases whose dropped-triangle counts it predicted exactly
    std::size_t sharedStageNormals = 0;      // vertex normals checked against their faces
    // Screen triangles of the vectorised front end compared bit for bit with the shared scalar
    // stage's and set-up (oracle/front_end_check.h), every target and frame.
    std::size_t frontEndTriangles = 0;
    // Two-thread frames in which the pool's helper thread drew at all (on a busy machine the
    // caller may draw the whole frame).
    std::size_t twoThreadHelperCases = 0;
    std::map<std::string, std::size_t> shadowCases;  // by render.shadows.method, and kGouraudShadowCases
    // Polygon cases: scanned polygons, those drawn as fans and why, the polygon oracles' counts.
    std::map<std::string, std::size_t> polygons;
    std::map<std::string, double> maxErrorOverBound;  // per target
    // The GL leg (--gl): cases, samples compared, depth ties and samples of triangles beyond
    // GL's range (counted, not compared).
    std::map<std::string, std::size_t> gl;

    void Add(const FuzzStats& other);  // counts add up, maxima are taken
};

}  // namespace slr
