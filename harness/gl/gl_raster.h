// SPDX-License-Identifier: MIT
// A second external oracle: Mesa's llvmpipe, a conformant OpenGL rasterizer, drawing the very
// screen triangles the reference rasterises (their snapped Fixed.8 vertices), so that its
// coverage can be held to slr's sample by sample (docs/design.md, "The GL leg").
//
// The conventions that make the two coincide:
// - Window coordinates are slr's pixels unchanged: x_ndc = x / (V/2), y_ndc = y / (V/2) with a
//   V x V viewport (V a power of two, at most GL_MAX_VIEWPORT_DIMS) whose origin is (-V/2, -V/2),
//   so every multiple of 1/256 px below V/2 maps to NDC and back exactly in float32, and
//   llvmpipe snaps it to its own 8 subpixel bits unchanged.
// - y is not mirrored: slr's row j is GL's window row j. GL's rows run bottom-up, so the image in
//   the framebuffer is upside down, but llvmpipe's top-left rule is then applied in slr's own
//   y-down frame, which is slr's rule (a mirrored draw makes it a bottom-left rule). The rows are
//   read back in the same order, row j of the read-back is slr's row j.
// - Samples: single-sampled, at pixel centres (i + 1/2, j + 1/2), slr's 256 i + 128.
// - No clipping by GL: a triangle with a vertex at or beyond V/2 - 1 px from the origin would be
//   clipped by llvmpipe in float32 (it has no guard band), so it is not drawn, and the samples
//   the reference gives it are not compared (counted). Nor is one reaching beyond 2048 px:
//   llvmpipe was seen to miss most samples of a triangle 4400 px long (the reason not known).
// - Depth: window depth z in [0, 1] (glClipControl's zero-to-one depth), a 32-bit float depth
//   buffer, GL_LESS: the earlier triangle keeps a sample at a tie, as in slr. Triangles are drawn
//   in slr's order, one draw call.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/scene.h"
#include "core/vertex_stage.h"
#include "harness/io/image_io.h"

namespace slr {

// One frame's comparison with the reference.
struct GlComparison {
    bool ran = false;
    std::string skipped;  // why not, when it did not run
    std::size_t samplesCompared = 0;
    // Samples whose winner differs only by a depth order within float reach of a tie (counted,
    // not compared): no fill rule tells the two apart there (the sample is in both closed
    // triangles and not on an edge they share in opposite directions) and their depths there
    // lie within the tolerance (GlDepthTolerance).
    std::size_t ties = 0;
    std::size_t excludedTriangles = 0, excludedSamples = 0;  // beyond GL's unclipped range
    // Differences: coverage (one of the two has no triangle there), winner (another triangle,
    // outside a tie), and depth (the same triangle, its stored depth beyond the tolerance).
    std::size_t coverageDiffers = 0, winnerDiffers = 0, depthDiffers = 0;
    // Gouraud frames: llvmpipe's interpolated vertex colour where the winners agree, within
    // GlColourBound of the reference's.
    std::size_t colourCompared = 0, colourDiffers = 0;
    double maxColourErrorOverBound = 0;
    std::vector<std::size_t> differingPixels, tiePixels, excludedPixels;
    std::string firstDifference;  // "pixel (x, y): ..."
    double maxDepthErrorOverTolerance = 0;
    std::string renderer;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

    std::size_t Differing() const { return coverageDiffers + winnerDiffers + depthDiffers + colourDiffers; }
    bool Passed() const { return ran && Differing() == 0; }
    std::string Summary() const;
};

// The float32 reach of llvmpipe's depth for triangle t at the sample (i, j), in window depth. What
// it assumes: llvmpipe sets up the plane z = a0 + dzdx x + dzdy y (a0 at the window's origin) from
// the float vertex depths and steps it across its tiles, each operation rounding at the
// magnitudes involved (|z0|, |dzdx| (|x0| + |x|), |dzdy| (|y0| + |y|), the coefficients' own
// error included). How many roundings is stated, not derived from llvmpipe's code: 256 of those
// magnitudes. Fuzz cases needed 30 and 64.4 (a sliver); docs/design.md has the measurements.
double GlDepthTolerance(const ScreenTriangle& t, int i, int j);
// The window depth of triangle t at the sample (i, j) over its snapped vertices (what GL draws),
// in double.
double SnappedDepthAt(const ScreenTriangle& t, int i, int j);

// How a frame's colours are compared: only Gouraud's are llvmpipe's to interpolate (the vertex
// colours, varyings kVaryingColour..+2, screen-linear or, with perspective interpolation, as
// colour q and q divided per sample). Flat and Phong light every sample: no vertex colour.
struct GlColours {
    bool compare = false;      // a Gouraud frame, without scanned polygons (their rows are the scan's)
    bool perspective = false;  // render.interpolation perspective
};
// A scene's frame as the reference rendered it (stats: its polygon counts).
GlColours GlColoursOf(const Scene& scene, std::size_t scannedPolygons);

// The bound on |GL's colour - the reference's| at the sample for triangle t, channel c: what
// it assumes is GlDepthTolerance's model, for the planes of colour q and of q, their quotient's
// rounding, and the difference between interpolating over the snapped corners (GL) and over
// the exact ones (the reference, unless snappedInterpolation).
double GlColourBound(const ScreenTriangle& t, int i, int j, int c, bool perspective, double referenceColour);

// The report's layer of a comparison: red where the two differ, yellow at excluded depth ties,
// blue where a triangle beyond GL's range was not compared, the reference's coverage dim grey.
RgbImage GlDifferenceMap(const GlComparison& comparison, const Image& reference);

class GlRasterizer {
public:
    // The process's rasterizer: one EGL context on Mesa's llvmpipe (surfaceless), made on first
    // use and kept; calls are serialised. Null, with *why, where EGL, the driver or llvmpipe is
    // missing, or GL_RENDERER names another driver.
    static GlRasterizer* Get(std::string* why);
    virtual ~GlRasterizer() = default;
    virtual std::string Renderer() const = 0;
    // triangles: the reference's screen triangles (their index is the id); reference: its frame.
    virtual GlComparison Compare(const std::vector<ScreenTriangle>& triangles, const Image& reference,
                                 const GlColours& colours = {}) = 0;
};

}  // namespace slr
