// SPDX-License-Identifier: MIT
// POV-Ray 3.7 as the external oracle: scene export (docs/design.md section 5) and a guarded runner.
#pragma once

#include <string>
#include <vector>

#include "core/geometry.h"
#include "core/scene.h"
#include "harness/io/image_io.h"

namespace slr {

// Why a scene cannot be compared with POV-Ray pixel for pixel (empty: it can). Each entry names
// the scene key and the POV-Ray limitation, e.g. "render.interpolation: 'screen' ...".
std::vector<std::string> PovIncompatibilities(const Scene& scene);

// The .pov text of a scene: linear 16-bit output settings, a pixel-centre camera from explicit
// vectors, slr's own world-space triangles as one mesh2 per object, the textbook finish
// mapping, attenuation as fade, area lights as point-light grids, Gouraud as interpolated
// vertex colours. channel = -1 exports every channel; 0..2 exports the highlight coefficient
// of that channel only (POV-Ray's highlight is colourless, so an RGB ks takes three renders).
// Throws InputError for a scene PovIncompatibilities rejects with a hard error (a zero kd
// channel under a non-zero ka channel cannot be expressed).
std::string ExportPov(const Scene& scene, int channel = -1);

// Where the export puts a directional light: a parallel light_source beyond every object,
// at the world's bounding-sphere centre + toLight (4 radius + 10).
Vec3 PovParallelLightPosition(const WorldGeometry& world, const LightSample& light);

// Whether a scene needs one render per channel (a non-grey ks somewhere).
bool NeedsPerChannelRenders(const Scene& scene);

struct PovRunOptions {
    std::string executable = "povray";
    double timeoutSeconds = 300;
};

// Renders .pov text with POV-Ray: argv exec (no shell), in a private temporary directory that
// is removed afterwards, stderr captured, killed on timeout. Returns the 16-bit linear image.
// A missing binary, a parse error, a crash, a timeout or a missing output each throw
// InputError with one line; nothing is left behind.
RgbImage RunPovRay(const std::string& pov, int width, int height, const PovRunOptions& options = {});

// Export + run, merging per-channel renders when needed.
RgbImage RenderWithPovRay(const Scene& scene, const PovRunOptions& options = {}, std::string* povText = nullptr);

}  // namespace slr
