// SPDX-License-Identifier: MIT
// Transform, clipping in homogeneous space, projection and snapping.
#include "reference/vertex_stage.h"

#include <algorithm>
#include <cmath>

namespace slr {
namespace {

// A vertex during clipping: everything in it is linear along an edge in clip space.
struct ClipVertex {
    Vec4 clip;
    double viewDepth;
    std::array<double, kNumVaryings + 3> varyings;  // + the back-lit colour
};
constexpr int kVaryingBackColour = kNumVaryings;

using Polygon = std::vector<ClipVertex>;

ClipVertex Lerp(const ClipVertex& a, const ClipVertex& b, double t) {
    ClipVertex r;
    r.clip = a.clip + t * (b.clip - a.clip);
    r.viewDepth = a.viewDepth + t * (b.viewDepth - a.viewDepth);
    for (std::size_t k = 0; k < r.varyings.size(); ++k)
        r.varyings[k] = a.varyings[k] + t * (b.varyings[k] - a.varyings[k]);
    return r;
}

// Sutherland-Hodgman against the half-space plane(v) >= 0.
template <class PlaneDistance>
Polygon ClipAgainst(const Polygon& in, PlaneDistance distance) {
    Polygon out;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const ClipVertex& a = in[i];
        const ClipVertex& b = in[(i + 1) % in.size()];
        const double da = distance(a.clip), db = distance(b.clip);
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) out.push_back(Lerp(a, b, da / (da - db)));
    }
    return out;
}

std::int64_t Area2(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c) {
    return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
}

}  // namespace

std::int64_t SnapToSubpixel(double pixels) {
    return static_cast<std::int64_t>(std::nearbyint(pixels * double(kSubpixelScale)));
}

std::vector<ScreenTriangle> RunVertexStage(const CameraTransform& camera, const WorldGeometry& world,
                                           Cull cull, const VertexColours& colours,
                                           VertexStageStats* stats) {
    VertexStageStats local;
    VertexStageStats& st = stats ? *stats : local;
    const int width = camera.width, height = camera.height;
    const double guard = 2.0 * kGuardBandPixels / double(std::max(width, height));

    // Transform every vertex once.
    std::vector<ClipVertex> vertices(world.positions.size());
    for (std::size_t i = 0; i < world.positions.size(); ++i) {
        const Vec3& p = world.positions[i];
        ClipVertex& v = vertices[i];
        v.clip = camera.viewProjection * Vec4(p, 1.0);
        v.viewDepth = glm::dot(p - camera.eye, camera.forward);
        v.varyings.fill(0.0);
        for (int k = 0; k < 3; ++k) {
            v.varyings[kVaryingPosition + k] = p[k];
            v.varyings[kVaryingNormal + k] = world.normals[i][k];
            if (colours.front) v.varyings[kVaryingColour + k] = (*colours.front)[i][k];
            if (colours.back) v.varyings[kVaryingBackColour + k] = (*colours.back)[i][k];
        }
    }

    std::vector<ScreenTriangle> out;
    out.reserve(world.triangles.size());
    for (std::size_t t = 0; t < world.triangles.size(); ++t) {
        const auto& tri = world.triangles[t];
        Polygon poly = {vertices[tri.v[0]], vertices[tri.v[1]], vertices[tri.v[2]]};

        // Near plane of GL clip space: z >= -w.
        auto nearDistance = [](const Vec4& c) { return c.z + c.w; };
        if (std::any_of(poly.begin(), poly.end(),
                        [&](const ClipVertex& v) { return nearDistance(v.clip) < 0; })) {
            poly = ClipAgainst(poly, nearDistance);
            ++st.clippedNear;
            if (poly.size() < 3) continue;
        }
        auto outsideGuard = [&](const ClipVertex& v) {
            return std::abs(v.clip.x) > guard * v.clip.w || std::abs(v.clip.y) > guard * v.clip.w;
        };
        if (std::any_of(poly.begin(), poly.end(), outsideGuard)) {
            poly = ClipAgainst(poly, [&](const Vec4& c) { return guard * c.w - c.x; });
            poly = ClipAgainst(poly, [&](const Vec4& c) { return guard * c.w + c.x; });
            poly = ClipAgainst(poly, [&](const Vec4& c) { return guard * c.w - c.y; });
            poly = ClipAgainst(poly, [&](const Vec4& c) { return guard * c.w + c.y; });
            ++st.clippedGuard;
            if (poly.size() < 3) continue;
        }

        // Project and snap.
        struct Projected {
            ScreenVertex front, back;
        };
        std::vector<Projected> projected;
        projected.reserve(poly.size());
        for (const ClipVertex& c : poly) {
            ScreenVertex s;
            const double invW = 1.0 / c.clip.w;
            const double xNdc = c.clip.x * invW, yNdc = c.clip.y * invW, zNdc = c.clip.z * invW;
            s.x = SnapToSubpixel((xNdc * 0.5 + 0.5) * width);
            s.y = SnapToSubpixel((0.5 - yNdc * 0.5) * height);
            s.zWin = zNdc * 0.5 + 0.5;
            s.q = invW;
            s.viewDepth = c.viewDepth;
            std::copy_n(c.varyings.begin(), kNumVaryings, s.varyings.begin());
            ScreenVertex b = s;
            std::copy_n(c.varyings.begin() + kVaryingBackColour, 3,
                        b.varyings.begin() + kVaryingColour);
            projected.push_back({s, b});
        }

        // Fan triangulation of the clipped convex polygon.
        for (std::size_t k = 1; k + 1 < projected.size(); ++k) {
            ScreenTriangle st3;
            st3.source = static_cast<std::uint32_t>(t);
            const std::int64_t area2 =
                Area2(projected[0].front, projected[k].front, projected[k + 1].front);
            if (area2 == 0) {
                ++st.degenerate;
                continue;
            }
            // With y down, a triangle that is counter-clockwise as seen has area2 < 0.
            st3.backFacing = area2 > 0;
            if (cull == Cull::kBack && st3.backFacing) {
                ++st.culledBack;
                continue;
            }
            const bool useBack = st3.backFacing && colours.back;
            auto pick = [&](std::size_t i) { return useBack ? projected[i].back : projected[i].front; };
            st3.v = {pick(0), pick(k), pick(k + 1)};
            if (!st3.backFacing) std::swap(st3.v[1], st3.v[2]);  // make area2 > 0

            // Entirely off screen (no sample row or column inside) or beyond the far plane.
            std::int64_t minX = st3.v[0].x, maxX = minX, minY = st3.v[0].y, maxY = minY;
            bool allBeyondFar = true;
            for (const auto& v : st3.v) {
                minX = std::min(minX, v.x);
                maxX = std::max(maxX, v.x);
                minY = std::min(minY, v.y);
                maxY = std::max(maxY, v.y);
                allBeyondFar &= v.zWin >= 1.0;
            }
            const std::int64_t half = kSubpixelScale / 2;
            if (maxX < half || maxY < half || minX > (width - 1) * kSubpixelScale + half ||
                minY > (height - 1) * kSubpixelScale + half || allBeyondFar) {
                ++st.outside;
                continue;
            }
            out.push_back(st3);
        }
    }
    return out;
}

}  // namespace slr
