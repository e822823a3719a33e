// SPDX-License-Identifier: MIT
// Per-scene and per-frame set-up around the span kernel.
#include "simd/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>

#include "simd/span_walker.h"

namespace slr::simd {

namespace {
using Clock = std::chrono::steady_clock;
double Milliseconds(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }
}  // namespace
namespace {

// The textbook model in float arithmetic, for Gouraud's vertex colours (error: error_budget.h).
glm::vec3 IlluminateFloat(const KernelParams& params, const MaterialConstants& m, const glm::vec3& p,
                          const glm::vec3& n, const glm::vec3& v) {
    const LightTable& lights = params.lights;
    glm::vec3 c(m.ambient[0], m.ambient[1], m.ambient[2]);
    for (int l = 0; l < lights.numDirectional + lights.numPoint; ++l) {
        glm::vec3 toLight(lights.x[l], lights.y[l], lights.z[l]);
        float att = 1.0f;
        if (l >= lights.numDirectional) {
            const glm::vec3 d = toLight - p;
            const float r = std::sqrt(glm::dot(d, d));
            if (r == 0.0f) continue;
            toLight = d / r;
            if (lights.attenuation[l] > 0) att = 1.0f / (r + lights.attenuation[l]);
        }
        const float nl = glm::dot(n, toLight);
        if (nl <= 0.0f) continue;
        float base;
        if (params.blinn) {
            const glm::vec3 h = toLight + v;
            const float len = std::sqrt(glm::dot(h, h));
            base = len > 0 ? glm::dot(n, h) / len : 0.0f;
        } else {
            base = 2.0f * nl * glm::dot(n, v) - glm::dot(toLight, v);
        }
        // exp2(n log2 x), flushed below 2^-126 (powf's subnormal results take a slow path that
        // made Gouraud frames of fine meshes 10x slower). Not the span kernel's arithmetic: it
        // raises integer exponents by squaring.
        float spec = 0.0f;
        if (base > 0.0f) {
            const float y = m.n * std::log2(base);
            spec = y < -126.0f ? 0.0f : std::exp2(y);
        }
        const glm::vec3 ip(lights.r[l], lights.g[l], lights.b[l]);
        const glm::vec3 kd(m.kd[0], m.kd[1], m.kd[2]), ks(m.ks[0], m.ks[1], m.ks[2]);
        c += att * ip * (kd * nl + ks * spec);
    }
    return c;
}

}  // namespace

Bins BinTriangles(const ScreenGeometry& g, int width, int height, int tileSize, int tilesX, int tilesY) {
    Bins bins;
    BinTriangles(g, width, height, tileSize, tilesX, tilesY, bins);
    return bins;
}

std::array<int, 4> TileBounds(const ScreenGeometry& g, std::size_t t, int width, int height, int tileSize) {
    // The tiles the triangle's covered-sample bounding box touches.
    const std::int64_t half = kSubpixelScale / 2;
    auto first = [&](std::int64_t v) {
        return std::clamp<std::int64_t>((v - half + kSubpixelScale - 1) >> 8, 0, INT32_MAX);
    };
    auto last = [&](std::int64_t v) { return std::clamp<std::int64_t>((v - half) >> 8, -1, INT32_MAX); };
    std::int64_t minX = INT64_MAX, maxX = INT64_MIN, minY = INT64_MAX, maxY = INT64_MIN;
    for (auto v : g.triangles[t].v) {
        const ScreenVertex& sv = g.vertices[v];
        minX = std::min(minX, sv.x), maxX = std::max(maxX, sv.x);
        minY = std::min(minY, sv.y), maxY = std::max(maxY, sv.y);
    }
    const std::int64_t px0 = first(minX), px1 = std::min<std::int64_t>(last(maxX), width - 1);
    const std::int64_t py0 = first(minY), py1 = std::min<std::int64_t>(last(maxY), height - 1);
    if (px0 > px1 || py0 > py1) return {0, 0, 0, 0};
    return {int(px0 / tileSize), int(px1 / tileSize) + 1, int(py0 / tileSize), int(py1 / tileSize) + 1};
}

void BinTriangles(const ScreenGeometry& g, int width, int height, int tileSize, int tilesX, int tilesY, Bins& bins) {
    bins.bounds.resize(g.size());
    for (std::size_t t = 0; t < g.size(); ++t) bins.bounds[t] = TileBounds(g, t, width, height, tileSize);
    SortIntoBins(tilesX, tilesY, bins);
}

void SortIntoBins(int tilesX, int tilesY, Bins& bins) {
    // Counting sort of (tile, triangle) pairs, keeping submission order within each tile.
    const std::vector<std::array<int, 4>>& bounds = bins.bounds;
    bins.start.assign(std::size_t(tilesX) * std::size_t(tilesY) + 1, 0);
    for (const auto& b : bounds)
        for (int ty = b[2]; ty < b[3]; ++ty)
            for (int tx = b[0]; tx < b[1]; ++tx)
                ++bins.start[std::size_t(ty) * std::size_t(tilesX) + std::size_t(tx) + 1];
    for (std::size_t i = 1; i < bins.start.size(); ++i) bins.start[i] += bins.start[i - 1];
    bins.tris.resize(bins.start.back());
    std::vector<std::uint32_t>& fill = bins.fill;
    fill.assign(bins.start.begin(), bins.start.end() - 1);
    for (std::size_t t = 0; t < bounds.size(); ++t) {
        const auto& b = bounds[t];
        for (int ty = b[2]; ty < b[3]; ++ty)
            for (int tx = b[0]; tx < b[1]; ++tx)
                bins.tris[fill[std::size_t(ty) * std::size_t(tilesX) + std::size_t(tx)]++] = std::uint32_t(t);
    }
}

// The kernel's light table order: directional light samples first, then point ones.
std::vector<LightSample> KernelLightOrder(const Scene& scene) {
    const std::vector<LightSample> samples = ExpandLights(scene.lights);
    std::vector<LightSample> order;
    for (int pass = 0; pass < 2; ++pass)
        for (const LightSample& s : samples)
            if (s.directional == (pass == 0)) order.push_back(s);
    return order;
}

std::shared_ptr<const ShadowGeometry> BuildShadowGeometry(const Scene& scene) {
    if (scene.render.shadows.method == ShadowMethod::kNone) return nullptr;
    return std::make_shared<const ShadowGeometry>(scene, BuildWorldGeometry(scene), KernelLightOrder(scene));
}

Renderer::Renderer(const Scene& scene, Target target, FrameFormat format, const Faults& faults)
    : Renderer(scene, target, format, BuildShadowGeometry(scene), faults) {}

Renderer::Renderer(const Scene& scene, Target target, FrameFormat format, std::shared_ptr<const ShadowGeometry> shadows,
                   const Faults& faults)
    : Renderer(scene, target, format, std::move(shadows)) {
    if (faults.kernel) kernel_ = faults.kernel;
    if (faults.resolve) resolve_ = faults.resolve;
    invertedTieBreak_ = faults.invertedTieBreak;
    tileSpanEndFault_ = faults.tileSpanEnd;
}

Renderer::Renderer(const Scene& scene, Target target, FrameFormat format)
    : Renderer(scene, target, format, BuildShadowGeometry(scene)) {}

Renderer::Renderer(const Scene& scene, Target target, FrameFormat format,
                   std::shared_ptr<const ShadowGeometry> shadows)
    : scene_(scene),
      target_(target),
      kernel_(GetSpanFunction(target)),
      resolve_(GetResolveFunction(target)),
      world_(BuildWorldGeometry(scene)),
      camera_(MakeCameraTransform(scene.camera, scene.width, scene.height)),
      maskCamera_(MakeCameraTransform(
          [&] {
              Camera c = scene.camera;
              c.nearPlane *= 0.5;
              return c;
          }(),
          scene.width, scene.height)),
      format_(format) {
    const std::vector<LightSample> kernelOrder = KernelLightOrder(scene);
    const std::size_t n = kernelOrder.size();
    lightData_.assign(7 * n, 0.0f);
    float* cols[7];
    for (int k = 0; k < 7; ++k) cols[k] = lightData_.data() + k * n;
    for (std::size_t slot = 0; slot < n; ++slot) {
        const LightSample& s = kernelOrder[slot];
        const Vec3 xyz = s.directional ? s.toLight : s.position;
        for (int k = 0; k < 3; ++k) cols[k][slot] = float(xyz[k]);
        for (int k = 0; k < 3; ++k) cols[3 + k][slot] = float(s.intensity[k]);
        cols[6][slot] = float(s.attenuation);
        params_.lights.numDirectional += s.directional;
        params_.lights.numPoint += !s.directional;
    }
    params_.lights.x = cols[0];
    params_.lights.y = cols[1];
    params_.lights.z = cols[2];
    params_.lights.r = cols[3];
    params_.lights.g = cols[4];
    params_.lights.b = cols[5];
    params_.lights.attenuation = cols[6];

    for (const Material& m : scene.materials) {
        MaterialConstants c{};
        for (int k = 0; k < 3; ++k) {
            c.ambient[k] = float(scene.ambient[k] * m.ka[k]);
            c.kd[k] = float(m.kd[k]);
            c.ks[k] = float(m.ks[k]);
        }
        c.n = float(m.n);
        materials_.push_back(c);
    }
    params_.materials = materials_.data();
    params_.shading = scene.render.shading == Shading::kFlat      ? KernelShading::kFlat
                      : scene.render.shading == Shading::kGouraud ? KernelShading::kGouraud
                                                                  : KernelShading::kPhong;
    params_.perspectiveCamera = camera_.perspective;
    params_.perspectiveInterpolation = scene.render.interpolation == Interpolation::kPerspective;
    params_.blinn = scene.render.specular == SpecularModel::kBlinn;
    params_.twoSided = scene.render.twoSided;
    for (int k = 0; k < 3; ++k) {
        params_.eye[k] = float(camera_.eye[k]);
        params_.viewVector[k] = float(-camera_.forward[k]);
    }

    frameStride_ = (std::size_t(scene.width) + 15) / 16 * 16;
    const std::size_t pixels = frameStride_ * std::size_t(scene.height);
    z_.Resize(pixels);
    if (format_ == FrameFormat::kFloat) {
        r_.Resize(pixels);
        g_.Resize(pixels);
        b_.Resize(pixels);
        id_.Resize(pixels);
    } else {
        rgba_.Resize(pixels);
    }
    if (scene.render.shadows.method != ShadowMethod::kNone) {
        shadows_ = std::move(shadows);
        switch (scene.render.shadows.method) {
            case ShadowMethod::kMap:
                params_.shadows = KernelShadows::kMaps;
                params_.maps = shadows_->maps;
                break;
            case ShadowMethod::kProjected:
                params_.receiversOnly = true;
                [[fallthrough]];
            case ShadowMethod::kVolume:
                params_.shadows = KernelShadows::kPlanes;
                break;
            case ShadowMethod::kNone:
                break;
        }
    }
    tileSize_ = std::clamp(scene.render.tileSize, kMinTileSize, kMaxTileSize);
    tileStride_ = tileSize_ + 2 * kRowPadding;
    SetThreads(1);
    tilesX_ = (scene.width + tileSize_ - 1) / tileSize_;
    tilesY_ = (scene.height + tileSize_ - 1) / tileSize_;
    // A chunk's tile counts on cache lines of their own (16 counts to a line).
    frontEnd_.tileStride = (std::size_t(tilesX_) * std::size_t(tilesY_) + 15) / 16 * 16;
}

void Renderer::LightVertices(std::vector<Vec3>& front, std::vector<Vec3>* back) {
    front.resize(world_.positions.size());
    if (back) back->resize(world_.positions.size());
    // Each vertex on its own. A thread lights its own chunk's vertices, mostly the same every
    // frame: it then rewrites the cache lines it wrote the frame before (on this machine taking
    // a line from the other core costs a round trip of 0.55 us).
    pool_->RunOwned(frontEnd_.ownChunks, [&](int, const WorkerPool::NextItem& next) {
        const glm::vec3 eye(params_.eye[0], params_.eye[1], params_.eye[2]);
        const glm::vec3 viewVector(params_.viewVector[0], params_.viewVector[1], params_.viewVector[2]);
        for (std::uint32_t c; next(c);) {
            const Clock::time_point start = Clock::now();
            FrontEndChunk& chunk = frontEnd_.chunks[c];
            for (std::size_t v = chunk.vertexBegin; v < chunk.vertexEnd; ++v) {
                const glm::vec3 p(world_.positions[v]);
                const glm::vec3 n(world_.normals[v]);
                const glm::vec3 view = camera_.perspective ? glm::normalize(eye - p) : viewVector;
                const MaterialConstants& m = materials_[std::size_t(world_.vertexMaterial[v])];
                front[v] = Vec3(IlluminateFloat(params_, m, p, n, view));
                if (back) (*back)[v] = Vec3(IlluminateFloat(params_, m, p, -n, view));
            }
            chunk.lightMilliseconds = Milliseconds(Clock::now() - start);
        }
    });
}

void Renderer::RenderFrame(RenderStats* stats) {
    stats_ = RenderStats{};
    if (threads_ > 1) {
        // The set-up of the frame before last: the other core read part of last frame's (the
        // tiles it drew or helped with), and rewriting those lines would first take them back
        // (a 0.55 us round trip each here); by now they have mostly left its cache (a frame's
        // set-up is 2.6 MB on the cow, its L2 1 MB). Measured: the set-up phase 0.42 -> 0.29 ms.
        std::swap(constants_, spare_.constants);
        std::swap(sources_, spare_.sources);
        std::swap(walks_, spare_.walks);
        std::swap(bins_.bounds, spare_.bounds);
    }
    VertexColours colours;
    if (params_.shading == KernelShading::kGouraud) {
        LightVertices(front_, params_.twoSided ? &back_ : nullptr);
        colours = {&front_, params_.twoSided ? &back_ : nullptr};
    }
    RunFrontEnd(colours);
    if (shadows_ && (shadows_->method == ShadowMethod::kVolume || shadows_->method == ShadowMethod::kProjected)) {
        const auto& worlds = shadows_->method == ShadowMethod::kVolume ? shadows_->volumes : shadows_->projected;
        shadowScreen_.resize(worlds.size());
        shadowBins_.resize(worlds.size());
        for (std::size_t l = 0; l < worlds.size(); ++l) {
            // Volumes keep their parts beyond the far plane: z-fail counts them. Projected
            // polygons lie in their receivers' planes: clipped at the camera's near plane they
            // would end where their receivers end, up to rounding, so they are clipped nearer
            // (maskCamera_: the same screen positions, other depths, which masks do not use).
            const bool volume = shadows_->method == ShadowMethod::kVolume;
            RunVertexStageIndexed(volume ? camera_ : maskCamera_, worlds[l], Cull::kNone, {}, vertexWorkspaces_[0],
                                  shadowScreen_[l], nullptr, !volume);
            BinTriangles(shadowScreen_[l], scene_.width, scene_.height, tileSize_, tilesX_, tilesY_, shadowBins_[l]);
        }
    }
    // Tiles are independent (each holds its own triangles, in submission order), so any number
    // of threads in any order gives the same frame, bit for bit. Each thread first draws the
    // covered tiles whose triangles it set up (their constants and walks are in its cache, and
    // it rewrites them next frame without taking them from the other core's), then the empty
    // tiles from a shared list, then helps with the others' covered tiles.
    for (TileScratch& s : scratch_) s.numSpans = s.samplesCovered = 0;
    const std::size_t columns = std::size_t(tilesX_), workers = std::size_t(threads_);
    pool_->RunAvailable([&](int w) {  // (every list is drained by whoever runs: any workers)
        TileScratch& scratch = scratch_[std::size_t(w)];
        auto drain = [&](const std::vector<std::uint32_t>& tiles, std::atomic<std::size_t>& next) {
            for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < tiles.size();)
                DrawTile(int(tiles[i] % columns), int(tiles[i] / columns), scratch);
        };
        drain(schedule_.covered[std::size_t(w)], schedule_.next[std::size_t(w)].next);
        drain(schedule_.empty, schedule_.next[workers].next);
        for (std::size_t k = 1; k < workers; ++k) {
            const std::size_t other = (std::size_t(w) + k) % workers;
            drain(schedule_.covered[other], schedule_.next[other].next);
        }
    });
    for (const TileScratch& s : scratch_) stats_.spans += s.numSpans, stats_.samplesCovered += s.samplesCovered;
    if (stats) *stats = stats_;
}

