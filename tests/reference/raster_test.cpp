// SPDX-License-Identifier: MIT
// Coverage: the scanline spans against direct edge tests, and the fill rule's exactly-once
// property on fans, grids and closed meshes.
#include "reference/raster.h"

#include <random>

#include <gtest/gtest.h>

#include "core/geometry.h"
#include "tests/common/scene_builders.h"

namespace slr::test {
namespace {

using ref::CoveredSpan;
using ref::SampleCovered;
using ref::SetupCoverage;

// A ScreenTriangle from Fixed.8 coordinates, ordered as the vertex stage orders them.
ScreenTriangle MakeTriangle(std::array<std::int64_t, 2> a, std::array<std::int64_t, 2> b,
                            std::array<std::int64_t, 2> c) {
    ScreenTriangle t;
    t.v[0].x = a[0], t.v[0].y = a[1];
    t.v[1].x = b[0], t.v[1].y = b[1];
    t.v[2].x = c[0], t.v[2].y = c[1];
    const std::int64_t area2 = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    if (area2 < 0) std::swap(t.v[1], t.v[2]);
    return t;
}

// Adds 1 to count[sample] for every sample the triangle covers, via the scanline spans.
void Accumulate(const ScreenTriangle& t, int w, int h, std::vector<int>& count) {
    const auto cov = SetupCoverage(t, h);
    for (int j = cov.rowBegin; j < cov.rowEnd; ++j) {
        const auto s = CoveredSpan(cov, j, w);
        for (int i = s.begin; i < s.end; ++i) ++count[std::size_t(j) * w + i];
    }
}

// Fixed.8 coordinate biased toward the hard cases: sample points (256 i + 128), pixel corners.
std::int64_t HardCoordinate(std::mt19937& rng, int pixels) {
    std::uniform_int_distribution<int> pixel(-2, pixels + 2), kind(0, 3), sub(0, 255);
    const std::int64_t base = std::int64_t(pixel(rng)) * 256;
    switch (kind(rng)) {
        case 0:
            return base + 128;  // on a sample
        case 1:
            return base;  // on a pixel corner
        default:
            return base + sub(rng);
    }
}

TEST(Coverage, SpansEqualTheDirectEdgeTest) {
    std::mt19937 rng(7);
    const int w = 24, h = 18;
    int degenerate = 0, covered = 0;
    for (int n = 0; n < 4000; ++n) {
        const auto t = MakeTriangle({HardCoordinate(rng, w), HardCoordinate(rng, h)},
                                    {HardCoordinate(rng, w), HardCoordinate(rng, h)},
                                    {HardCoordinate(rng, w), HardCoordinate(rng, h)});
        const std::int64_t area2 =
            (t.v[1].x - t.v[0].x) * (t.v[2].y - t.v[0].y) - (t.v[2].x - t.v[0].x) * (t.v[1].y - t.v[0].y);
        if (area2 == 0) {
            ++degenerate;
            continue;
        }
        const auto cov = SetupCoverage(t, h);
        for (int j = 0; j < h; ++j) {
            const bool rowInRange = j >= cov.rowBegin && j < cov.rowEnd;
            const auto s = rowInRange ? CoveredSpan(cov, j, w) : ref::Span{};
            for (int i = 0; i < w; ++i) {
                const bool inSpan = i >= s.begin && i < s.end;
                ASSERT_EQ(inSpan, SampleCovered(cov, i, j)) << "triangle " << n << " pixel " << i << "," << j;
                covered += inSpan;
            }
        }
    }
    EXPECT_LT(degenerate, 400);
    EXPECT_GT(covered, 100000);  // the test exercised real coverage
}

TEST(FillRule, FanAroundASampleCoversEverySampleOnce) {
    const int w = 32, h = 24;
    // Centre on a sample point; the rim vertices go around a rectangle beyond the screen, some
    // of them chosen so that spokes pass exactly through sample points.
    const std::array<std::int64_t, 2> centre = {256 * 13 + 128, 256 * 9 + 128};
    std::vector<std::array<std::int64_t, 2>> rim;
    const std::int64_t x0 = -3 * 256, x1 = 35 * 256, y0 = -2 * 256, y1 = 26 * 256;
    for (int k = 0; k < 12; ++k) rim.push_back({x0 + (x1 - x0) * k / 12, y0});
    for (int k = 0; k < 12; ++k) rim.push_back({x1, y0 + (y1 - y0) * k / 12});
    for (int k = 0; k < 12; ++k) rim.push_back({x1 - (x1 - x0) * k / 12, y1});
    for (int k = 0; k < 12; ++k) rim.push_back({x0, y1 - (y1 - y0) * k / 12});
    rim.push_back({centre[0] + 256 * 40, centre[1]});             // horizontal spoke through samples
    rim.push_back({centre[0], centre[1] - 256 * 40});             // vertical spoke through samples
    rim.push_back({centre[0] - 256 * 30, centre[1] + 256 * 30});  // diagonal through samples
    std::sort(rim.begin(), rim.end(), [&](auto a, auto b) {
        return std::atan2(double(a[1] - centre[1]), double(a[0] - centre[0])) <
               std::atan2(double(b[1] - centre[1]), double(b[0] - centre[0]));
    });
    std::vector<int> count(w * h, 0);
    for (std::size_t k = 0; k < rim.size(); ++k)
        Accumulate(MakeTriangle(centre, rim[k], rim[(k + 1) % rim.size()]), w, h, count);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) ASSERT_EQ(count[j * w + i], 1) << "pixel " << i << "," << j;
}

TEST(FillRule, JitteredGridCoversEverySampleOnce) {
    std::mt19937 rng(11);
    const int w = 40, h = 30, cells = 10;
    // Grid vertices: on sample points, on pixel corners, or anywhere on the subpixel grid.
    std::vector<std::array<std::int64_t, 2>> v((cells + 1) * (cells + 1));
    std::uniform_int_distribution<int> jitter(-200, 200), kind(0, 2);
    for (int r = 0; r <= cells; ++r) {
        for (int c = 0; c <= cells; ++c) {
            std::int64_t x = std::int64_t(c) * w * 256 / cells, y = std::int64_t(r) * h * 256 / cells;
            if (c > 0 && c < cells && r > 0 && r < cells) {
                const int k = kind(rng);
                if (k == 0) x = x / 256 * 256 + 128, y = y / 256 * 256 + 128;
                if (k == 1) x += jitter(rng), y += jitter(rng);
            }
            if (c == 0) x = -256;
            if (r == 0) y = -256;
            if (c == cells) x = (w + 1) * 256;
            if (r == cells) y = (h + 1) * 256;
            v[r * (cells + 1) + c] = {x, y};
        }
    }
    std::vector<int> count(w * h, 0);
    std::bernoulli_distribution diagonal(0.5);
    for (int r = 0; r < cells; ++r) {
        for (int c = 0; c < cells; ++c) {
            const auto a = v[r * (cells + 1) + c], b = v[r * (cells + 1) + c + 1];
            const auto d = v[(r + 1) * (cells + 1) + c], e = v[(r + 1) * (cells + 1) + c + 1];
            if (diagonal(rng)) {
                Accumulate(MakeTriangle(a, b, e), w, h, count);
                Accumulate(MakeTriangle(a, e, d), w, h, count);
            } else {
                Accumulate(MakeTriangle(a, b, d), w, h, count);
                Accumulate(MakeTriangle(b, e, d), w, h, count);
            }
        }
    }
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) ASSERT_EQ(count[j * w + i], 1) << "pixel " << i << "," << j;
}

