// SPDX-License-Identifier: MIT
// The tile phase: per tile, clear, every binned triangle's spans through the kernel (with the
// shadow passes between), and the resolve into the frame.
#include <algorithm>
#include <cstring>
#include <string>

#include "simd/renderer_state.h"

namespace slr::simd {

// Tiles are independent (each holds its own triangles, in submission order), so any number of
// threads in any order gives the same frame, bit for bit. Each thread first draws the covered
// tiles whose triangles it set up (their constants and walks are in its cache, and it rewrites
// them next frame without taking them from the other core's), then the empty tiles from a
// shared list, then helps with the others' covered tiles.
void DrawTiles(RendererState& state) {
    for (TileScratch& s : state.scratch) s.numSpans = s.samplesCovered = 0;
    const std::size_t columns = std::size_t(state.tilesX), workers = std::size_t(state.threads);
    TileSchedule& schedule = state.schedule;
    state.pool->RunAvailable([&](int w) {  // (every list is drained by whoever runs: any workers)
        TileScratch& scratch = state.scratch[std::size_t(w)];
        auto drain = [&](const std::vector<std::uint32_t>& tiles, std::atomic<std::size_t>& next) {
            for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < tiles.size();)
                DrawTile(state, int(tiles[i] % columns), int(tiles[i] / columns), scratch);
        };
        drain(schedule.covered[std::size_t(w)], schedule.next[std::size_t(w)].next);
        drain(schedule.empty, schedule.next[workers].next);
        for (std::size_t k = 1; k < workers; ++k) {
            const std::size_t other = (std::size_t(w) + k) % workers;
            drain(schedule.covered[other], schedule.next[other].next);
        }
    });
    for (const TileScratch& s : state.scratch)
        state.stats.spans += s.numSpans, state.stats.samplesCovered += s.samplesCovered;
}

// A bin's triangles are scattered through the set-up arrays (and a quarter of them, with two
// threads, were set up on the other core): their set-up records are fetched this many
// triangles ahead (two beat none and four: docs/performance-log.md, 2026-12-13/14).
constexpr std::uint32_t kSetUpPrefetchDistance = 2;

void PrefetchSetUp(const RendererState& state, std::uint32_t t) {
    const auto* record = reinterpret_cast<const char*>(&state.setUp.triangles[t]);  // (whole lines)
    for (std::size_t b = 0; b < sizeof(TriangleSetUp); b += 64) __builtin_prefetch(record + b);
}

// The pattern of the guarded row padding (as the planes' initial fill: renderer_state.h).
constexpr unsigned char kPaddingCanary = 0xFE;

// The tile's rows past its last pixel (columns [cols, tileStride)) in every plane the kernel
// writes: filled with the canary, or checked for it (the first change found, described).
template <class Visit>
void ForEachPadding(const RendererState& state, int cols, int rows, TileScratch& s, const Visit& visit) {
    const std::size_t bytes = std::size_t(state.tileStride - cols) * 4;
    for (int j = 0; j < rows; ++j) {
        const std::size_t at = std::size_t(j) * std::size_t(state.tileStride) + std::size_t(cols);
        visit("r", j, reinterpret_cast<unsigned char*>(s.r.data() + at), bytes);
        visit("g", j, reinterpret_cast<unsigned char*>(s.g.data() + at), bytes);
        visit("b", j, reinterpret_cast<unsigned char*>(s.b.data() + at), bytes);
        visit("z", j, reinterpret_cast<unsigned char*>(s.z.data() + at), bytes);
        visit("id", j, reinterpret_cast<unsigned char*>(s.id.data() + at), bytes);
    }
}

void FillPadding(const RendererState& state, int cols, int rows, TileScratch& s) {
    ForEachPadding(state, cols, rows, s,
                   [](const char*, int, unsigned char* p, std::size_t n) { std::memset(p, kPaddingCanary, n); });
}

void CheckPadding(RendererState& state, int x0, int y0, int cols, int rows, TileScratch& s) {
    std::string found;
    ForEachPadding(state, cols, rows, s, [&](const char* plane, int j, unsigned char* p, std::size_t n) {
        if (!found.empty()) return;
        for (std::size_t k = 0; k < n; ++k)
            if (p[k] != kPaddingCanary) {
                found = std::string(plane) + " plane written at pixel (" + std::to_string(x0 + cols + int(k / 4)) +
                        ", " + std::to_string(y0 + j) + "), " + std::to_string(k / 4 + 1) +
                        " past the tile's last pixel of the row";
                return;
            }
    });
    if (found.empty()) return;
    std::lock_guard<std::mutex> hold(state.paddingLock);
    if (state.paddingViolation.empty()) state.paddingViolation = found;
}

