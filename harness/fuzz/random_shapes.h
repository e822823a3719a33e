// SPDX-License-Identifier: MIT
// The fuzz case generator's random source and the shapes it draws from it (the hard cases of the
// raster rules, closed meshes, polygons). A seed's draws are part of its cases' identity: a change
// of order or count here changes every campaign's cases (the regression files stay valid).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/camera.h"
#include "core/scene.h"

namespace slr::fuzzgen {

inline std::uint64_t SplitMix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

class Random {
public:
    explicit Random(std::uint64_t seed) : rng_(seed) {}
    double Uniform(double lo = 0, double hi = 1) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
    int Int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
    bool Chance(double p) { return Uniform() < p; }
    Vec3 InBox(double r) { return {Uniform(-r, r), Uniform(-r, r), Uniform(-r, r)}; }
    Vec3 Unit() {
        for (;;) {
            const Vec3 v = InBox(1);
            const double l = glm::length(v);
            if (l > 0.1 && l <= 1) return v / l;
        }
    }
    // Log-uniform in [lo, hi], with a third of the draws at either extreme.
    double Exponent(double lo, double hi) {
        const double k = Uniform();
        if (k < 0.17) return lo;
        if (k < 0.34) return hi;
        return std::exp(Uniform(std::log(lo), std::log(hi)));
    }

private:
    std::mt19937_64 rng_;
};

// A world point that the camera projects onto screen position (sx, sy) pixels at NDC depth z.
Vec3 Unproject(const CameraTransform& cam, double sx, double sy, double zNdc);
// Screen coordinates biased toward the raster rules' hard cases, and the tiles' edges.
double HardScreenCoordinate(Random& r, int pixels, int tileSize);
// An object of these triangles with normals drawn (face, averaged, or perturbed file normals).
Object TrianglesOf(std::vector<Vec3> positions, std::vector<std::array<std::uint32_t, 3>> indices, Random& r,
                   int material);
// A closed convex mesh of at most `room` triangles, wound outward, sometimes with a seam.
void ClosedMesh(Random& r, int room, std::vector<Vec3>& p, std::vector<std::array<std::uint32_t, 3>>& idx);
// The object's positions moved into a random object transform (the same world triangles).
void PlaceWithTransform(Random& r, Object& o);
// The corners of a strip of `cells` parallelograms sharing edges.
std::vector<Vec3> StripPoints(Random& r, int cells);
// Planar convex polygons for the scan (render.polygons "scan").
void PolygonFaces(Random& r, const CameraTransform& cam, const Scene& s, int room, std::vector<Vec3>& p,
                  std::vector<std::vector<std::uint32_t>>& faces);
// Whether the loader accepts the scene (a candidate it refuses is drawn again).
bool IsValidScene(const Scene& scene);

}  // namespace slr::fuzzgen