TEST(FillRule, TopAndLeftEdgesOwnTheirSamples) {
    const int h = 8;
    // Axis-aligned right triangle with its top edge on sample row 2, left edge on column 1,
    // hypotenuse through the sample points (4,3), (3,4), (2,5).
    const auto t =
        MakeTriangle({256 * 1 + 128, 256 * 2 + 128}, {256 * 5 + 128, 256 * 2 + 128}, {256 * 1 + 128, 256 * 6 + 128});
    const auto cov = SetupCoverage(t, h);
    EXPECT_TRUE(SampleCovered(cov, 1, 2));   // top-left corner: on a top and a left edge
    EXPECT_TRUE(SampleCovered(cov, 3, 2));   // on the top edge
    EXPECT_TRUE(SampleCovered(cov, 1, 4));   // on the left edge
    EXPECT_FALSE(SampleCovered(cov, 3, 4));  // on the hypotenuse: a right edge
    EXPECT_FALSE(SampleCovered(cov, 5, 2));  // the right end of the top edge is on the hypotenuse
    EXPECT_FALSE(SampleCovered(cov, 1, 6));  // the bottom vertex
    EXPECT_TRUE(SampleCovered(cov, 2, 4));   // strictly inside
}

// A closed mesh seen from outside: along every sample's ray it is entered as often as left, so
// with an exact fill rule every sample is covered by as many front as back faces.
void ExpectWatertight(const Scene& s) {
    const WorldGeometry world = BuildWorldGeometry(s);
    const CameraTransform cam = MakeCameraTransform(s.camera, s.width, s.height);
    const auto tris = RunVertexStage(cam, world, Cull::kNone, {});
    std::vector<int> front(s.width * s.height, 0), back(s.width * s.height, 0);
    for (const auto& t : tris) Accumulate(t, s.width, s.height, t.backFacing ? back : front);
    std::size_t inside = 0;
    for (int k = 0; k < s.width * s.height; ++k) {
        ASSERT_EQ(front[k], back[k]) << "pixel " << k % s.width << "," << k / s.width;
        inside += front[k] > 0;
    }
    EXPECT_GT(inside, std::size_t(s.width * s.height / 10));
}

