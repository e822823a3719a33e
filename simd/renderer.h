// SPDX-License-Identifier: MIT
// The float32 SIMD renderer: shared vertex stage, binning into tiles, exact edge stepping, the
// xsimd span kernel on cache-resident tile buffers.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <vector>

#include "core/camera.h"
#include "core/image.h"
#include "core/vertex_stage.h"
#include "simd/dispatch.h"
#include "simd/shadows.h"
#include "simd/span_kernel.h"
#include "simd/span_walker.h"
#include "simd/worker_pool.h"

namespace slr::simd {

struct RenderStats {
    std::size_t screenTriangles = 0, spans = 0, samplesCovered = 0, tileTriangles = 0;
    VertexStageStats vertex;
};

// What a frame is resolved into. kFloat keeps everything the cross-check compares (float RGB,
// window depth, triangle ids); kRgba8 is a display frame like an OpenGL one (RGBA8, coverage in
// alpha, plus float depth), which is what the llvmpipe peer writes and so what the frame
// benchmarks compare against.
enum class FrameFormat { kFloat, kRgba8 };

// A 64-byte-aligned plane, so that tile rows (64 px apart) start on cache lines. Filled with a
// pattern no frame writes (as an id, 0xFEFEFEFE is beyond any triangle): a pixel the renderer
// fails to write reads the same in every run instead of whatever the allocator returned, so a
// fuzz case that shows it fails the same way while it is reduced.
template <class T>
class AlignedPlane {
public:
    void Resize(std::size_t n) {
        const std::size_t bytes = (n * sizeof(T) + 63) / 64 * 64;
        data_.reset(static_cast<T*>(std::aligned_alloc(64, bytes)));
        std::memset(static_cast<void*>(data_.get()), 0xFE, bytes);
        size_ = n;
    }
    T* data() { return data_.get(); }
    const T* data() const { return data_.get(); }
    T& operator[](std::size_t i) { return data_.get()[i]; }
    const T& operator[](std::size_t i) const { return data_.get()[i]; }
    std::size_t size() const { return size_; }

private:
    struct Free {
        void operator()(T* p) const { std::free(p); }
    };
    std::unique_ptr<T, Free> data_;
    std::size_t size_ = 0;
};

// A std::vector allocator on 64-byte boundaries, for the tile planes: a kernel batch at a
// 16-px offset then covers whole cache lines (malloc promises 16 bytes, so which AVX-512
// accesses split across two lines would depend on allocation history).
template <class T>
struct CacheLineAllocator {
    using value_type = T;
    CacheLineAllocator() = default;
    template <class U>
    CacheLineAllocator(const CacheLineAllocator<U>&) {}
    T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64))); }
    void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(64)); }
    friend bool operator==(const CacheLineAllocator&, const CacheLineAllocator&) { return true; }
    friend bool operator!=(const CacheLineAllocator&, const CacheLineAllocator&) { return false; }
};
template <class T>
using TilePlane = std::vector<T, CacheLineAllocator<T>>;

// Triangles per tile, in submission order: tile t holds tris[start[t] .. start[t + 1]).
struct Bins {
    std::vector<std::uint32_t> start, tris;
    // Working memory of BinTriangles, kept so that binning every frame does not allocate.
    std::vector<std::array<int, 4>> bounds;  // per triangle: tile columns [0, 1), rows [2, 3)
    std::vector<std::uint32_t> fill;
};

// Tiles are square, kDefaultTileSize pixels a side unless the scene sets render.tile_size: at 64
// their five float/uint32 planes (80 KiB) stay in L2 while every triangle that touches the tile
// is drawn, in submission order. Coverage and the depth test's rules do not depend on the size;
// values differ by rounding only (a span's barycentrics are computed at its start in its tile,
// error_budget.h step 1). The fuzzer varies it so that tile bounds, binning across tiles and
// tile-local span ends are exercised in every campaign.
inline constexpr int kDefaultTileSize = 64;
inline constexpr int kMinTileSize = 8, kMaxTileSize = 1024;