void DrawTile(RendererState& state, int tileX, int tileY, TileScratch& s) {
    const int x0 = tileX * state.tileSize, y0 = tileY * state.tileSize;
    const int x1 = std::min(x0 + state.tileSize, state.scene.width),
              y1 = std::min(y0 + state.tileSize, state.scene.height);
    const std::size_t bin = std::size_t(tileY) * std::size_t(state.tilesX) + std::size_t(tileX);
    const int rows = y1 - y0, cols = x1 - x0;
    if (state.bins.start[bin] == state.bins.start[bin + 1]) {  // no triangle: the background, nothing to clear
        Resolve(state, x0, y0, cols, rows, nullptr);
        return;
    }
    state.clearTile({s.z.data(), s.id.data(), cols, rows, state.tileStride});
    if (state.guardPadding) FillPadding(state, cols, rows, s);
    const FrameView frame{s.r.data(), s.g.data(), s.b.data(), s.z.data(), s.id.data(), state.tileStride};
    KernelParams params = state.params;
    const std::size_t lights = state.shadowScreen.size();
    auto drawAll = [&](KernelPass pass) {
        params.pass = pass;
        const std::uint32_t end = state.bins.start[bin + 1];
        for (std::uint32_t i = state.bins.start[bin]; i < end; ++i) {
            const std::uint32_t t = state.bins.tris[i];
            if (i + kSetUpPrefetchDistance < end) PrefetchSetUp(state, state.bins.tris[i + kSetUpPrefetchDistance]);
            const int n = state.triangleSpans(state, state.setUp.triangles[t].walk, x0, x1, y0, y1, s);
            if (n == 0) continue;
            if (state.shadows && state.shadows->method == ShadowMethod::kProjected) {
                const int plane =
                    state.setUp.triangles[t].constants.receiver ? state.shadows->planeOf[state.setUp.sources[t]] : -1;
                params.visibility = plane >= 0 ? &s.visPtr[std::size_t(plane) * lights] : nullptr;
            }
            if (!state.setUp.pieces.empty() && state.setUp.pieces[t].polygon != WorldGeometry::kNoPolygon) {
                // A scanned polygon's piece: each span with its own start values and steps.
                TriangleConstants own = state.setUp.triangles[t].constants;
                for (int k = 0; k < n; ++k) {
                    SpanInput span = s.spans[std::size_t(k)];
                    const bool scanned = state.polygonSpan(state, t, x0, y0, span, own, s.polygonLightColours.data());
                    CallSpanKernel(state.kernel, params, scanned ? own : state.setUp.triangles[t].constants, &span, 1,
                                   frame);
                }
            } else {
                CallSpanKernel(state.kernel, params, state.setUp.triangles[t].constants, s.spans.data(), n, frame);
            }
            if (pass != KernelPass::kDepthOnly) {
                s.numSpans += std::size_t(n);
                for (int k = 0; k < n; ++k)
                    s.samplesCovered += std::size_t(s.spans[std::size_t(k)].x1 - s.spans[std::size_t(k)].x0);
            }
        }
    };
    const ShadowMethod method = state.shadows ? state.shadows->method : ShadowMethod::kNone;
    if (method == ShadowMethod::kVolume) {
        drawAll(KernelPass::kDepthOnly);
        StencilVolumes(state, bin, x0, x1, y0, y1, s);
        params.visibility = s.visPtr.data();
        drawAll(KernelPass::kShadeWinners);
    } else {
        if (method == ShadowMethod::kProjected) ProjectedMasks(state, bin, x0, x1, y0, y1, s);
        drawAll(KernelPass::kShade);
    }
    if (state.guardPadding) CheckPadding(state, x0, y0, cols, rows, s);
    Resolve(state, x0, y0, cols, rows, &s);
}

