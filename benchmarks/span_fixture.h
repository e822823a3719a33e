// SPDX-License-Identifier: MIT
// A span for measuring the kernel alone: the peer's shader constants, positions crossing the
// unit quad and normals tilting along it, so that every sample is shaded differently; with a
// shadow map, the peer's: one 1024^2 face over the quad holding its pseudo-random depths in
// [0.5, 1] (lpbench.cpp), looked up with the nearest texel (no PCF), about half in shadow.
#pragma once

#include <cstdint>
#include <vector>

#include "simd/span_kernel.h"

namespace slr::bench {

using simd::KernelShading;

struct SpanFixture {
    simd::KernelParams params;
    simd::MaterialConstants material{{0.1f, 0.1f, 0.1f}, {0.7f, 0.5f, 0.3f}, {0.4f, 0.4f, 0.4f}, 32.0f};
    // SoA light table (x y z r g b attenuation per light): the peer's four lights.
    std::vector<float> light;
    simd::TriangleConstants tri{};
    std::vector<float> r, g, b, z;
    std::vector<std::uint32_t> id;
    simd::FrameView frame;
    std::vector<float> mapDepth, faceMatrix, lightPosition;
    std::vector<int> firstFace{0}, cube{0};

    SpanFixture(KernelShading shading, int length, int numLights = 1, bool shadowMap = false) {
        const float peer[4][3] = {{2, 2, 3}, {-2, 1, 3}, {0, -2, 3}, {1, 0, 4}};
        light.assign(std::size_t(7 * numLights), 0.0f);
        for (int l = 0; l < numLights; ++l) {
            for (int k = 0; k < 3; ++k) light[std::size_t(k * numLights + l)] = peer[l][k];
            for (int k = 3; k < 6; ++k) light[std::size_t(k * numLights + l)] = 1.0f;
        }
        params.shading = shading;
        params.perspectiveCamera = true;  // V = normalize(eye - P), as the peer's shader
        params.perspectiveInterpolation = false;
        params.blinn = true;
        params.twoSided = false;
        params.eye[0] = 0, params.eye[1] = 0, params.eye[2] = 5;
        const std::size_t n = std::size_t(numLights);
        params.lights = {0,
                         numLights,
                         &light[0],
                         &light[n],
                         &light[2 * n],
                         &light[3 * n],
                         &light[4 * n],
                         &light[5 * n],
                         &light[6 * n]};
        params.materials = &material;
        // Along the span b1 runs 0..1: the position crosses the unit quad, the normal tilts
        // from (-.5,-.5,1) to (.5,.5,1), the Gouraud colour ramps.
        const float a0[simd::kNumSlots] = {0.5f, 1, -1, -1, 0, -0.5f, -0.5f, 1, 0.2f, 0.1f, 0.05f};
        const float d1[simd::kNumSlots] = {0, 0, 2, 2, 0, 1, 1, 0, 0.6f, 0.5f, 0.4f};
        for (int s = 0; s < simd::kNumSlots; ++s) tri.a0[s] = a0[s], tri.d1[s] = d1[s], tri.d2[s] = 0;
        tri.faceNormal[2] = 1;
        if (shadowMap) {
            constexpr int kMapSize = 1024;
            mapDepth.resize(std::size_t(kMapSize) * kMapSize);
            for (std::size_t i = 0; i < mapDepth.size(); ++i)
                mapDepth[i] = float((i * 2654435761u) >> 8 & 1023) / 1023.f * 0.5f + 0.5f;
            // Texel space: x and y of the quad [-1, 1] onto [0, 1024); depth 0.75 everywhere.
            const float half = kMapSize / 2.0f;
            faceMatrix = {half, 0, 0, half, 0, half, 0, half, 0, 0, 0, 1, 0, 0, 0, 0.75f};
            lightPosition = {peer[0][0], peer[0][1], peer[0][2]};
            params.shadows = simd::KernelShadows::kMaps;
            params.maps = {kMapSize,          0.002f,           0,           mapDepth.data(),
                           faceMatrix.data(), firstFace.data(), cube.data(), lightPosition.data()};
        }
        const std::size_t size = std::size_t(length) + simd::kRowPadding + 16;
        r.assign(size, 0), g.assign(size, 0), b.assign(size, 0), z.assign(size, 1);
        id.assign(size, 0);
        frame = {r.data(), g.data(), b.data(), z.data(), id.data(), std::ptrdiff_t(size)};
    }
};

}  // namespace slr::bench
