// SPDX-License-Identifier: MIT
#include "oracle/verdict.h"

#include <algorithm>

namespace slr {

void FuzzStats::Add(const FuzzStats& o) {
    cases += o.cases, failures += o.failures, covered += o.covered;
    colourAmbiguous += o.colourAmbiguous, depthAmbiguous += o.depthAmbiguous, shadowAmbiguous += o.shadowAmbiguous;
    shadowFlips += o.shadowFlips, lightingFlips += o.lightingFlips,
        mostShadowFlipsInCase = std::max(mostShadowFlipsInCase, o.mostShadowFlipsInCase);
    metamorphicAmbiguous += o.metamorphicAmbiguous, metamorphicSkipped += o.metamorphicSkipped;
    twoThreadCases += o.twoThreadCases, twoThreadHelperCases += o.twoThreadHelperCases;
    depthDecidedByKernel += o.depthDecidedByKernel, depthKernelTies += o.depthKernelTies;
    stencilDecided += o.stencilDecided;
    rgba8Frames += o.rgba8Frames, multiTileCases += o.multiTileCases, closedMeshCases += o.closedMeshCases;
    sharedStageVertices += o.sharedStageVertices, sharedStageTriangles += o.sharedStageTriangles;
    sharedStageAmbiguous += o.sharedStageAmbiguous, frontEndTriangles += o.frontEndTriangles;
    sharedStageNormals += o.sharedStageNormals;
    sharedStageExactCounts += o.sharedStageExactCounts;
    for (const auto& [method, n] : o.shadowCases) shadowCases[method] += n;
    for (const auto& [what, n] : o.polygons) polygons[what] += n;
    for (const auto& [what, n] : o.gl) gl[what] += n;
    for (const auto& [target, worst] : o.maxErrorOverBound) {
        auto [it, fresh] = maxErrorOverBound.emplace(target, worst);
        if (!fresh) it->second = std::max(it->second, worst);
    }
}

}  // namespace slr
