// SPDX-License-Identifier: MIT
// The SIMD renderer's state and its stages, private to simd/. A frame runs the stages in the
// order of Renderer::RenderFrame; each lives in a file of its own:
//   vertex_lighting.cpp  Gouraud's vertex colours
//   front_end.cpp        the vectorised vertex stage, triangle set-up and tile counts, by chunks
//   triangle_setup.cpp   one triangle's kernel constants and edge walk; its spans in a tile
//   binning.cpp          triangles into tiles (counting sort, submission order kept)
//   shadow_passes.cpp    shadow geometry to screen; per tile stencil volumes, projected masks
//   tiles.cpp            per tile: clear, spans through the kernel, resolve into the frame
//   thread_policy.cpp    how the work is shared between threads (chunks, tile lists)
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <vector>

#include "core/camera.h"
#include "core/polygon_scan.h"
#include "core/vertex_stage.h"
#include "simd/binning.h"
#include "simd/huge_pages.h"
#include "simd/kernel_abi.h"
#include "simd/renderer.h"
#include "simd/shadows.h"
#include "simd/span_kernel.h"
#include "simd/span_walker.h"
#include "simd/worker_pool.h"

namespace slr::simd {

// A 64-byte-aligned plane (on huge pages from a megabyte), so that tile rows (64 px apart)
// start on cache lines. Filled with a pattern no frame writes (as an id, 0xFEFEFEFE is beyond
// any triangle): a pixel the renderer fails to write reads the same in every run instead of
// whatever the allocator returned, so a fuzz case that shows it fails the same way while it
// is reduced.
template <class T>
class AlignedPlane {
public:
    void Resize(std::size_t n) {
        const std::size_t bytes = (n * sizeof(T) + 63) / 64 * 64;
        data_.reset();
        data_ = std::unique_ptr<T, Free>(static_cast<T*>(AllocateHugePages(bytes)), Free{bytes});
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
        std::size_t bytes = 0;
        void operator()(T* p) const { FreeHugePages(p, bytes); }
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

// One thread's working planes for a tile, with row padding for the kernel's full batches
// (tileStride = tileSize + 2 kRowPadding).
struct alignas(64) TileScratch {  // (its own cache lines: each thread counts spans in its own)
    TilePlane<float> r, g, b, z;
    TilePlane<std::uint32_t> id;
    std::vector<SpanInput> spans;  // one triangle's spans in the current tile
    std::size_t numSpans = 0, samplesCovered = 0;
    std::vector<TilePlane<float>> vis;  // shadow visibility (volume: per light; projected: per plane and light)
    std::vector<const float*> visPtr;
    TilePlane<std::int16_t> stencil;
    std::vector<float> polygonLightColours;  // a scanned polygon's span: its light terms (Gouraud)
};

// A triangle's walk set-up, computed once per frame (it is walked in every tile it touches):
// its edges, and its barycentrics over the interpolation positions.

// A triangle the front end kept, in the frame's order: unclipped, its corners are world vertices
// (as ProjectedVertices has them; ordered as ScreenTriangle's, lit for its side); clipped, v[0]
// is its triangle in the thread's clipped geometry (the shared stage's).
struct KeptTriangle {
    std::array<std::uint32_t, 3> v;
    std::uint32_t source;  // world triangle
    bool backFacing, snappedInterpolation, clipped;
};

// Every world vertex as the vectorised vertex stage projected it (VertexProjectionKernel), per
// frame; the positions it reads, per scene (planes padded by a batch).
struct ProjectedVertices {
    std::vector<double> px, py, pz;  // world positions
    std::vector<ProjectedVertex> vertices;
};

// The front end's chunks are timed, to balance them to each thread's pace (BalanceChunks).
using Clock = std::chrono::steady_clock;
inline double Milliseconds(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

// The front end's chunks of the world's triangles and vertices, one per thread, in order, sized
// by BalanceChunks; who did what with each this frame (RunFrontEnd).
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
    // Per thread: the triangles it kept of its chunks, which only its own set-up reads, and
    // the screen geometry the shared stage made of the triangles it clipped. On cache lines of
    // their own: every triangle appended moves the end of a vector, and two threads' vector
    // headers side by side would share a line.
    struct alignas(64) PartialGeometry {
        std::vector<KeptTriangle> kept;
        ScreenGeometry clipped;
        bool clipping = false;  // the thread's vertex stage started this frame (for clipped triangles)
        // Gouraud with shadows: per light sample, the same triangles clipped with that light's
        // term as the colours (the stage is deterministic: triangle k of each is clipped's k).
        std::vector<ScreenGeometry> lightClipped;
        std::vector<VertexStageRunner> lightStages;
        std::vector<VertexStageStats> lightCounts;  // (not the frame's: the stage above counts)
    };
    std::vector<PartialGeometry> partialGeometry;
    std::vector<VertexStageRunner> vertexStages;  // one per thread
};

// The tile phase's work lists (LayOutBins) and a counter per list, on its own line.
struct TileSchedule {
    std::vector<std::vector<std::uint32_t>> covered;  // per thread: the tiles whose triangles are mostly its own
    std::vector<std::uint32_t> empty;                 // tiles with no triangle: the background
    struct alignas(64) Counter {
        std::atomic<std::size_t> next{0};
    };
    std::unique_ptr<Counter[]> next;  // per covered list, then one for empty
};

// A scanned polygon's fan triangle: which polygon, and its window-depth plane in double (its
// depths are the fan triangle's own; the polygon gives the other slots, PolygonSpanConstants).
struct PolygonPiece {
    std::int32_t polygon = WorldGeometry::kNoPolygon;
    double z0 = 0, dz1 = 0, dz2 = 0;  // at vertex 0, and to vertices 1 and 2
};

// A screen triangle's set-up as the tiles read it, its walk and then its kernel constants, on
// cache lines of its own: five lines per triangle, where two arrays of the records apart had
// each record's ends on lines shared with its neighbours (about seven lines read per triangle).
struct alignas(64) TriangleSetUp {
    TriangleWalk walk;
    TriangleConstants constants;
};

// The triangle set-up of a frame, per screen triangle in the frame's order.
struct FrameSetUp {
    std::vector<TriangleSetUp, HugePageAllocator<TriangleSetUp>> triangles;
    std::vector<std::uint32_t> sources;  // per triangle: its world triangle
    std::vector<PolygonPiece> pieces;    // per triangle, in frames with scanned polygons (else empty)
    // Gouraud with shadows: per triangle, kLightColourFloats per light sample (its constants'
    // lightColours point here); else empty.
    std::vector<float> lightColours;
};

// Gouraud's vertex inputs as the kernel reads them (float, structure of arrays, padded by a
// batch), made once per scene, and its outputs.
struct VertexLightingPlanes {
    VertexLightingPlanes() = default;
    VertexLightingPlanes(const WorldGeometry& world, bool twoSided);
    std::vector<float> x, y, z, nx, ny, nz;
    std::vector<std::int32_t> material;
    std::vector<float> frontR, frontG, frontB, backR, backG, backB;
};

// The frame's output planes, row-major, stride elements per row (a multiple of 16).
struct FramePlanes {
    FrameFormat format = FrameFormat::kFloat;
    std::size_t stride = 0;
    AlignedPlane<float> r, g, b, z;
    AlignedPlane<std::uint32_t> id, rgba;
};

struct RendererState {
    // Per scene (the constructor: renderer.cpp).
    RendererState(const Scene& scene, Target target, FrameFormat format, std::shared_ptr<const ShadowGeometry> shadows);
    const Scene& scene;
    Target target;
    SpanFunction kernel;
    ResolveFunction resolve;
    VertexLightingFunction lightVertices;
    VertexProjectionFunction projectVertices;
    TileSpansFunction tileSpans;
    ClearTileFunction clearTile;
    // The stages below the kernel that Renderer::Stages may replace: a triangle's spans in a tile,
    // a shadow triangle's, a scanned polygon's span constants.
    TileSpansOfFunction triangleSpans, shadowSpans;
    PolygonSpanFunction polygonSpan;
    Renderer::StencilCounting stencilCounting = Renderer::StencilCounting::kZFail;
    // GuardRowPadding: each tile's rows past its last pixel filled with kPaddingCanary before its
    // spans are drawn and checked after; the first change found (a kernel wrote outside its spans).
    bool guardPadding = false;
    std::mutex paddingLock;
    std::string paddingViolation;
    WorldGeometry world;
    CameraTransform camera;
    CameraTransform maskCamera;  // camera with the near plane halved (projected shadow masks)
    KernelParams params;
    std::vector<float> lightData;  // SoA backing store of params.lights
    std::vector<MaterialConstants> materials;
    VertexLightingPlanes vertexLighting;  // Gouraud only
    ProjectedVertices projected;
    std::shared_ptr<const ShadowGeometry> shadows;
    int tileSize = kDefaultTileSize;
    std::ptrdiff_t tileStride = kDefaultTileSize + 2 * kRowPadding;
    int tilesX = 0, tilesY = 0;

    // Per frame (kept from frame to frame for their memory).
    std::vector<Vec3> front, back;  // Gouraud's vertex colours (with shadows: the ambient term)
    // Gouraud with shadows: per light sample (kernel order), its term at each world vertex.
    std::vector<std::vector<Vec3>> lightFront, lightBack;
    std::vector<MaterialConstants> materialsWithoutAmbient;  // (for lighting one term alone)
    // and each light's scanned polygons and rows (3 colour values), per light sample.
    std::vector<std::vector<ScreenPolygon>> lightPolygons;
    std::vector<std::vector<PolygonRows>> lightPolygonRows;
    std::vector<ScreenPolygon> polygons;   // per world polygon (ProjectPolygons)
    std::vector<PolygonRows> polygonRows;  // per scanned polygon: its rows, over polygonSlots
    std::array<int, kNumSlots> polygonSlots{};
    int numPolygonSlots = 0;
    bool anyScanned = false;
    FrontEnd frontEnd;
    FrameSetUp setUp;
    // With several threads, two set-ups alternate frame by frame (AlternateSetUps): the other.
    FrameSetUp spareSetUp;
    std::vector<std::array<int, 4>> spareBounds;
    Bins bins;
    TileSchedule schedule;
    std::vector<ScreenGeometry> shadowScreen;  // per light sample: its volume or projected triangles
    std::vector<Bins> shadowBins;
    RenderStats stats;
    FramePlanes frame;
    // Renderer::VolumeVisibility's stencil counts per tile (per light, per sample), this frame's.
    mutable std::map<std::size_t, std::vector<int>> stencilOracle;

    // Threads.
    std::vector<TileScratch> scratch;  // one per thread
    int threads = 1;
    std::shared_ptr<WorkerPool> pool;
    std::uint64_t helperRunsBefore = 0;  // the pool's count when this renderer took it
};

// vertex_lighting.cpp
void LightVertices(RendererState& state, std::vector<Vec3>& front, std::vector<Vec3>* back);
// Gouraud with shadows: front/back get the ambient term, lightFront/lightBack each light's.
void LightVertexTerms(RendererState& state);
// The vertex colours of light sample l's term (as FrameColours' for the whole colour).
VertexColours LightColours(const RendererState& state, std::size_t l);
// front_end.cpp
void MakeProjectionPlanes(RendererState& state);
void RunFrontEnd(RendererState& state, const VertexColours& colours);
using Corners = std::array<ScreenVertex, 3>;
// A kept triangle's corners: copies of the projected vertices into scratch, or pointers into the
// clipped geometry.
std::array<const ScreenVertex*, 3> CornersOf(const RendererState& state, const VertexColours& colours,
                                             const FrontEnd::PartialGeometry& part, const KeptTriangle& kept,
                                             Corners& scratch);
// renderer.cpp
// The frame's Gouraud vertex colours (LightVertices' planes), or none.
VertexColours FrameColours(const RendererState& state);
// triangle_setup.cpp
void PrepareWalk(const std::array<const ScreenVertex*, 3>& v, bool snappedInterpolation, TriangleWalk& walk,
                 SpanWalker::Division division);
TriangleWalk PrepareWalk(const ScreenGeometry& g, std::uint32_t t);
// One screen triangle's kernel constants, walk and polygon piece (piece null: no scanned
// polygons in the frame); the frame's divisions are kShifts, the oracle's kInteger.
void SetUpTriangle(const RendererState& state, const std::array<const ScreenVertex*, 3>& v, std::uint32_t source,
                   bool backFacing, bool snappedInterpolation, std::uint32_t t, bool perspective,
                   TriangleConstants& constants, TriangleWalk& walk, PolygonPiece* piece,
                   SpanWalker::Division division = SpanWalker::Division::kShifts);
// The same for a triangle of projected vertices (world vertices `corners`, as KeptTriangle has
// them), read in place: the ScreenVertex the shared stage would make of each is not built.
void SetUpProjectedTriangle(const RendererState& state, const VertexColours& colours,
                            const std::array<std::uint32_t, 3>& corners, bool backFacing, std::uint32_t source,
                            bool snappedInterpolation, std::uint32_t t, bool perspective, TriangleConstants& constants,
                            TriangleWalk& walk, PolygonPiece* piece);
// Gouraud with shadows: a triangle's light terms (kLightColourFloats per light sample) into
// out, from its world vertices' terms (unclipped) or from the thread's per-light clipped
// geometry (triangle `clipped` of part.lightClipped[l]).
void SetUpProjectedLightColours(const RendererState& state, const std::array<std::uint32_t, 3>& corners,
                                bool backFacing, bool perspective, float* out);
void SetUpClippedLightColours(const RendererState& state, const FrontEnd::PartialGeometry& part, std::uint32_t clipped,
                              bool perspective, float* out);
// The triangle's spans within the tile, with barycentrics, into scratch.spans; their number.
// Span `span` (tile coordinates, the tile's corner at x0, y0) of piece t of a scanned polygon,
// re-expressed for the kernel: `out`, holding t's constants, gets the textbook's start values
// at the span's first sample (a0) and steps per pixel (d1, d2 = 0) in the slots the polygon
// gives and depth's, and the span counts samples (b1 = 0, db1 = 1, b2 = db2 = 0), so that slot
// A = a0 + k d1 at its k-th sample. False (nothing changed) for a row outside the polygon's rows.
// With Gouraud's light terms, lightScratch (kLightColourFloats per light sample) receives
// theirs and out.lightColours points to it.
bool PolygonSpanConstants(const RendererState& state, std::uint32_t t, int x0, int y0, SpanInput& span,
                          TriangleConstants& out, float* lightScratch);
// The scanned polygons and their rows for this frame's vertex colours (RenderFrame).
void ScanPolygons(RendererState& state, const VertexColours& colours);

int TileSpans(const RendererState& state, const TriangleWalk& walk, int x0, int x1, int y0, int y1,
              TileScratch& scratch);
// binning.cpp
void LayOutBins(RendererState& state);
// shadow_passes.cpp
void ProjectShadowGeometry(RendererState& state);
void StencilVolumes(const RendererState& state, std::size_t bin, int x0, int x1, int y0, int y1, TileScratch& scratch);
void ProjectedMasks(const RendererState& state, std::size_t bin, int x0, int x1, int y0, int y1, TileScratch& scratch);
// tiles.cpp
void DrawTiles(RendererState& state);
void DrawTile(RendererState& state, int tileX, int tileY, TileScratch& scratch);
void Resolve(RendererState& state, int x0, int y0, int cols, int rows, TileScratch* scratch);
std::vector<Renderer::DepthCandidate> DepthCandidates(const RendererState& state, int i, int j);
std::vector<float> VolumeVisibility(const RendererState& state, int i, int j);
Image ToImage(const RendererState& state);
// thread_policy.cpp
void ConfigureThreads(RendererState& state);
void AlternateSetUps(RendererState& state);
void BalanceChunks(RendererState& state);
void SplitChunks(RendererState& state);

}  // namespace slr::simd
