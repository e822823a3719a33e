// SPDX-License-Identifier: MIT
// The performance workloads of benchmarks/README.md, as slr scenes: the llvmpipe peer's
// full-screen quad and UV spheres (same tessellation, same lights and shading), and the cow.
#pragma once

#include <string>

#include "core/scene.h"

namespace slr::bench {

// kPhong1Shadow: Phong-1 with a shadow map of the light (1024 texels a side, no PCF, bias
// 0.002: the peer's lookup; slr's map is a cube, since the light is a point light, built when
// the renderer is made, as the peer's texture is before its frames). kPhong1Volume: Phong-1
// with stencil shadow volumes (depth pass, volume pass, shading of the winners, per frame).
enum class Shader { kGouraud, kPhong1, kPhong1Shadow, kPhong1Volume, kPhong4 };
const char* Name(Shader s);

// 1024x1024, orthographic, back faces culled, Blinn exponent 32, Ia*ka = 0.1, kd (.7,.5,.3),
// ks .4, lights at (2,2,3) (-2,1,3) (0,-2,3) (1,0,4), as peers/llvmpipe/lpbench.cpp.
Scene PeerQuad(Shader shader);
// The same quad as one polygon (render.polygons "scan": the polygon path's spans).
Scene PeerQuadPolygon(Shader shader);
// The peer's sphere(stacks, slices): (stacks+1)(slices+1) vertices with a duplicated seam and
// 2*stacks*slices triangles including the degenerate ones at the poles (slr drops those),
// radius 1 scaled to fill 0.98 of the viewport. quads: the cells off the poles' rows as
// scanned quadrilaterals (the same samples; the polygon path's set-up and spans).
Scene PeerSphere(int stacks, int slices, Shader shader, bool quads = false);
// scenes/cow_{gouraud,phong}.json at 1920x1080 (Phong-4 adds the peer's other lights).
Scene Cow1080p(Shader shader, const std::string& sourceDir);

// Distinct pixels covered by the scene's exact coverage (reference/raster.h), for asserting
// that a benchmark shaded what it should.
std::size_t ExactCoveredPixels(const Scene& scene);

}  // namespace slr::bench