// Scope: renders one scene repeatedly (a benchmark renders many frames): the constructor does
// the per-scene work (tessellated world geometry, light tables, materials); RenderFrame does
// the per-frame work (vertex lighting for Gouraud, the vertex stage, triangle set-up, binning,
// per tile: clear, spans, shadows (render.shadows: stencil volumes, projected masks, map
// lookups in the kernel), resolve into the frame. The kernel target is fixed at construction:
// dispatch happens once.
class Renderer {
public:
    Renderer(const Scene& scene, Target target, FrameFormat format = FrameFormat::kFloat);
    // With the scene's shadow geometry built once (BuildShadowGeometry) and shared by renderers
    // of the same scene: it does not depend on the target. Null: the scene has no shadows.
    Renderer(const Scene& scene, Target target, FrameFormat format, std::shared_ptr<const ShadowGeometry> shadows);

    // Test hooks for the fuzzer's proof: another kernel entry (a FaultySpanKernel) or resolve,
    // the span walker's inverted tie-break, and tile spans that stop one sample short of a tile's
    // right edge inside the frame (a fault only frames of several tile columns can show).
    struct Faults {
        SpanFunction kernel = nullptr;
        ResolveFunction resolve = nullptr;
        bool invertedTieBreak = false;
        bool tileSpanEnd = false;
    };
    Renderer(const Scene& scene, Target target, FrameFormat format, const Faults& faults);
    Renderer(const Scene& scene, Target target, FrameFormat format, std::shared_ptr<const ShadowGeometry> shadows,
             const Faults& faults);

    // How shadow volumes are counted: z-fail (Carmack's reverse: faces behind the surface; right
    // with the camera inside a volume; the default) or z-pass (faces in front of it: the
    // textbook's first algorithm, wrong wherever the camera starts inside a volume). For tests
    // and the pictures that show the difference.
    enum class StencilCounting { kZFail, kZPass };
    void SetStencilCounting(StencilCounting counting) { stencilCounting_ = counting; }

    void RenderFrame(RenderStats* stats = nullptr);
    // Frames drawn by this many threads (vertex lighting, the vertex stage, triangle set-up,
    // binning and tiles; only the bins' layout, a pass over tiles, stays on one); the frame is
    // identical for any count.
    void SetThreads(int threads);
    // Frames drawn by the threads of a pool that outlives the renderer (and may serve others,
    // one frame at a time): a caller that makes a renderer per scene, like the fuzzer, keeps
    // its helper threads awake from one scene to the next instead of starting new ones.
    void UsePool(std::shared_ptr<WorkerPool> pool);
    // The pool's helper threads onto CPUs (WorkerPool::PinHelpers: helper w on cpus[w]), e.g. to
    // time two threads on two given cores; until SetThreads changes the count.
    bool PinHelpers(const std::vector<int>& cpus) { return pool_->PinHelpers(cpus); }
    // The frame as an Image; view depth derived from the window depth (error_budget.h).
    Image ToImage() const;
    // Gouraud vertex colours (float arithmetic), per world vertex; front and back lit.
    void LightVertices(std::vector<Vec3>& front, std::vector<Vec3>* back);

    Target target() const { return target_; }
    int tileSize() const { return tileSize_; }
    // How often the pool's helpers took part in this renderer's parallel stages so far (a busy
    // machine may leave the caller to do a frame alone: WorkerPool::RunAvailable).
    std::uint64_t HelperRuns() const { return pool_->participation().helperRuns - helperRunsBefore_; }