// The vertex stage, triangle set-up and binning on every worker, by chunks of the world's
// triangles, one per thread, in order: a chunk's screen triangles are the one-thread stage's,
// in order, and the frame numbers them chunk after chunk, so that any split gives the same
// frame. Each thread runs its own chunk into its own screen geometry (WorkerPool::RunOwned: or
// another's, not yet started when it is done), sets up the chunk it made (its vertices still
// in its cache) and counts its triangles per tile; the counts give every chunk its places in
// the bins, and the thread that set a chunk up writes them. The screen geometry never leaves
// its thread.
void Renderer::RunFrontEnd(const VertexColours& colours) {
    const std::size_t workers = std::size_t(threads_), chunks = frontEnd_.chunks.size();
    const std::size_t tiles = std::size_t(tilesX_) * std::size_t(tilesY_);
    const bool perspective = params_.perspectiveInterpolation && camera_.perspective;
    partialGeometry_.resize(workers);
    std::vector<VertexStageStats> partialStats(workers);
    for (auto& list : frontEnd_.madeChunks) list.clear();
    pool_->RunOwned(frontEnd_.ownChunks, [&](int w, const WorkerPool::NextItem& next) {
        const std::size_t i = std::size_t(w);
        VertexStageStats counts;  // on this thread's stack: adjacent counters would share a cache line
        ScreenGeometry& part = partialGeometry_[i].geometry;
        std::vector<std::uint32_t>& made = frontEnd_.madeChunks[i];
        if (workers == 1) {  // the whole mesh: its vertices transformed up front, in order
            RunVertexStageIndexed(camera_, world_, scene_.render.cull, colours, vertexWorkspaces_[i], part, &counts);
            frontEnd_.chunks[0].localBegin = 0, frontEnd_.chunks[0].localEnd = part.size();
            made.push_back(0);
        } else {
            // Chunks one after another into this thread's geometry, each timed (BalanceChunks).
            Clock::time_point start;
            auto nextRange = [&](std::size_t& begin, std::size_t& end) {
                if (!made.empty()) {
                    FrontEndChunk& done = frontEnd_.chunks[made.back()];
                    done.localEnd = part.size();
                    done.milliseconds = Milliseconds(Clock::now() - start);
                }
                std::uint32_t c;
                if (!next(c)) return false;
                start = Clock::now();
                FrontEndChunk& chunk = frontEnd_.chunks[c];
                chunk.localBegin = chunk.localEnd = part.size();
                chunk.madeBy = i;
                made.push_back(c);
                begin = chunk.worldBegin, end = chunk.worldEnd;
                return true;
            };
            RunVertexStageIndexed(camera_, world_, scene_.render.cull, colours, vertexWorkspaces_[i], part, nextRange,
                                  &counts);
        }
        partialStats[i] = counts;
    });
    std::size_t total = 0;
    for (FrontEndChunk& chunk : frontEnd_.chunks) chunk.first = total, total += chunk.localEnd - chunk.localBegin;
    for (const VertexStageStats& p : partialStats) {
        VertexStageStats& v = stats_.vertex;
        v.culledBack += p.culledBack, v.clippedNear += p.clippedNear, v.clippedGuard += p.clippedGuard;
        v.degenerate += p.degenerate, v.outside += p.outside;
    }
    constants_.resize(total);
    walks_.resize(total);
    sources_.resize(total);
    bins_.bounds.resize(total);
    frontEnd_.tileCounts.resize(chunks * frontEnd_.tileStride);
    for (auto& list : frontEnd_.setUpChunks) list.clear();
    pool_->RunOwned(frontEnd_.madeChunks, [&](int w, const WorkerPool::NextItem& next) {
        for (std::uint32_t c; next(c);) {
            const Clock::time_point start = Clock::now();
            FrontEndChunk& chunk = frontEnd_.chunks[c];
            chunk.setUpBy = std::size_t(w);
            frontEnd_.setUpChunks[std::size_t(w)].push_back(c);
            const ScreenGeometry& part = partialGeometry_[chunk.madeBy].geometry;
            std::uint32_t* count = &frontEnd_.tileCounts[c * frontEnd_.tileStride];
            std::fill(count, count + tiles, 0u);
            for (std::size_t k = chunk.localBegin, t = chunk.first; k < chunk.localEnd; ++k, ++t) {
                SetUpTriangle(part, k, t, perspective);
                bins_.bounds[t] = TileBounds(part, k, scene_.width, scene_.height, tileSize_);
            }
            // (A loop of its own: inside the one above it slowed the set-up by more than it took.)
            const std::size_t end = chunk.first + (chunk.localEnd - chunk.localBegin);
            for (std::size_t t = chunk.first; t < end; ++t) {
                const auto& b = bins_.bounds[t];
                for (int ty = b[2]; ty < b[3]; ++ty)
                    for (int tx = b[0]; tx < b[1]; ++tx)
                        ++count[std::size_t(ty) * std::size_t(tilesX_) + std::size_t(tx)];
            }
            chunk.milliseconds += Milliseconds(Clock::now() - start);
        }
    });
    if (workers > 1) BalanceChunks();
    stats_.screenTriangles = total;
    LayOutBins();
    // Each chunk's triangles into their places, by the thread that set it up (its bounds are in
    // that thread's cache).
    pool_->RunOwned(frontEnd_.setUpChunks, [&](int, const WorkerPool::NextItem& next) {
        for (std::uint32_t c; next(c);) {
            const FrontEndChunk& chunk = frontEnd_.chunks[c];
            std::uint32_t* place = &frontEnd_.tileCounts[c * frontEnd_.tileStride];
            const std::size_t end = chunk.first + (chunk.localEnd - chunk.localBegin);
            for (std::size_t t = chunk.first; t < end; ++t) {
                const auto& b = bins_.bounds[t];
                for (int ty = b[2]; ty < b[3]; ++ty)
                    for (int tx = b[0]; tx < b[1]; ++tx)
                        bins_.tris[place[std::size_t(ty) * std::size_t(tilesX_) + std::size_t(tx)]++] =
                            std::uint32_t(t);
            }
        }
    });
    stats_.tileTriangles = bins_.tris.size();
}

