// SPDX-License-Identifier: MIT
// The shared-stage oracle's own geometry (shared_stage_check.h): the camera from its textbook
// formulas, object transforms applied by hand, vertex normals summed from each vertex's faces;
// each value with the rounding tolerance both paths' arithmetic allows.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/scene.h"

namespace slr::independent {

inline constexpr double kUnitRoundoff = 0x1p-53;

// Rounding allowance, in units of u times the magnitude the value was computed from: the shared
// stage forms P*V (entries of up to four products), multiplies by (p, 1) (four more) and divides
// by w; this path subtracts the eye, takes dot products with the unit basis vectors (three
// products, two sums) and divides. Each path stays below 12 roundings of the largest term; 32
// covers both with room for the basis vectors' own rounding (normalize: 3u each).
inline constexpr double kRoundings = 32;

inline double MaxAbs(const Vec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }

inline Vec3 TransformPoint(const Mat4& m, const Vec3& p) {  // by hand: row r of m is m[c][r]
    Vec3 out;
    for (int r = 0; r < 3; ++r) out[r] = m[0][r] * p.x + m[1][r] * p.y + m[2][r] * p.z + m[3][r];
    const double w = m[0][3] * p.x + m[1][3] * p.y + m[2][3] * p.z + m[3][3];
    return out / w;
}

// The camera from the scene's numbers: right-handed look-at basis, pinhole or parallel
// projection onto the image (y down), window depth in [0, 1].
struct IndependentCamera {
    Vec3 eye, forward, right, up;
    bool perspective;
    double tanHalf, halfHeight, aspect, nearPlane, farPlane;
    int width, height;

    explicit IndependentCamera(const Scene& s)
        : eye(s.camera.eye),
          perspective(s.camera.projection == Projection::kPerspective),
          tanHalf(std::tan(s.camera.fovYDeg * std::acos(-1.0) / 360.0)),
          halfHeight(s.camera.height / 2),
          aspect(double(s.width) / double(s.height)),
          nearPlane(s.camera.nearPlane),
          farPlane(s.camera.farPlane),
          width(s.width),
          height(s.height) {
        auto unit = [](const Vec3& v) { return v / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); };
        auto cross = [](const Vec3& a, const Vec3& b) {
            return Vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
        };
        forward = unit(s.camera.target - s.camera.eye);
        right = unit(cross(forward, s.camera.up));
        up = cross(right, forward);
    }

    struct Projected {
        double sx, sy, zWin, q, depth;
        double pixelTolerance, zTolerance, relativeTolerance;
        double xNdc, yNdc;
    };
    Projected Project(const Vec3& p) const {
        const Vec3 d = p - eye;
        const double x = right.x * d.x + right.y * d.y + right.z * d.z;
        const double y = up.x * d.x + up.y * d.y + up.z * d.z;
        const double depth = forward.x * d.x + forward.y * d.y + forward.z * d.z;
        const double magnitude = MaxAbs(p) + MaxAbs(eye) + 1;
        Projected r;
        r.depth = depth;
        double scaleX, scaleY;  // ndc per camera-space unit
        if (perspective) {
            scaleY = 1 / (tanHalf * depth);
            scaleX = scaleY / aspect;
            const double a = (farPlane + nearPlane) / (farPlane - nearPlane);
            const double b = 2 * farPlane * nearPlane / (farPlane - nearPlane);
            const double zNdc = a - b / depth;
            r.zWin = zNdc * 0.5 + 0.5;
            r.q = 1 / depth;
            // The stage's z_clip = a depth - b sums products of up to a x magnitude, and its
            // w = depth; z_ndc = z_clip / w is off by those errors over |w| (a point far to the
            // side of the view axis cancels a large magnitude down to a small depth), plus
            // |z_ndc| times w's relative error. This path's b / depth adds b / depth^2 times
            // depth's error (magnitude).
            const double cancellation = magnitude / std::abs(depth);
            r.zTolerance = kRoundings * kUnitRoundoff *
                           (a + (a + std::abs(zNdc)) * cancellation + b / std::abs(depth) * (1 + cancellation));
            r.relativeTolerance = kRoundings * kUnitRoundoff * magnitude / std::abs(depth);
        } else {
            scaleY = 1 / halfHeight;
            scaleX = scaleY / aspect;
            r.zWin = (depth - nearPlane) / (farPlane - nearPlane);
            r.q = 1;
            r.zTolerance = kRoundings * kUnitRoundoff * (magnitude + farPlane) / (farPlane - nearPlane);
            r.relativeTolerance = kRoundings * kUnitRoundoff;
        }
        r.xNdc = x * scaleX;
        r.yNdc = y * scaleY;
        r.sx = (r.xNdc * 0.5 + 0.5) * width;
        r.sy = (0.5 - r.yNdc * 0.5) * height;
        // ndc = x / w: its error is the numerator's (roundings x magnitude x scale) plus |ndc|
        // times w's relative error (roundings x magnitude / depth: w cancels where the point is
        // far from the eye but near its image plane); in pixels, times the image's larger side;
        // plus the rounding of sx itself.
        const double ndc = std::max(std::abs(r.xNdc), std::abs(r.yNdc));
        r.pixelTolerance =
            (kRoundings * kUnitRoundoff * (magnitude * std::max(std::abs(scaleX), std::abs(scaleY)) + 1) +
             ndc * r.relativeTolerance) *
                std::max(width, height) +
            4 * kUnitRoundoff * std::max(std::abs(r.sx), std::abs(r.sy));
        return r;
    }
};

// The vertex normals of one object from the scene's numbers (docs/design.md section 3), apart
// from the shared stage's code: per mesh vertex, the sum over the faces that use it (a polygon
// counted once, by its Newell normal; a triangle by its edges' cross product; faces of no area
// left out) of the unit face normal (average) or of the face's area vector (area), normalised;
// a file's normals times the transform's cofactor matrix (the inverse transpose up to a
// positive or negative scale), normalised. Each with its rounding tolerance: both paths sum
// the same terms in double, each term within a few roundings of the positions' magnitude.
struct NormalEstimate {
    Vec3 n{0};
    double tolerance = 0;    // per component, covering both paths' rounding
    bool ambiguous = false;  // the sum is within rounding of vanishing (or of the 1e-12 cut-off)
};

struct WorldTriangle {
    std::array<Vec3, 3> p;
    Vec3 faceNormal;
    double magnitude;
    std::array<NormalEstimate, 3> normal;
};

// The scene's triangles in world space, in the order both renderers number them: objects in
// order, each object's faces in order, faces of zero area left out. Each corner's vertex normal:
// the object's estimate, or where the object's normals are its faces' (or the estimate
// vanished) the face's: a scanned polygon's Newell normal.
// False where the numbering itself is within rounding (a face at the degenerate cut-off).
bool WorldTriangles(const Scene& scene, std::vector<WorldTriangle>& world);

}  // namespace slr::independent
