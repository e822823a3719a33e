// SPDX-License-Identifier: MIT
// The scalar, double-precision reference renderer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/camera.h"
#include "core/image.h"
#include "core/polygon_scan.h"
#include "core/vertex_stage.h"
#include "reference/lighting.h"
#include "reference/span.h"

namespace slr::ref {

// A surface point asking which light samples reach it.
struct ShadowQuery {
    Vec3 position{0};  // world: the shading position (shadow maps look up here)
    // The surface's true point at the sample (stencil volumes and projected masks decide
    // here): the shading position with perspective interpolation; with screen interpolation,
    // whose affine positions leave the surface, the pixel ray's point at the sample's depth.
    Vec3 surface{0};
    Vec3 normal{0, 0, 1};          // the shading normal (after any two-sided flip)
    std::uint32_t sourceTriangle;  // WorldGeometry triangle it lies on
    bool receiver = false;         // on a receiver quad (projected shadows)
    int i = 0, j = 0;              // pixel
};

// Per light sample visibility at a shaded point, in [0, 1]; the shadow techniques implement it.
class LightVisibility {
public:
    virtual ~LightVisibility() = default;
    // Fills vis[0 .. numLights) for the query.
    virtual void Evaluate(const ShadowQuery& query, double* vis) const = 0;
};
class ShadowModel;

// Everything ShadeSpan needs besides the span itself.
struct ShadingContext {
    Shading shading = Shading::kPhong;
    Interpolation interpolation = Interpolation::kPerspective;
    bool twoSided = true;          // both sides lit (Gouraud lights the vertices for both)
    bool sidePerSample = false;    // two_sided "normal": a sample's normal flipped toward the viewer
    bool backFacesFlipped = true;  // two_sided "facing": a back face shows its back (negated normals)
    LightingModel lighting;
    const std::vector<Material>* materials = nullptr;
    const CameraTransform* camera = nullptr;
    const LightVisibility* visibility = nullptr;  // null: every light fully visible
    // Gouraud with shadows (visibility set): each light sample's term is interpolated apart
    // (ScanSpan::lightStart) and scaled by its visibility per sample.
    bool gouraudLightTerms = false;
};

// The shading context of a scene for this camera and light samples (which it points to: they
// must outlive it).
ShadingContext MakeShadingContext(const Scene& scene, const CameraTransform& camera,
                                  const std::vector<LightSample>& lights);

// The varyings of a sample recovered from interpolant values (divided by q in perspective mode).
struct SampleVaryings {
    Vec3 position, normal, colour;
    double viewDepth;
    // Gouraud with shadows (only in RenderOutputs::samples): each light sample's interpolated
    // term (ExpandLights' order); colour is then the ambient term.
    std::vector<Vec3> lightColours;
};
SampleVaryings RecoverVaryings(const std::array<double, kNumInterpolants>& values, Interpolation interpolation);
// The surface point of ShadowQuery for a sample at pixel (i, j).
Vec3 SurfacePoint(const SampleVaryings& s, Interpolation interpolation, const CameraTransform& camera, int i, int j);

// The colour of one sample from its varyings: the per-pixel part of flat and Phong shading, or
// the interpolated colour for Gouraud (with shadows: the ambient term s.colour plus each light
// sample's interpolated term lightColours[l], scaled by its visibility).
Vec3 ShadeSample(const SampleVaryings& s, const ScanSpan& span, const ShadingContext& ctx, int i, int j,
                 const Vec3* lightColours = nullptr);

// Scope: depth-tests and shades samples x0 .. x1-1 of row y, walking the interpolants
// incrementally; writes colour, view depth and triangle id where the test passes (strictly
// nearer than zBuffer, which holds window depths, cleared to 1 = far).
// samples, if given, receives the varyings of every sample that passes (the harness's record
// of what the reference computed, for the SIMD error budget).
void ShadeSpan(const ScanSpan& span, const ShadingContext& ctx, Image& image, std::vector<double>& zBuffer,
               std::vector<SampleVaryings>* samples = nullptr);

// The reference's colour of triangle `tri` at the centre of pixel (i, j), whether or not the
// triangle covers that sample (its interpolants' planes extended): the "other side of the edge"
// that position-tolerant comparisons accept. Not for Gouraud with shadows (its light terms are
// other triangles': callers compare such scenes unshadowed).
Vec3 ShadeTriangleAt(const ScreenTriangle& tri, const WorldGeometry::Triangle& source, const ShadingContext& ctx,
                     int width, int height, int i, int j);

struct RenderStats {
    std::size_t screenTriangles = 0, spans = 0, samplesCovered = 0;
    std::size_t pixelsCovered = 0;  // in the final image
    std::size_t droppedDegenerate = 0;
    VertexStageStats vertex;
    PolygonStats polygons;
};

// Gouraud vertex colours: front lit with N, back with -N (only when two-sided).
void LightVertices(const WorldGeometry& world, const ShadingContext& ctx, std::vector<Vec3>* front,
                   std::vector<Vec3>* back);

// Gouraud with shadows: the vertex colours split into the ambient term and each light sample's
// diffuse + specular term (their sum is LightVertices' colour), front and back lit.
struct GouraudTerms {
    std::vector<Vec3> ambientFront, ambientBack;  // per world vertex
    std::vector<std::vector<Vec3>> front, back;   // [light sample][world vertex]
    VertexColours Ambient(bool twoSided, bool negateBackNormals) const;
    VertexColours Light(std::size_t l, bool twoSided, bool negateBackNormals) const;
};
GouraudTerms LightVertexTerms(const WorldGeometry& world, const ShadingContext& ctx);

// Each light sample's term as the vertex stage interpolates it: the stage run with that term
// as the vertex colours. The stage is deterministic, so triangle t of each list is
// `triangles[t]` with only its colour varying differing (checked: a std::logic_error if not).
std::vector<std::vector<ScreenTriangle>> LightTermTriangles(const CameraTransform& camera, const WorldGeometry& world,
                                                            Cull cull, const GouraudTerms& terms, bool twoSided,
                                                            bool negateBackNormals,
                                                            const std::vector<ScreenTriangle>& triangles);

// What a render can hand back besides the image.
struct RenderOutputs {
    RenderStats stats;
    std::vector<ScreenTriangle> triangles;  // the vertex stage's output; Image::triangle indexes it
    std::vector<ScreenPolygon> polygons;    // per world polygon: scanned, or why its fan is drawn
    std::vector<SampleVaryings> samples;    // per pixel, where covered (only if wantSamples)
    bool wantSamples = false;
    // Gouraud with shadows: each light sample's screen triangles (LightTermTriangles).
    std::vector<std::vector<ScreenTriangle>> lightTriangles;
    std::shared_ptr<const ShadowModel> shadows;  // the scene's shadow model, if it has shadows
};

// Renders a validated scene, with its shadows (render.shadows) unless `visibility` overrides them.
Image Render(const Scene& scene, RenderOutputs* outputs = nullptr, const LightVisibility* visibility = nullptr);

}  // namespace slr::ref