// The counting sort's middle, tile by tile: the chunks' triangle counts become the places
// where each chunk's triangles go in the bins (chunk after chunk: submission order), and the
// tile goes to the tile phase's list of the thread that set up most of its triangles (their
// constants and walks are in its cache, and it rewrites them next frame without taking them
// from another core's).
void Renderer::LayOutBins() {
    const std::size_t workers = std::size_t(threads_), tiles = std::size_t(tilesX_) * std::size_t(tilesY_);
    const std::size_t chunks = frontEnd_.chunks.size(), stride = frontEnd_.tileStride;
    schedule_.covered.resize(workers);
    for (auto& list : schedule_.covered) list.clear();
    schedule_.empty.clear();
    bins_.start.resize(tiles + 1);
    std::vector<std::uint32_t>& mine = frontEnd_.perWorker;
    mine.resize(workers);
    std::uint32_t place = 0;
    for (std::size_t tile = 0; tile < tiles; ++tile) {
        bins_.start[tile] = place;
        std::fill(mine.begin(), mine.end(), 0u);
        for (std::size_t c = 0; c < chunks; ++c) {
            std::uint32_t& count = frontEnd_.tileCounts[c * stride + tile];  // -> the chunk's first place
            const std::uint32_t n = count;
            mine[frontEnd_.chunks[c].setUpBy] += n;
            count = place;
            place += n;
        }
        if (place == bins_.start[tile])
            schedule_.empty.push_back(std::uint32_t(tile));
        else
            schedule_.covered[std::size_t(std::max_element(mine.begin(), mine.end()) - mine.begin())].push_back(
                std::uint32_t(tile));
    }
    bins_.start[tiles] = place;
    bins_.tris.resize(place);
    for (std::size_t i = 0; i <= workers; ++i) schedule_.next[i].next.store(0, std::memory_order_relaxed);
}

