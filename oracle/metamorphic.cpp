// SPDX-License-Identifier: MIT
#include "oracle/metamorphic.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "core/geometry.h"
#include "reference/scanline.h"
#include "reference/shadows.h"

namespace slr {

namespace {

// Objects whose normals do not depend on their neighbours within the object (so that
// splitting or reordering them changes no normal).
bool LocalNormals(const Object& o) { return o.normals == NormalMode::kFile || o.normals == NormalMode::kFace; }

// Metamorphic bound for the double-precision reference under a translation of everything by
// t = (0.5, -0.25, 0.75), for scenes whose world coordinates stay within 10 units and whose
// triangles need no clipping (others are skipped and counted: clipping at the near plane lets
// perspective division amplify rounding by the triangle's depth ratio). Positions then move by
// their rounding, < 16 * 2^-53 * (|t| + 10) < 2e-14; a colour's relative sensitivity to position
// is below ~5e4 (n <= 2000 times gradients of 1/r over distances >= 0.1): < 1e-9 relative.
constexpr double kTranslationBound = 1e-9;
constexpr double kTranslationMaxCoordinate = 10;

// Whether the reference's shadow decision at pixel index k is within rounding of flipping for
// some light sample: its segment test within kTranslationShadowReach of an occluder's edge or
// plane. The translation moves points by their rounding, < 2e-14 (above), and moves the
// reference's touching distance kTouchingDistance (|p| + 1) by up to kTouchingDistance |t|
// < 1e-9 (|t| < 0.94): a surface between the two distances is ignored in one scene and not
// in the other. The reach covers the larger distance, 1e-9 (|p| + 1 + |t|) < 1.93e-8 with
// |p| <= sqrt(3) 10, and leaves 1e6 times the points' rounding.
constexpr double kTranslationShadowReach = 2e-8;
static_assert(kTranslationShadowReach >= ref::kTouchingDistance * (17.33 + 1 + 0.94));
bool ShadowAmbiguousAt(const Scene& scene, const ref::RenderOutputs& out, const WorldGeometry& world, std::uint32_t id,
                       std::size_t k) {
    if (!out.shadows || out.samples.empty() || id == kNoTriangle) return false;
    const int i = int(k % std::size_t(scene.width)), j = int(k / std::size_t(scene.width));
    const CameraTransform camera = MakeCameraTransform(scene.camera, scene.width, scene.height);
    const ref::SampleVaryings& s = out.samples[k];
    // The shading normal as ref::ShadeSample makes it (face or interpolated, flipped to the viewer).
    const auto& source = world.triangles[out.triangles[id].source];
    Vec3 normal = out.triangles[id].backFacing && FlipsBackFaces(scene.render) ? -source.faceNormal : source.faceNormal;
    if (scene.render.shading == Shading::kPhong && glm::length(s.normal) > 0) normal = glm::normalize(s.normal);
    if (FlipsPerSample(scene.render) && glm::dot(normal, camera.ViewVector(s.position)) < 0) normal = -normal;
    const ref::ShadowQuery query{s.position,
                                 ref::SurfacePoint(s, scene.render.interpolation, camera, i, j),
                                 normal,
                                 out.triangles[id].source,
                                 source.receiver,
                                 i,
                                 j};
    const std::size_t lights = ExpandLights(scene.lights).size();
    std::vector<double> vis(lights), ambiguity(lights);
    out.shadows->EvaluateWithAmbiguity(query, kTranslationShadowReach, vis.data(), ambiguity.data());
    return std::any_of(ambiguity.begin(), ambiguity.end(), [](double a) { return a > 0; });
}

// A scene split into two objects renders identically (same triangles, same order).
FuzzFailure CheckSplit(const Scene& scene, const Image& reference) {
    FuzzFailure f;
    f.target = "reference";
    Scene split = scene;
    split.objects.clear();
    bool didSplit = false;
    for (const Object& o : scene.objects) {
        const auto faces = MeshFaces(o.mesh);  // (a polygon stays whole)
        if (!didSplit && LocalNormals(o) && faces.size() >= 2 && o.transform == Mat4(1.0)) {
            Object a = o, b = o;
            const std::size_t half = faces.size() / 2;
            SetMeshFaces(a.mesh, {faces.begin(), faces.begin() + std::ptrdiff_t(half)});
            SetMeshFaces(b.mesh, {faces.begin() + std::ptrdiff_t(half), faces.end()});
            split.objects.push_back(a);
            split.objects.push_back(b);
            didSplit = true;
        } else {
            split.objects.push_back(o);
        }
    }
    if (!didSplit) return f;
    const Image img = ref::Render(split);
    for (std::size_t i = 0; i < img.rgb.size(); ++i)
        if (img.rgb[i] != reference.rgb[i] || img.triangle[i / 3] != reference.triangle[i / 3]) {
            f.kind = "split objects render differently";
            f.detail = "pixel index " + std::to_string(i / 3);
            return f;
        }
    return f;
}

// Reversing the triangle order changes nothing but the winners of depth ties.
FuzzFailure CheckReorder(const Scene& scene, const Image& reference, const ref::RenderOutputs& out, FuzzStats* stats) {
    FuzzFailure f;
    f.target = "reference";
    Scene reversed = scene;
    std::reverse(reversed.objects.begin(), reversed.objects.end());
    for (Object& o : reversed.objects)
        if (LocalNormals(o)) {
            auto faces = MeshFaces(o.mesh);
            std::reverse(faces.begin(), faces.end());
            SetMeshFaces(o.mesh, faces);
        }
    ref::RenderOutputs rout;
    const Image img = ref::Render(reversed, &rout);
    for (int j = 0; j < scene.height; ++j)
        for (int i = 0; i < scene.width; ++i) {
            const std::size_t k = reference.Index(i, j);
            const bool c1 = reference.triangle[k] != kNoTriangle, c2 = img.triangle[k] != kNoTriangle;
            if (c1 != c2) {
                f.kind = "reordered triangles change coverage";
                f.detail = "pixel (" + std::to_string(i) + "," + std::to_string(j) + ")";
                return f;
            }
            if (!c1) continue;
            const double d1 = reference.depth[k], d2 = img.depth[k];
            if (std::abs(d1 - d2) > 1e-9 * d1 || glm::length(reference.Colour(i, j) - img.Colour(i, j)) > 1e-9) {
                // A tie: the two winners' exact window depths at the sample coincide.
                const double z1 = ref::ScanlineWalker(out.triangles[reference.triangle[k]], Interpolation::kScreen,
                                                      scene.width, scene.height)
                                      .DirectValue(kInterpZWin, i, j);
                const double z2 = ref::ScanlineWalker(rout.triangles[img.triangle[k]], Interpolation::kScreen,
                                                      scene.width, scene.height)
                                      .DirectValue(kInterpZWin, i, j);
                if (std::abs(z1 - z2) <= 1e-12) {
                    if (stats) ++stats->metamorphicAmbiguous;
                    continue;
                }
                f.kind = "reordered triangles change a non-tied pixel";
                f.detail = "pixel (" + std::to_string(i) + "," + std::to_string(j) + ")";
                return f;
            }
        }
    return f;
}

// Moving the camera, the lights and the scene together changes only rounding.
FuzzFailure CheckTranslate(const Scene& scene, const Image& reference, const ref::RenderOutputs& out,
                           FuzzStats* stats) {
    FuzzFailure f;
    f.target = "reference";
    const WorldGeometry world = BuildWorldGeometry(scene);
    // Shadow maps store float depths, whose rounding a translation changes: a lookup at
    // its threshold may flip (the map comparison checks them against float reach instead).
    bool applies = out.stats.vertex.clippedNear == 0 && out.stats.vertex.clippedGuard == 0 &&
                   scene.render.shadows.method != ShadowMethod::kMap;
    for (const Vec3& p : world.positions)
        applies &= std::abs(p.x) <= kTranslationMaxCoordinate && std::abs(p.y) <= kTranslationMaxCoordinate &&
                   std::abs(p.z) <= kTranslationMaxCoordinate;
    if (!applies) {
        if (stats) ++stats->metamorphicSkipped;
        return f;
    }
    const Vec3 t(0.5, -0.25, 0.75);
    Scene moved = scene;
    moved.camera.eye += t;
    moved.camera.target += t;
    for (Light& l : moved.lights) l.position += t, l.center += t;
    for (Object& o : moved.objects) o.transform = glm::translate(Mat4(1.0), t) * o.transform;
    ref::RenderOutputs mout;
    const Image img = ref::Render(moved, &mout);
    // Coverage follows the snapped vertices: the translation moves a projection by rounding
    // alone, so a vertex may snap one grid step the other way (then the case is skipped,
    // counted) but never further; a triangle at a decision's edge (degenerate, culled, off
    // screen within rounding) may come or go (skipped, counted).
    bool sameSnap = mout.triangles.size() == out.triangles.size();
    // A triangle seen edge-on may face the other way after the translation, its corners
    // then in the other order: only where a grid step of each vertex (the most rounding
    // moves one) can take its snapped area through 0.
    for (std::size_t i = 0; sameSnap && i < out.triangles.size(); ++i) {
        if (out.triangles[i].backFacing == mout.triangles[i].backFacing) continue;
        const auto& v = out.triangles[i].v;
        const std::int64_t area2 = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[2].x - v[0].x) * (v[1].y - v[0].y);
        std::int64_t reach = 0;  // |d area2| for one grid step of every vertex
        for (int k = 0; k < 3; ++k)
            reach += std::abs(v[(k + 1) % 3].x - v[(k + 2) % 3].x) + std::abs(v[(k + 1) % 3].y - v[(k + 2) % 3].y);
        if (std::abs(area2) > reach) {
            f.kind = "translated scene projects elsewhere";
            f.detail = "screen triangle " + std::to_string(i) + " faces the other way";
            return f;
        }
        sameSnap = false;
    }
    for (std::size_t i = 0; sameSnap && i < out.triangles.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            const std::int64_t dx = out.triangles[i].v[k].x - mout.triangles[i].v[k].x,
                               dy = out.triangles[i].v[k].y - mout.triangles[i].v[k].y;
            if (std::abs(dx) > 1 || std::abs(dy) > 1) {
                f.kind = "translated scene projects elsewhere";
                f.detail = "screen triangle " + std::to_string(i) + " vertex " + std::to_string(k) + " moved by (" +
                           std::to_string(dx) + ", " + std::to_string(dy) + ")/256 px";
                return f;
            }
            sameSnap &= dx == 0 && dy == 0;
        }
    if (!sameSnap) {
        if (stats) ++stats->metamorphicAmbiguous;
        return f;
    }
    for (std::size_t k = 0; k < img.triangle.size(); ++k) {
        if (img.triangle[k] != reference.triangle[k]) {
            // Same snapped triangles: only a depth tie can change the winner.
            if (stats) ++stats->metamorphicAmbiguous;
            continue;
        }
        for (int c = 0; c < 3; ++c)
            if (std::abs(img.rgb[3 * k + c] - reference.rgb[3 * k + c]) >
                kTranslationBound * std::max(1.0, std::abs(reference.rgb[3 * k + c]))) {
                // A shadow decision within rounding of flipping (an occluder's edge or plane
                // through the point, e.g. a coincident triangle's) may flip: counted.
                if (ShadowAmbiguousAt(scene, out, world, reference.triangle[k], k)) {
                    if (stats) ++stats->metamorphicAmbiguous;
                    break;
                }
                f.kind = "translated scene differs beyond rounding";
                f.detail = "pixel index " + std::to_string(k) + " channel " + std::to_string(c);
                return f;
            }
    }
    return f;
}

}  // namespace

FuzzFailure MetamorphicCheck(const Scene& scene, const Image& reference, const ref::RenderOutputs& out, int which,
                             FuzzStats* stats) {
    if (which == 0) return CheckSplit(scene, reference);
    if (which == 1) return CheckReorder(scene, reference, out, stats);
    return CheckTranslate(scene, reference, out, stats);
}

}  // namespace slr