    // For the depth-test oracle, after a one-thread RenderFrame: every triangle of the frame
    // that covers pixel (i, j) and the depth its depth test compared there, computed by the
    // kernel's depth-only pass on that triangle's span in that tile alone; in submission order
    // (the frame's triangle numbers), nearest not yet decided.
    struct DepthCandidate {
        std::uint32_t triangle;
        float z;
    };
    std::vector<DepthCandidate> DepthCandidates(int i, int j) const;

private:
    void RunFrontEnd(const VertexColours& colours);
    void SetUpTriangle(const ScreenGeometry& g, std::size_t local, std::size_t t, bool perspective);
    // One thread's working planes for a tile, with row padding for the kernel's full batches
    // (tileStride_ = tileSize_ + 2 kRowPadding).
    struct alignas(64) TileScratch {  // (its own cache lines: each thread counts spans in its own)
        TilePlane<float> r, g, b, z;
        TilePlane<std::uint32_t> id;
        std::vector<SpanInput> spans;  // one triangle's spans in the current tile
        std::size_t numSpans = 0, samplesCovered = 0;
        std::vector<TilePlane<float>>
            vis;  // shadow visibility planes (volume: per light; projected: per plane and light)
        std::vector<const float*> visPtr;
        TilePlane<std::int16_t> stencil;
    };
    void DrawTile(int tileX, int tileY, TileScratch& scratch);
    void PrefetchSetUp(std::uint32_t t) const;  // triangle t's walk and constants, into the cache
    // Orders the tile phase (see RenderFrame): each thread's covered tiles, then the empty ones.
    void LayOutBins();
    void BalanceChunks();
    void SplitChunks();
    // A triangle's walk set-up, computed once per frame (it is walked in every tile it
    // touches): its edges, and its barycentrics over the interpolation positions.
    struct TriangleWalk {
        SpanWalker::Setup edges;
        double p0x, p0y, ex1, ey1, ex2, ey2, invArea;
        float db1, db2;
    };
    static TriangleWalk PrepareWalk(const ScreenGeometry& g, std::uint32_t t, bool invertedTieBreak);
    // The triangle's spans within the tile, with barycentrics, into scratch.spans; their number.
    int TileSpans(const TriangleWalk& walk, int x0, int x1, int y0, int y1, TileScratch& scratch) const;
    void StencilVolumes(std::size_t bin, int x0, int x1, int y0, int y1, TileScratch& scratch) const;
    void ProjectedMasks(std::size_t bin, int x0, int x1, int y0, int y1, TileScratch& scratch) const;
    void Resolve(int x0, int y0, int cols, int rows, TileScratch* scratch);

    const Scene& scene_;
    Target target_;
    SpanFunction kernel_;
    ResolveFunction resolve_;
    bool invertedTieBreak_ = false, tileSpanEndFault_ = false;
    StencilCounting stencilCounting_ = StencilCounting::kZFail;
    WorldGeometry world_;
    CameraTransform camera_;
    CameraTransform maskCamera_;  // camera_ with the near plane halved (projected shadow masks)
    KernelParams params_;
    std::vector<float> lightData_;  // SoA backing store of params_.lights
    std::vector<MaterialConstants> materials_;
    std::vector<Vec3> front_, back_;