// The cores of this machine are not equally fast, and which is the slower changes from one
// minute to the next (one thread's front-end work took 1.2-1.5x the other's). The chunks are
// resized to what each thread managed this frame: a chunk's share of the mesh moves a quarter
// of the way towards share / time, normalised (a quarter: one frame's times are noisy), within
// half to one and a half of an equal share. The triangles' shares follow the vertex stage and
// set-up; the vertices', lighting (Gouraud).
void Renderer::BalanceChunks() {
    std::vector<FrontEndChunk>& chunks = frontEnd_.chunks;
    auto balance = [&](double FrontEndChunk::*share, double FrontEndChunk::*milliseconds) {
        const double equal = 1.0 / double(chunks.size());
        double rates = 0;
        for (const FrontEndChunk& c : chunks) {
            if (!(c.*milliseconds > 0)) return;  // (a chunk without a timing: keep the split)
            rates += c.*share / c.*milliseconds;
        }
        double total = 0;
        for (FrontEndChunk& c : chunks) {
            const double target = c.*share / c.*milliseconds / rates;
            c.*share = std::clamp(0.75 * c.*share + 0.25 * target, 0.5 * equal, 1.5 * equal);
            total += c.*share;
        }
        for (FrontEndChunk& c : chunks) c.*share /= total;
    };
    balance(&FrontEndChunk::share, &FrontEndChunk::milliseconds);
    balance(&FrontEndChunk::vertexShare, &FrontEndChunk::lightMilliseconds);
    SplitChunks();
}