std::vector<Renderer::DepthCandidate> DepthCandidates(const RendererState& state, int i, int j) {
    std::vector<Renderer::DepthCandidate> out;
    if (i < 0 || j < 0 || i >= state.scene.width || j >= state.scene.height) return out;
    const int tileX = i / state.tileSize, tileY = j / state.tileSize;
    const int x0 = tileX * state.tileSize, y0 = tileY * state.tileSize;
    const int x1 = std::min(x0 + state.tileSize, state.scene.width),
              y1 = std::min(y0 + state.tileSize, state.scene.height);
    const std::size_t bin = std::size_t(tileY) * std::size_t(state.tilesX) + std::size_t(tileX);
    TileScratch s;
    s.spans.resize(std::size_t(state.tileSize));
    TilePlane<float> z(std::size_t(state.tileStride) + kRowPadding, 1.0f);
    TilePlane<std::uint32_t> id(std::size_t(state.tileStride) + kRowPadding, kNoTriangle);
    KernelParams params = state.params;
    params.pass = KernelPass::kDepthOnly;
    for (std::uint32_t k = state.bins.start[bin]; k < state.bins.start[bin + 1]; ++k) {
        const std::uint32_t t = state.bins.tris[k];
        const int n = state.triangleSpans(state, state.setUp.triangles[t].walk, x0, x1, y0, y1, s);
        for (int si = 0; si < n; ++si) {
            SpanInput span = s.spans[std::size_t(si)];
            if (span.y != j - y0 || i - x0 < span.x0 || i - x0 >= span.x1) continue;
            span.y = 0;  // the same span on a row of its own
            std::fill(z.begin(), z.end(), 1.0f);
            std::fill(id.begin(), id.end(), kNoTriangle);
            const FrameView row{nullptr, nullptr, nullptr, z.data(), id.data(), state.tileStride};
            if (!state.setUp.pieces.empty() && state.setUp.pieces[t].polygon != WorldGeometry::kNoPolygon) {
                span.y = j - y0;  // (PolygonSpanConstants reads the frame row)
                TriangleConstants own = state.setUp.triangles[t].constants;
                const bool scanned = state.polygonSpan(state, t, x0, y0, span, own, nullptr);
                span.y = 0;
                CallSpanKernel(state.kernel, params, scanned ? own : state.setUp.triangles[t].constants, &span, 1, row);
            } else {
                CallSpanKernel(state.kernel, params, state.setUp.triangles[t].constants, &span, 1, row);
            }
            out.push_back({t, id[std::size_t(i - x0)] == t ? z[std::size_t(i - x0)] : 1.0f});
        }
    }
    return out;
}

// The stencil rule re-applied, written from GL's z-fail counting rather than from the pass
// (StencilVolumes): the depth test a volume face fails is "not nearer than the stored depth",
// in the float the pass interpolates the face's depth in. A tile's decisions at once (the
// oracle asks for many samples of a tile), kept until the next frame.
std::vector<float> VolumeVisibility(const RendererState& state, int i, int j) {
    if (!state.shadows || state.shadows->method != ShadowMethod::kVolume || state.frame.format != FrameFormat::kFloat ||
        state.stencilCounting != Renderer::StencilCounting::kZFail)
        return {};
    const std::size_t lights = state.shadowScreen.size();
    if (i < 0 || j < 0 || i >= state.scene.width || j >= state.scene.height) return std::vector<float>(lights, 1.0f);
    const int tileX = i / state.tileSize, tileY = j / state.tileSize;
    const int x0 = tileX * state.tileSize, y0 = tileY * state.tileSize;
    const int x1 = std::min(x0 + state.tileSize, state.scene.width),
              y1 = std::min(y0 + state.tileSize, state.scene.height);
    const int cols = x1 - x0, rows = y1 - y0;
    const std::size_t bin = std::size_t(tileY) * std::size_t(state.tilesX) + std::size_t(tileX);
    std::vector<int>& counts = state.stencilOracle[bin];  // per light, per tile sample
    if (counts.empty()) {
        counts.assign(lights * std::size_t(cols) * std::size_t(rows), 0);
        TileScratch s;
        s.spans.resize(std::size_t(state.tileSize));
        for (std::size_t l = 0; l < lights; ++l) {
            const ScreenGeometry& g = state.shadowScreen[l];
            const Bins& bins = state.shadowBins[l];
            int* count = &counts[l * std::size_t(cols) * std::size_t(rows)];
            for (std::uint32_t k = bins.start[bin]; k < bins.start[bin + 1]; ++k) {
                const std::uint32_t v = bins.tris[k];
                const ScreenGeometry::Triangle& face = g.triangles[v];
                const int away = face.backFacing ? 1 : -1;  // +1 facing away from the camera
                const VolumeRole role = state.shadows->role[l][face.source];
                const std::uint32_t occluder = state.shadows->occluder[l][face.source];
                const double z0 = g.vertices[face.v[0]].zWin;
                const float a0 = float(z0), d1 = float(g.vertices[face.v[1]].zWin - z0),
                            d2 = float(g.vertices[face.v[2]].zWin - z0);
                const int n = state.shadowSpans(state, PrepareWalk(g, v), x0, x1, y0, y1, s);
                for (int si = 0; si < n; ++si) {
                    const SpanInput& span = s.spans[std::size_t(si)];
                    for (int x = span.x0; x < span.x1; ++x) {
                        const std::size_t at = std::size_t(span.y + y0) * state.frame.stride + std::size_t(x + x0);
                        const std::uint32_t surface = state.frame.id[at];
                        if (surface == kNoTriangle) continue;
                        int& c = count[std::size_t(span.y) * std::size_t(cols) + std::size_t(x)];
                        if (state.setUp.sources[surface] == occluder && role != VolumeRole::kMeshOther) {
                            // The surface's own volume: its triangle's casts nothing on it; a
                            // lit near cap lies just on the light's side: behind the surface
                            // from outside the volume (the cap faces the camera), in front from
                            // inside.
                            if (role != VolumeRole::kTriangle && !face.backFacing) c += away;
                            continue;
                        }
                        const float t = float(x - span.x0);
                        const float b1 = span.b1 + t * span.db1, b2 = span.b2 + t * span.db2;
                        const float depth = a0 + b1 * d1 + b2 * d2;
                        const bool nearer = depth < state.frame.z[at];
                        if (!nearer) c += away;
                    }
                }
            }
        }
    }
    std::vector<float> visibility(lights);
    const std::size_t sample = std::size_t(j - y0) * std::size_t(cols) + std::size_t(i - x0);
    for (std::size_t l = 0; l < lights; ++l)
        visibility[l] = counts[l * std::size_t(cols) * std::size_t(rows) + sample] == 0 ? 1.0f : 0.0f;
    return visibility;
}

