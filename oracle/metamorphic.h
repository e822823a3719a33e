// SPDX-License-Identifier: MIT
// The metamorphic oracles of the reference: a scene split into two objects renders the same; the
// triangles reversed change only the winners of depth ties; the scene, camera and lights moved
// together change only rounding (kTranslationBound). Each renders its variant with the reference.
#pragma once

#include "core/image.h"
#include "core/scene.h"
#include "oracle/verdict.h"
#include "reference/renderer.h"

namespace slr {

// Check `which` (Metamorphic 0-2) of the scene whose reference frame and outputs are given.
FuzzFailure MetamorphicCheck(const Scene& scene, const Image& reference, const ref::RenderOutputs& out, int which,
                             FuzzStats* stats);

}  // namespace slr