// Each chunk's world triangles and vertices from the shares.
void Renderer::SplitChunks() {
    double triangles = 0, vertices = 0;
    for (FrontEndChunk& c : frontEnd_.chunks) {
        c.worldBegin = std::size_t(triangles * double(world_.triangles.size()));
        c.vertexBegin = std::size_t(vertices * double(world_.positions.size()));
        triangles += c.share, vertices += c.vertexShare;
        const bool last = &c == &frontEnd_.chunks.back();
        c.worldEnd = last ? world_.triangles.size()
                          : std::min(world_.triangles.size(), std::size_t(triangles * double(world_.triangles.size())));
        c.vertexEnd = last ? world_.positions.size()
                           : std::min(world_.positions.size(), std::size_t(vertices * double(world_.positions.size())));
        c.milliseconds = c.lightMilliseconds = 0;
    }
}

// The frame's triangle t, triangle `local` of geometry g: its kernel constants and walk set-up
// (independent of every other triangle).
void Renderer::SetUpTriangle(const ScreenGeometry& g, std::size_t local, std::size_t t, bool perspective) {
    walks_[t] = PrepareWalk(g, std::uint32_t(local), invertedTieBreak_);
    const auto& tri = g.triangles[local];
    sources_[t] = tri.source;
    const auto& source = world_.triangles[tri.source];
    TriangleConstants& tc = constants_[t];
    tc.id = std::uint32_t(t);
    tc.material = source.material;
    tc.receiver = source.receiver;
    for (int k = 0; k < 3; ++k) tc.faceNormal[k] = float(source.faceNormal[k]);
    // Per-vertex slot values in double; the kernel gets a0 and the differences in float. Only
    // the slots this shading reads (the others keep the 0 they were created with).
    static_assert(kVaryingNormal - kVaryingPosition == kSlotNormal - kSlotPosition &&
                  kVaryingColour - kVaryingPosition == kSlotColour - kSlotPosition);
    const int first = FirstVaryingSlot(params_.shading), end = EndVaryingSlot(params_.shading);
    double values[3][kNumSlots];
    for (int v = 0; v < 3; ++v) {
        const ScreenVertex& sv = g.vertices[tri.v[v]];
        const double weight = perspective ? sv.q : 1.0;
        values[v][kSlotZ] = sv.zWin;
        values[v][kSlotQ] = sv.q;
        for (int s = first; s < end; ++s)
            values[v][s] = sv.varyings[std::size_t(kVaryingPosition + s - kSlotPosition)] * weight;
    }
    auto store = [&](int s) {
        tc.a0[s] = float(values[0][s]);
        tc.d1[s] = float(values[1][s] - values[0][s]);
        tc.d2[s] = float(values[2][s] - values[0][s]);
    };
    store(kSlotZ);
    store(kSlotQ);
    for (int s = first; s < end; ++s) store(s);
}

void Renderer::SetThreads(int threads) {
    threads_ = std::max(1, threads);
    if (!pool_ || pool_->size() != threads_) pool_ = std::make_shared<WorkerPool>(threads_);
    ConfigureThreads();
}

void Renderer::UsePool(std::shared_ptr<WorkerPool> pool) {
    pool_ = std::move(pool);
    threads_ = pool_->size();
    ConfigureThreads();
}