static_assert(kResolveNoTriangle == kNoTriangle);

// The tile into the frame by the target's ResolveKernel (vector wide: it runs once per pixel);
// without scratch, the background.
void Resolve(RendererState& state, int x0, int y0, int cols, int rows, TileScratch* s) {
    ResolveInput in;
    if (s) in.tile = {s->r.data(), s->g.data(), s->b.data(), s->z.data(), s->id.data(), state.tileStride};
    in.cols = cols;
    in.rows = rows;
    for (int k = 0; k < 3; ++k) in.background[k] = float(state.scene.background[k]);
    const std::size_t out = std::size_t(y0) * state.frame.stride + std::size_t(x0);
    in.z = state.frame.z.data() + out;
    if (state.frame.format == FrameFormat::kFloat) {
        in.r = state.frame.r.data() + out;
        in.g = state.frame.g.data() + out;
        in.b = state.frame.b.data() + out;
        in.id = state.frame.id.data() + out;
    } else {
        in.rgba = state.frame.rgba.data() + out;
    }
    in.frameStride = std::ptrdiff_t(state.frame.stride);
    state.resolve(in);
}

Image ToImage(const RendererState& state) {
    Image img(state.scene.width, state.scene.height, state.scene.background);
    const double n = state.scene.camera.nearPlane, f = state.scene.camera.farPlane;
    // View depth from window depth: perspective z_ndc = A + B/d, orthographic d = n + (f-n) z.
    const double a = (f + n) / (f - n), b = -2 * f * n / (f - n);
    for (int j = 0; j < state.scene.height; ++j) {
        for (int i = 0; i < state.scene.width; ++i) {
            const std::size_t src = std::size_t(j) * state.frame.stride + std::size_t(i), dst = img.Index(i, j);
            bool covered;
            if (state.frame.format == FrameFormat::kFloat) {
                img.rgb[3 * dst] = state.frame.r[src];
                img.rgb[3 * dst + 1] = state.frame.g[src];
                img.rgb[3 * dst + 2] = state.frame.b[src];
                img.triangle[dst] = state.frame.id[src];
                covered = state.frame.id[src] != kNoTriangle;
            } else {  // no triangle ids in a display frame: coverage only, as triangle 0
                covered = state.frame.z[src] < 1.0f;
                for (int c = 0; c < 3; ++c)
                    img.rgb[3 * dst + std::size_t(c)] = double((state.frame.rgba[src] >> (8 * c)) & 0xFF) / 255.0;
                img.triangle[dst] = covered ? 0 : kNoTriangle;
            }
            if (!covered) continue;
            const double z = state.frame.z[src];
            img.depth[dst] = state.camera.perspective ? b / ((2 * z - 1) - a) : n + (f - n) * z;
        }
    }
    return img;
}

}  // namespace slr::simd