    // Per frame (kept from frame to frame for their memory).
    std::vector<VertexStageWorkspace> vertexWorkspaces_;  // one per thread
    // Per thread: the screen geometry of its range of triangles, which only its own set-up reads.
    // On cache lines of their own: every vertex appended moves the end of a vector, and two
    // threads' vector headers side by side would share a line.
    struct alignas(64) PartialGeometry {
        ScreenGeometry geometry;
    };
    std::vector<PartialGeometry> partialGeometry_;
    // The front end's chunks of the world's triangles and vertices, one per thread, in order,
    // sized by BalanceChunks; who did what with each this frame (RunFrontEnd).
    struct FrontEndChunk {
        double share = 1, vertexShare = 1;           // of the mesh's triangles, vertices
        std::size_t worldBegin = 0, worldEnd = 0;    // its world triangles
        std::size_t vertexBegin = 0, vertexEnd = 0;  // its world vertices (to light)
        std::size_t localBegin = 0, localEnd = 0;    // its screen triangles in madeBy's geometry
        std::size_t madeBy = 0, setUpBy = 0;         // the threads that ran its vertex stage, its set-up
        std::size_t first = 0;                       // the frame's number of its first screen triangle
        double milliseconds = 0;                     // its vertex stage and set-up took
        double lightMilliseconds = 0;                // its vertices' lighting took
    };
    struct FrontEnd {
        std::vector<FrontEndChunk> chunks;
        std::vector<std::vector<std::uint32_t>> ownChunks;    // per thread: the chunks it takes first
        std::vector<std::vector<std::uint32_t>> madeChunks;   // per thread: the chunks it ran
        std::vector<std::vector<std::uint32_t>> setUpChunks;  // per thread: the chunks it set up
        // Per chunk, tileStride entries: its triangles per tile, then (LayOutBins) its next place.
        TilePlane<std::uint32_t> tileCounts;
        std::size_t tileStride = 0;
        std::vector<std::uint32_t> perWorker;  // LayOutBins' tally
    } frontEnd_;
    // The tile phase's work lists (LayOutBins) and a counter per list, on its own line.
    struct TileSchedule {
        std::vector<std::vector<std::uint32_t>> covered;  // per thread: the tiles whose triangles are mostly its own
        std::vector<std::uint32_t> empty;                 // tiles with no triangle: the background
        struct alignas(64) Counter {
            std::atomic<std::size_t> next{0};
        };
        std::unique_ptr<Counter[]> next;  // per covered list, then one for empty
    };
    TileSchedule schedule_;
    std::vector<TriangleConstants> constants_;
    std::vector<TriangleWalk> walks_;
    std::vector<std::uint32_t> sources_;  // per triangle: its world triangle
    // With several threads, two sets of the set-up above alternate frame by frame (RenderFrame):
    // this is the other one.
    struct SpareSetUp {
        std::vector<TriangleConstants> constants;
        std::vector<std::uint32_t> sources;
        std::vector<TriangleWalk> walks;
        std::vector<std::array<int, 4>> bounds;
    } spare_;
    Bins bins_;
    std::shared_ptr<const ShadowGeometry> shadows_;
    std::vector<ScreenGeometry> shadowScreen_;  // per light sample: its volume or projected triangles
    std::vector<Bins> shadowBins_;
    RenderStats stats_;

    // Output planes, row-major, frameStride_ elements per row (a multiple of 16).
    FrameFormat format_;
    std::size_t frameStride_ = 0;
    AlignedPlane<float> r_, g_, b_, z_;
    AlignedPlane<std::uint32_t> id_, rgba_;
    std::vector<TileScratch> scratch_;  // one per thread
    int threads_ = 1;
    std::shared_ptr<WorkerPool> pool_;
    std::uint64_t helperRunsBefore_ = 0;  // the pool's count when this renderer took it
    void ConfigureThreads();  // per-thread state for pool_'s size
    int tileSize_ = kDefaultTileSize;
    std::ptrdiff_t tileStride_ = kDefaultTileSize + 2 * kRowPadding;
    int tilesX_ = 0, tilesY_ = 0;
};

// Bins of tiles tileSize pixels a side.
Bins BinTriangles(const ScreenGeometry& geometry, int width, int height, int tileSize, int tilesX, int tilesY);
// The same into bins, reusing its memory.
void BinTriangles(const ScreenGeometry& geometry, int width, int height, int tileSize, int tilesX, int tilesY,
                  Bins& bins);
// Its two parts: the tile columns [0, 1) and rows [2, 3) that triangle t's covered-sample
// bounding box touches (per triangle, so in parallel), and the counting sort of bins.bounds.
std::array<int, 4> TileBounds(const ScreenGeometry& geometry, std::size_t t, int width, int height, int tileSize);
void SortIntoBins(int tilesX, int tilesY, Bins& bins);

// Convenience: one frame.
Image Render(const Scene& scene, Target target, RenderStats* stats = nullptr);
// The scene's shadow geometry in the kernel's light order, or null when it has no shadows.
std::shared_ptr<const ShadowGeometry> BuildShadowGeometry(const Scene& scene);
Image Render(const Scene& scene, Target target, std::shared_ptr<const ShadowGeometry> shadows);
Image Render(const Scene& scene, Target target, const Renderer::Faults& faults);

}  // namespace slr::simd