void Renderer::ConfigureThreads() {
    helperRunsBefore_ = pool_->participation().helperRuns;
    vertexWorkspaces_.resize(std::size_t(threads_));
    schedule_.next = std::make_unique<TileSchedule::Counter[]>(std::size_t(threads_) + 1);
    const std::size_t workers = std::size_t(threads_);
    frontEnd_.chunks.assign(workers, FrontEndChunk{});
    frontEnd_.ownChunks.assign(workers, {});
    for (std::size_t c = 0; c < workers; ++c) {
        frontEnd_.chunks[c].share = frontEnd_.chunks[c].vertexShare = 1.0 / double(workers);
        frontEnd_.ownChunks[c].push_back(std::uint32_t(c));
    }
    SplitChunks();
    frontEnd_.madeChunks.assign(workers, {});
    frontEnd_.setUpChunks.assign(workers, {});
    scratch_.resize(std::size_t(threads_));
    const std::size_t tile = std::size_t(tileStride_) * std::size_t(tileSize_) + kRowPadding;
    for (TileScratch& s : scratch_) {
        s.r.resize(tile);
        s.g.resize(tile);
        s.b.resize(tile);
        s.z.resize(tile);
        s.id.resize(tile);
        s.spans.resize(std::size_t(tileSize_));
        std::size_t planes = 0;
        if (shadows_ && shadows_->method == ShadowMethod::kVolume) planes = shadows_->volumes.size();
        if (shadows_ && shadows_->method == ShadowMethod::kProjected)
            planes = shadows_->projected.size() * std::size_t(shadows_->numPlanes);
        s.vis.assign(planes, TilePlane<float>(tile, 1.0f));
        s.visPtr.clear();
        for (const auto& v : s.vis) s.visPtr.push_back(v.data());
        s.stencil.assign(shadows_ && shadows_->method == ShadowMethod::kVolume ? tile : 0, 0);
    }
}

Renderer::TriangleWalk Renderer::PrepareWalk(const ScreenGeometry& g, std::uint32_t t, bool invertedTieBreak) {
    const ScreenGeometry::Triangle& tri = g.triangles[t];
    const std::array<const ScreenVertex*, 3> v = {&g.vertices[tri.v[0]], &g.vertices[tri.v[1]], &g.vertices[tri.v[2]]};
    TriangleWalk w;
    w.edges = SpanWalker::Prepare(v, invertedTieBreak);
    std::array<std::array<double, 2>, 3> p;
    for (int k = 0; k < 3; ++k) p[k] = InterpolationPoint(*v[k], tri.snappedInterpolation);
    w.p0x = p[0][0];
    w.p0y = p[0][1];
    w.ex1 = p[1][0] - p[0][0], w.ey1 = p[1][1] - p[0][1];
    w.ex2 = p[2][0] - p[0][0], w.ey2 = p[2][1] - p[0][1];
    w.invArea = 1.0 / (w.ex1 * w.ey2 - w.ex2 * w.ey1);
    w.db1 = float(w.ey2 * w.invArea);
    w.db2 = float(-w.ey1 * w.invArea);
    return w;
}

int Renderer::TileSpans(const TriangleWalk& w, int x0, int x1, int y0, int y1, TileScratch& s) const {
    SpanWalker walker(w.edges, x0, x1, y0, y1);
    SpanWalker::Span span;
    int n = 0;
    while (walker.Next(span)) {
        if (tileSpanEndFault_ && span.x1 == x1 && x1 < scene_.width) --span.x1;  // (a planted fault)
        if (span.x1 <= span.x0) continue;
        // Barycentrics of vertices 1 and 2 over the interpolation positions (vertex_stage.h), in
        // double at each span start; their per-pixel steps rounded once.
        const double dx = span.x0 + 0.5 - w.p0x, dy = span.y + 0.5 - w.p0y;
        const float b1 = float((dx * w.ey2 - dy * w.ex2) * w.invArea);
        const float b2 = float((w.ex1 * dy - w.ey1 * dx) * w.invArea);
        s.spans[std::size_t(n++)] = {span.y - y0, span.x0 - x0, span.x1 - x0, b1, b2, w.db1, w.db2};
    }
    return n;
}

// Z-fail stencil counting (Carmack's reverse) of every light sample's shadow volumes against
// the tile's depth after the depth-only pass: a volume face behind the visible surface counts
// +1 if it faces away from the camera, -1 if towards it; a sample is lit where the sum is 0.
// The facing is the snapped screen triangle's: the count is then the inside-ness of the snapped
// (still closed) volume, even where snapping flips a sliver.
// At a triangle's own samples its faces count by VolumeRole. Z-pass (SetStencilCounting)
// counts the faces in front instead, with the opposite signs.
void Renderer::StencilVolumes(std::size_t bin, int x0, int x1, int y0, int y1, TileScratch& s) const {
    const std::size_t lights = shadowScreen_.size();
    const bool zPass = stencilCounting_ == StencilCounting::kZPass;
    for (std::size_t l = 0; l < lights; ++l) {
        std::fill(s.stencil.begin(), s.stencil.end(), std::int16_t(0));
        const Bins& bins = shadowBins_[l];
        for (std::uint32_t k = bins.start[bin]; k < bins.start[bin + 1]; ++k) {
            const ScreenGeometry& g = shadowScreen_[l];
            const std::uint32_t v = bins.tris[k];
            const ScreenGeometry::Triangle& tri = g.triangles[v];
            const std::uint32_t occluder = shadows_->occluder[l][tri.source];
            const VolumeRole role = shadows_->role[l][tri.source];
            const int n = TileSpans(PrepareWalk(g, v, false), x0, x1, y0, y1, s);
            const double z0 = g.vertices[tri.v[0]].zWin;
            const float a0 = float(z0), d1 = float(g.vertices[tri.v[1]].zWin - z0),
                        d2 = float(g.vertices[tri.v[2]].zWin - z0);
            const std::int16_t step = tri.backFacing ? 1 : -1;
            for (int si = 0; si < n; ++si) {
                const SpanInput& sp = s.spans[std::size_t(si)];
                const std::size_t rowStart = std::size_t(sp.y) * std::size_t(tileStride_);
                for (int x = sp.x0; x < sp.x1; ++x) {
                    const std::size_t idx = rowStart + std::size_t(x);
                    const std::uint32_t winner = s.id[idx];
                    if (winner == kNoTriangle) continue;
                    bool behind;
                    if (sources_[winner] == occluder && role != VolumeRole::kMeshOther) {
                        if (role == VolumeRole::kTriangle) continue;  // no surface shadows itself
                        // The surface is this near cap, and lit: it counts as a point just on
                        // the light's side of the cap. Seen from outside the volume (the cap
                        // faces the camera) the ray enters the volume behind it; seen from
                        // inside (the camera in the volume, the cap back-facing) it has left
                        // the volume before it.
                        behind = !tri.backFacing;
                    } else {
                        const float t = float(x - sp.x0);
                        const float b1 = sp.b1 + t * sp.db1, b2 = sp.b2 + t * sp.db2;
                        behind = a0 + b1 * d1 + b2 * d2 >= s.z[idx];
                    }
                    if (behind != zPass) s.stencil[idx] = std::int16_t(s.stencil[idx] + (zPass ? -step : step));
                }
            }
        }
        TilePlane<float>& vis = s.vis[l];
        for (int j = 0; j < y1 - y0; ++j)
            for (int i = 0; i < x1 - x0; ++i) {
                const std::size_t idx = std::size_t(j) * std::size_t(tileStride_) + std::size_t(i);
                vis[idx] = s.stencil[idx] == 0 ? 1.0f : 0.0f;
            }
    }
}