TEST(FillRule, ClosedSphereIsWatertight) {
    Scene s;
    s.width = 97;
    s.height = 61;
    s.camera.eye = {0.3, 0.7, 4};
    s.materials = {MakeMaterial(Vec3(0), Vec3(1), 0, 1)};
    Object o;
    o.mesh = TessellateSphere({0.1, 0, 0}, 1.2, 37, 19);
    s.objects = {o};
    ExpectWatertight(s);
    s.camera.projection = Projection::kOrthographic;
    s.camera.height = 3;
    ExpectWatertight(s);
}

TEST(FillRule, SphereCrossingTheNearPlaneStaysConsistent) {
    // Near-plane clipping cuts the mesh open: every sample is still covered by front faces
    // at most as often as by back faces (the far side is intact).
    Scene s;
    s.width = 64;
    s.height = 48;
    s.camera.eye = {0, 0, 1.05};
    s.camera.nearPlane = 0.5;
    s.materials = {MakeMaterial(Vec3(0), Vec3(1), 0, 1)};
    Object o;
    o.mesh = TessellateSphere({0, 0, 0}, 1.0, 24, 12);
    s.objects = {o};
    const WorldGeometry world = BuildWorldGeometry(s);
    VertexStageStats stats;
    const auto tris = RunVertexStage(MakeCameraTransform(s.camera, 64, 48), world, Cull::kNone, {}, &stats);
    EXPECT_GT(stats.clippedNear, 0u);
    std::vector<int> front(64 * 48, 0), back(64 * 48, 0);
    for (const auto& t : tris) Accumulate(t, 64, 48, t.backFacing ? back : front);
    for (int k = 0; k < 64 * 48; ++k) EXPECT_LE(front[k], back[k]);
}

TEST(VertexStage, HugeTrianglesStayInTheGuardBand) {
    Scene s;
    s.width = 50;
    s.height = 40;
    s.camera.eye = {0, 0, 1};
    s.camera.nearPlane = 0.01;
    s.materials = {MakeMaterial(Vec3(0), Vec3(1), 0, 1)};
    s.objects = {TrianglesObject({{-1e8, -1e8, -0.5}, {1e8, -1e8, -0.5}, {0, 1e8, -0.5}}, {{0, 1, 2}})};
    VertexStageStats stats;
    const auto tris =
        RunVertexStage(MakeCameraTransform(s.camera, 50, 40), BuildWorldGeometry(s), Cull::kNone, {}, &stats);
    EXPECT_EQ(stats.clippedGuard, 1u);
    const std::int64_t limit = std::int64_t(1) << 29;
    std::vector<int> count(50 * 40, 0);
    for (const auto& t : tris) {
        for (const auto& v : t.v) {
            EXPECT_LT(std::abs(v.x), limit);
            EXPECT_LT(std::abs(v.y), limit);
        }
        Accumulate(t, 50, 40, count);
    }
    for (int c : count) EXPECT_EQ(c, 1);  // the clipped fan still covers the screen exactly once
}

}  // namespace
}  // namespace slr::test