// Projected shadows: per light sample and receiver plane, the samples covered by the occluders'
// projections onto that plane are shadowed (each once: no double darkening).
void Renderer::ProjectedMasks(std::size_t bin, int x0, int x1, int y0, int y1, TileScratch& s) const {
    const std::size_t lights = shadowScreen_.size();
    for (auto& plane : s.vis) std::fill(plane.begin(), plane.end(), 1.0f);
    for (std::size_t l = 0; l < lights; ++l) {
        const Bins& bins = shadowBins_[l];
        for (std::uint32_t k = bins.start[bin]; k < bins.start[bin + 1]; ++k) {
            const std::uint32_t t = bins.tris[k];
            const int plane = shadows_->projectedPlane[l][shadowScreen_[l].triangles[t].source];
            TilePlane<float>& vis = s.vis[std::size_t(plane) * lights + l];
            const int n = TileSpans(PrepareWalk(shadowScreen_[l], t, false), x0, x1, y0, y1, s);
            for (int si = 0; si < n; ++si) {
                const SpanInput& sp = s.spans[std::size_t(si)];
                std::fill_n(
                    vis.begin() + std::ptrdiff_t(std::size_t(sp.y) * std::size_t(tileStride_) + std::size_t(sp.x0)),
                    sp.x1 - sp.x0, 0.0f);
            }
        }
    }
}

// A bin's triangles are scattered through the set-up arrays (and a quarter of them, with two
// threads, were set up on the other core): their walks and constants are fetched this many
// triangles ahead. Measured on the cow, in one process: two-thread frames 2.5-5 % faster, one
// thread unchanged (+-1 %); 4 ahead was 1-2 % slower than 2.
constexpr std::uint32_t kSetUpPrefetchDistance = 2;

void Renderer::PrefetchSetUp(std::uint32_t t) const {
    auto lines = [](const void* object, std::size_t size) {  // every line the object touches
        const auto* p = static_cast<const char*>(object);
        for (std::size_t b = 0; b < size; b += 64) __builtin_prefetch(p + b);
        __builtin_prefetch(p + size - 1);
    };
    lines(&walks_[t], sizeof(TriangleWalk));
    lines(&constants_[t], sizeof(TriangleConstants));
}

void Renderer::DrawTile(int tileX, int tileY, TileScratch& s) {
    const int x0 = tileX * tileSize_, y0 = tileY * tileSize_;
    const int x1 = std::min(x0 + tileSize_, scene_.width), y1 = std::min(y0 + tileSize_, scene_.height);
    const std::size_t bin = std::size_t(tileY) * std::size_t(tilesX_) + std::size_t(tileX);
    const int rows = y1 - y0, cols = x1 - x0;
    if (bins_.start[bin] == bins_.start[bin + 1]) {  // no triangle: the background, nothing to clear
        Resolve(x0, y0, cols, rows, nullptr);
        return;
    }
    for (int j = 0; j < rows; ++j) {
        std::fill_n(s.z.begin() + j * tileStride_, cols, 1.0f);
        std::fill_n(s.id.begin() + j * tileStride_, cols, kNoTriangle);
    }
    const FrameView frame{s.r.data(), s.g.data(), s.b.data(), s.z.data(), s.id.data(), tileStride_};
    KernelParams params = params_;
    const std::size_t lights = shadowScreen_.size();
    auto drawAll = [&](KernelPass pass) {
        params.pass = pass;
        const std::uint32_t end = bins_.start[bin + 1];
        for (std::uint32_t i = bins_.start[bin]; i < end; ++i) {
            const std::uint32_t t = bins_.tris[i];
            if (i + kSetUpPrefetchDistance < end) PrefetchSetUp(bins_.tris[i + kSetUpPrefetchDistance]);
            const int n = TileSpans(walks_[t], x0, x1, y0, y1, s);
            if (n == 0) continue;
            if (shadows_ && shadows_->method == ShadowMethod::kProjected) {
                const int plane = constants_[t].receiver ? shadows_->planeOf[sources_[t]] : -1;
                params.visibility = plane >= 0 ? &s.visPtr[std::size_t(plane) * lights] : nullptr;
            }
            kernel_(params, constants_[t], s.spans.data(), n, frame);
            if (pass != KernelPass::kDepthOnly) {
                s.numSpans += std::size_t(n);
                for (int k = 0; k < n; ++k)
                    s.samplesCovered += std::size_t(s.spans[std::size_t(k)].x1 - s.spans[std::size_t(k)].x0);
            }
        }
    };
    const ShadowMethod method = shadows_ ? shadows_->method : ShadowMethod::kNone;
    if (method == ShadowMethod::kVolume) {
        drawAll(KernelPass::kDepthOnly);
        StencilVolumes(bin, x0, x1, y0, y1, s);
        params.visibility = s.visPtr.data();
        drawAll(KernelPass::kShadeWinners);
    } else {
        if (method == ShadowMethod::kProjected) ProjectedMasks(bin, x0, x1, y0, y1, s);
        drawAll(KernelPass::kShade);
    }
    Resolve(x0, y0, cols, rows, &s);
}

std::vector<Renderer::DepthCandidate> Renderer::DepthCandidates(int i, int j) const {
    std::vector<DepthCandidate> out;
    if (i < 0 || j < 0 || i >= scene_.width || j >= scene_.height) return out;
    const int tileX = i / tileSize_, tileY = j / tileSize_;
    const int x0 = tileX * tileSize_, y0 = tileY * tileSize_;
    const int x1 = std::min(x0 + tileSize_, scene_.width), y1 = std::min(y0 + tileSize_, scene_.height);
    const std::size_t bin = std::size_t(tileY) * std::size_t(tilesX_) + std::size_t(tileX);
    TileScratch s;
    s.spans.resize(std::size_t(tileSize_));
    TilePlane<float> z(std::size_t(tileStride_) + kRowPadding, 1.0f);
    TilePlane<std::uint32_t> id(std::size_t(tileStride_) + kRowPadding, kNoTriangle);
    KernelParams params = params_;
    params.pass = KernelPass::kDepthOnly;
    for (std::uint32_t k = bins_.start[bin]; k < bins_.start[bin + 1]; ++k) {
        const std::uint32_t t = bins_.tris[k];
        const int n = TileSpans(walks_[t], x0, x1, y0, y1, s);
        for (int si = 0; si < n; ++si) {
            SpanInput span = s.spans[std::size_t(si)];
            if (span.y != j - y0 || i - x0 < span.x0 || i - x0 >= span.x1) continue;
            span.y = 0;  // the same span on a row of its own
            std::fill(z.begin(), z.end(), 1.0f);
            std::fill(id.begin(), id.end(), kNoTriangle);
            const FrameView row{nullptr, nullptr, nullptr, z.data(), id.data(), tileStride_};
            kernel_(params, constants_[t], &span, 1, row);
            out.push_back({t, id[std::size_t(i - x0)] == t ? z[std::size_t(i - x0)] : 1.0f});
        }
    }
    return out;
}

static_assert(kResolveNoTriangle == kNoTriangle);

// The tile into the frame by the target's ResolveKernel (vector wide: it runs once per pixel);
// without scratch, the background.
void Renderer::Resolve(int x0, int y0, int cols, int rows, TileScratch* s) {
    ResolveInput in;
    if (s) in.tile = {s->r.data(), s->g.data(), s->b.data(), s->z.data(), s->id.data(), tileStride_};
    in.cols = cols;
    in.rows = rows;
    for (int k = 0; k < 3; ++k) in.background[k] = float(scene_.background[k]);
    auto to8 = [](float v) { return std::uint32_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
    in.background8 = to8(in.background[0]) | to8(in.background[1]) << 8 | to8(in.background[2]) << 16 | 0xFF000000u;
    const std::size_t out = std::size_t(y0) * frameStride_ + std::size_t(x0);
    in.z = z_.data() + out;
    if (format_ == FrameFormat::kFloat) {
        in.r = r_.data() + out;
        in.g = g_.data() + out;
        in.b = b_.data() + out;
        in.id = id_.data() + out;
    } else {
        in.rgba = rgba_.data() + out;
    }
    in.frameStride = std::ptrdiff_t(frameStride_);
    resolve_(in);
}

Image Renderer::ToImage() const {
    Image img(scene_.width, scene_.height, scene_.background);
    const double n = scene_.camera.nearPlane, f = scene_.camera.farPlane;
    // View depth from window depth: perspective z_ndc = A + B/d, orthographic d = n + (f-n) z.
    const double a = (f + n) / (f - n), b = -2 * f * n / (f - n);
    for (int j = 0; j < scene_.height; ++j) {
        for (int i = 0; i < scene_.width; ++i) {
            const std::size_t src = std::size_t(j) * frameStride_ + std::size_t(i), dst = img.Index(i, j);
            bool covered;
            if (format_ == FrameFormat::kFloat) {
                img.rgb[3 * dst] = r_[src];
                img.rgb[3 * dst + 1] = g_[src];
                img.rgb[3 * dst + 2] = b_[src];
                img.triangle[dst] = id_[src];
                covered = id_[src] != kNoTriangle;
            } else {  // no triangle ids in a display frame: coverage only, as triangle 0
                covered = z_[src] < 1.0f;
                for (int c = 0; c < 3; ++c)
                    img.rgb[3 * dst + std::size_t(c)] = double((rgba_[src] >> (8 * c)) & 0xFF) / 255.0;
                img.triangle[dst] = covered ? 0 : kNoTriangle;
            }
            if (!covered) continue;
            const double z = z_[src];
            img.depth[dst] = camera_.perspective ? b / ((2 * z - 1) - a) : n + (f - n) * z;
        }
    }
    return img;
}

Image Render(const Scene& scene, Target target, const Renderer::Faults& faults) {
    Renderer renderer(scene, target, FrameFormat::kFloat, faults);
    renderer.RenderFrame();
    return renderer.ToImage();
}

Image Render(const Scene& scene, Target target, std::shared_ptr<const ShadowGeometry> shadows) {
    Renderer renderer(scene, target, FrameFormat::kFloat, std::move(shadows));
    renderer.RenderFrame();
    return renderer.ToImage();
}

Image Render(const Scene& scene, Target target, RenderStats* stats) {
    Renderer renderer(scene, target);
    renderer.RenderFrame(stats);
    return renderer.ToImage();
}

}  // namespace slr::simd
