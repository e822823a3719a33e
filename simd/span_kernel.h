// SPDX-License-Identifier: MIT
// The SIMD span kernel's interface: safe to include from any translation unit.
//
// This header must not mention xsimd::batch<..., Arch> (that type exists only in TUs compiled
// with the matching -m flags) and must not include GLM or other non-arch inline code, so that
// the per-ISA objects in simd/arch/ export nothing but the kernel instantiations.
#pragma once

#include <cstddef>
#include <cstdint>

#include <xsimd/xsimd.hpp>

#include "core/varyings.h"

namespace slr::simd {

// A one-lane build of the same kernel body with plain float arithmetic (simd/arch/span_scalar.cpp):
// the baseline that the benchmarks divide by, and a target of its own.
struct ScalarArch {
    static constexpr const char* name() { return "scalar"; }
};

// Interpolant slots of TriangleConstants. In perspective interpolation the varyings (position,
// normal, colour) are stored premultiplied by q = 1/w; z and q are always screen-linear.
// The varyings keep the vertex stage's layout (core/varyings.h) after z and q.
enum Slot : int {
    kSlotZ = 0,  // window depth
    kSlotQ = 1,  // 1/w
    kSlotFirstVarying = 2,
    kSlotPosition = kSlotFirstVarying + kVaryingPosition,
    kSlotNormal = kSlotFirstVarying + kVaryingNormal,
    kSlotColour = kSlotFirstVarying + kVaryingColour,
    kNumSlots = kSlotFirstVarying + kNumVaryings,
};

enum class KernelShading : int { kFlat, kGouraud, kPhong };

// The varying slots [first, end) a shading reads besides z and q: Gouraud its colour, flat its
// position (the face normal is per triangle), Phong position and normal. The set-up fills only
// these (and z, q); the others stay 0.
constexpr int FirstVaryingSlot(KernelShading s) { return s == KernelShading::kGouraud ? kSlotColour : kSlotPosition; }
constexpr int EndVaryingSlot(KernelShading s) {
    return s == KernelShading::kPhong  ? kSlotNormal + 3
           : s == KernelShading::kFlat ? kSlotPosition + 3
                                       : kSlotColour + 3;
}

// Gouraud with shadows: each light sample's term is interpolated apart, 9 floats per light
// sample (kernel order) at TriangleConstants::lightColours + kLightColourFloats l: a0 r g b,
// d1 r g b, d2 r g b (times q in perspective interpolation, as the slots); the colour slot then
// holds the ambient term alone.
inline constexpr int kLightColourFloats = 9;

// Scope: one screen triangle, as the kernel interpolates it: a value at vertex 0 and its
// differences to vertices 1 and 2, per slot; A(p) = a0 + b1(p) d1 + b2(p) d2 with barycentrics
// b1, b2 from the exact integer edge functions.
struct TriangleConstants {
    float a0[kNumSlots];
    float d1[kNumSlots];
    float d2[kNumSlots];
    float faceNormal[3];
    std::uint32_t id = 0;
    int material = 0;
    bool receiver = false;
    const float* lightColours = nullptr;  // Gouraud with shadows (kLightColourFloats), else null
};

// One row's covered samples [x0, x1) of a triangle, and the barycentrics of vertices 1 and 2 at
// the centre of pixel x0 with their change per pixel.
struct SpanInput {
    int y = 0, x0 = 0, x1 = 0;
    float b1 = 0, b2 = 0, db1 = 0, db2 = 0;
};

struct MaterialConstants {
    float ambient[3];  // Ia * ka
    float kd[3];
    float ks[3];
    float n;
};

// Light samples as structure-of-arrays: directional lights first, then point lights.
struct LightTable {
    int numDirectional = 0, numPoint = 0;
    const float* x = nullptr;  // directional: unit vector to the light; point: position
    const float* y = nullptr;
    const float* z = nullptr;
    const float* r = nullptr;  // intensity
    const float* g = nullptr;
    const float* b = nullptr;
    const float* attenuation = nullptr;  // point: l of 1/(r + l), 0 = none
};

// Shadows as the kernel sees them (docs/design.md section 4):
//  kPlanes: a visibility plane per light sample (1 lit, 0 shadowed), laid out like the frame,
//           computed before shading (stencil shadow volumes, projected shadow masks);
//  kMaps:   a shadow map per light sample, looked up per lane (with bias and PCF).
enum class KernelShadows : int { kNone, kPlanes, kMaps };

// What a pass over the spans does: the whole job; or, for stencil shadow volumes (which need
// the scene's depth first), a depth-only pass, then shading of the winners it left.
enum class KernelPass : int { kShade, kDepthOnly, kShadeWinners };

struct ShadowMaps {
    int size = 0;
    float bias = 0;
    int pcf = 0;
    const float* depth = nullptr;          // all faces, size*size each
    const float* faceMatrix = nullptr;     // per face 16 floats: rows X, Y, W, D of texel space
    const int* firstFace = nullptr;        // per light sample: its first face
    const int* cube = nullptr;             // per light sample: 1 for a cube (point light), 0 for one face
    const float* lightPosition = nullptr;  // per light sample: xyz (cube face selection)
};

struct KernelParams {
    KernelShading shading = KernelShading::kPhong;
    KernelShadows shadows = KernelShadows::kNone;
    KernelPass pass = KernelPass::kShade;
    const float* const* visibility = nullptr;  // kPlanes: per light sample, same stride as the frame
    bool receiversOnly = false;                // kPlanes: projected shadows fall on receivers only
    ShadowMaps maps;
    bool perspectiveInterpolation = true;
    bool perspectiveCamera = true;
    bool blinn = false;
    bool twoSided = true;
    float eye[3] = {0, 0, 0};
    float viewVector[3] = {0, 0, 1};  // orthographic V = -forward
    LightTable lights;
    const MaterialConstants* materials = nullptr;
};

// The varying slots the set-up fills for a frame: the shading's, and for Gouraud with shadow
// maps the position as well (where the lookup is made).
inline int FirstSetUpSlot(const KernelParams& p) {
    return p.shading == KernelShading::kGouraud && p.shadows == KernelShadows::kMaps ? int(kSlotPosition)
                                                                                     : FirstVaryingSlot(p.shading);
}
inline int EndSetUpSlot(const KernelParams& p) { return EndVaryingSlot(p.shading); }
// Whether the frame's triangles carry TriangleConstants::lightColours.
inline bool GouraudLightTerms(const KernelParams& p) {
    return p.shading == KernelShading::kGouraud && p.shadows != KernelShadows::kNone;
}

// Planar float framebuffer rows. Every row has at least (batch size - 1) floats of padding
// after the last pixel, so that a full batch starting at any pixel of the row stays inside it.
struct FrameView {
    float* r = nullptr;
    float* g = nullptr;
    float* b = nullptr;
    float* z = nullptr;  // window depth, cleared to 1 (view depth is derived from it on output)
    std::uint32_t* id = nullptr;
    std::ptrdiff_t stride = 0;  // elements per row
};
inline constexpr int kRowPadding = 16;  // >= the widest batch

// Scope: depth-tests, interpolates, shades and writes the samples of one span. The last batch
// of a span runs the same body with the lanes past x1 masked off (no scalar tail). Does not:
// coverage (the caller's spans are exact), clipping, vertex lighting.
// Takes all the spans of one triangle in a tile at once, so that the per-triangle set-up
// (constants into registers, mode dispatch) is paid once, not per row.
struct SpanKernel {
    template <class Arch>
    void operator()(Arch, const KernelParams& params, const TriangleConstants& tri, const SpanInput* spans,
                    int numSpans, const FrameView& frame) const;
};

// Faults the fuzzer's tests plant in a test-only build of the kernel (tests/fuzz/), to prove that
// the fuzzer finds them. Production code instantiates the kernel with none of them.
enum KernelFault : unsigned {
    kFaultNone = 0,
    kFaultDropAttenuation = 1,  // point-light attenuation ignored
    kFaultSpanEnd = 2,          // one sample past the span's end written
    kFaultNoRenormalize = 4,    // Phong's interpolated normal used without normalising
    kFaultLaneMask = 8,         // the last lane of every batch never written
    kFaultDepthTie = 16,        // an exact depth tie goes to the later triangle (<= for <), both passes
};

// The kernel with planted faults (test-only instantiations, see tests/fuzz/faulty_kernel.cpp).
template <unsigned kFaults>
struct FaultySpanKernel {
    template <class Arch>
    void operator()(Arch, const KernelParams& params, const TriangleConstants& tri, const SpanInput* spans,
                    int numSpans, const FrameView& frame) const;
};

// The specular exponents the kernel's pow takes by binary exponentiation: the integers
// 1..65535 (returned); 0 for any other n, which goes by exp2(n log2 x). The error budget
// (step 6) makes the same choice. constexpr and always inlined: no out-of-line copy compiled
// with one target's flags can be shared with another (docs/design.md section 6, "one target per object").
[[gnu::always_inline]] constexpr unsigned PowIntegerExponent(float n) {
    return n >= 1.0f && n <= 65535.0f && float(unsigned(n)) == n ? unsigned(n) : 0u;
}

// Test entry: the kernel's pow(x, n) on count values (count a multiple of the batch size).
struct PowKernel {
    template <class Arch>
    void operator()(Arch, const float* x, float n, float* out, int count) const;
};

// Test entry: the kernel's elementary operations as each target does them (Lanes<Arch>), lane
// by lane over count values (a multiple of the batch size): a / b, 1/sqrt(a), floor(a) and
// truncation of a to int32 (INT_MIN for NaN and out-of-range lanes, as x86 gives).
struct ArithmeticProbeKernel {
    template <class Arch>
    void operator()(Arch, const float* a, const float* b, float* quotient, float* invSqrt, std::int32_t* floored,
                    std::int32_t* truncated, int count) const;
};

// Test entry: every other operation of Lanes<Arch> (simd/kernel/lanes.h) lane by lane over count
// values (a multiple of 16), so that each is checked against its definition on every target
// (tests/simd/lanes_test.cpp). mask: the mask operand's lanes (nonzero: set). The outputs
// `stored`, `storedInt` and `storedLanes` are filled by the caller first: only the operation's
// lanes may change. `streamed` is 64-byte aligned. AVX-512 only: loadedLanes (a's lanes of
// `bits`, -1 elsewhere) and storedLanes (a's lanes of mask and `bits`).
struct LanesProbeInput {
    int count = 0;
    const float *a = nullptr, *b = nullptr, *c = nullptr;
    const std::int32_t *ia = nullptr, *ib = nullptr, *mask = nullptr;
    const std::int32_t* index = nullptr;  // into table, for the gather
    const float* table = nullptr;
    std::uint32_t bits = 0;
    float *fma = nullptr, *fms = nullptr, *fnma = nullptr, *gathered = nullptr, *abs = nullptr, *select = nullptr;
    float *toFloat = nullptr, *bitsRoundTrip = nullptr, *intEq = nullptr;
    std::int32_t *min = nullptr, *max = nullptr, *asInt = nullptr;
    std::int32_t* none = nullptr;        // per batch of the target: 1 if no lane of mask is set
    std::int32_t* batchLanes = nullptr;  // the target's lanes per batch
    float* stored = nullptr;
    std::int32_t* storedInt = nullptr;
    float* streamed = nullptr;
    float *loadedLanes = nullptr, *storedLanes = nullptr;
};
struct LanesProbeKernel {
    template <class Arch>
    void operator()(Arch, const LanesProbeInput& in) const;
};

// Scope: Gouraud's vertex colours, lit by the span kernel's own lighting function (the same
// arithmetic as a Phong sample's: error_budget.h step 10), from float positions and unit normals
// (structure of arrays), each vertex with its material; front lit with N, back with -N (when
// the back planes are given). Reads up to a batch past count (kRowPadding readable floats);
// writes exactly count values per plane.
struct VertexLightingInput {
    const float *x = nullptr, *y = nullptr, *z = nullptr;
    const float *nx = nullptr, *ny = nullptr, *nz = nullptr;
    const std::int32_t* material = nullptr;
    int count = 0;
    float *frontR = nullptr, *frontG = nullptr, *frontB = nullptr;
    float *backR = nullptr, *backG = nullptr, *backB = nullptr;  // null: front only
};
struct VertexLightingKernel {
    template <class Arch>
    void operator()(Arch, const KernelParams& params, const VertexLightingInput& in) const;
};

// The vertex lighting with planted faults (kFaultDropAttenuation; kFaultLaneMask: the last
// lane of every batch never written), test-only like FaultySpanKernel.
template <unsigned kFaults>
struct FaultyVertexLightingKernel {
    template <class Arch>
    void operator()(Arch, const KernelParams& params, const VertexLightingInput& in) const;
};

// Scope: the vertex stage's per-vertex part for world vertices [0, count) (core/vertex_stage.h:
// clip coordinates by the view-projection matrix, the near-plane and guard-band test, division,
// the viewport, snapping to 1/kVertexProjectionSubpixels pixel by round-half-even), in double,
// bit for bit as the shared scalar stage projects a vertex. Positions as structure of arrays,
// readable a batch past count; writes exactly count records. A vertex with needsClipping set
// has the other fields undefined: the scalar stage clips its triangles.
inline constexpr int kVertexProjectionSubpixels = 256;  // = kSubpixelScale (vertex_stage.h)
// One projected vertex on one cache line: a triangle's set-up reads its corners' whole.
struct alignas(64) ProjectedVertex {
    std::int64_t x, y;  // snapped, Fixed.8 (ScreenVertex's)
    double sx, sy, zWin, q, viewDepth;
    std::int64_t needsClipping;  // 1: beyond the near plane or the guard band
};
struct VertexProjectionInput {
    const double *x = nullptr, *y = nullptr, *z = nullptr;
    int count = 0;
    double viewProjection[16] = {};  // column-major, as GLM's
    double eye[3] = {}, forward[3] = {};
    double width = 1, height = 1, guard = 1;  // the image in pixels, the guard band in NDC
    ProjectedVertex* out = nullptr;
};
struct VertexProjectionKernel {
    template <class Arch>
    void operator()(Arch, const VertexProjectionInput& in) const;
};

// Scope: one tile's planes (FrameView layout) into the frame: the background where no triangle
// was drawn (id == kNoTriangle), as float RGB + depth + ids, or as RGBA8 (channels clamped to
// [0, 1], times 255, rounded half up; alpha 255) + depth. Full batches to the rows' ends:
// both the tile and the frame rows are padded to at least a batch; all rows start on 64-byte
// boundaries, so that the frame is written by aligned non-temporal stores (it is far larger
// than the caches: they spare the read of each line before it is written).
struct ResolveInput {
    FrameView tile;  // all null: nothing was drawn in the tile (its planes were not cleared)
    int cols = 0, rows = 0;
    float background[3] = {0, 0, 0};
    // Float frame: r, g, b, z, id; RGBA8 frame: rgba and z (the others null).
    float *r = nullptr, *g = nullptr, *b = nullptr, *z = nullptr;
    std::uint32_t *id = nullptr, *rgba = nullptr;
    std::ptrdiff_t frameStride = 0;
};
inline constexpr std::uint32_t kResolveNoTriangle = 0xFFFFFFFFu;  // = kNoTriangle (image.h)

struct ResolveKernel {
    template <class Arch>
    void operator()(Arch, const ResolveInput& in) const;
};

// Scope: a tile's depth and id planes (FrameView layout) cleared before its triangles are drawn:
// depth 1 and no triangle in columns [0, cols) of rows [0, rows); whole batches, so the
// padding after each row (at least a batch) may be written too.
struct ClearTileInput {
    float* z = nullptr;
    std::uint32_t* id = nullptr;
    int cols = 0, rows = 0;
    std::ptrdiff_t stride = 0;  // elements per row
};
struct ClearTileKernel {
    template <class Arch>
    void operator()(Arch, const ClearTileInput& in) const;
};

// A triangle's edge from vertex k to vertex k + 1 as the span walker keeps it, snapped Fixed.8
// coordinates in 32 bits (snapped coordinates stay within 2^28.1 subpixels, vertex_stage.h;
// SpanWalker::Prepare refuses more), so that a frame's set-up takes fewer cache lines; every
// product is taken in int64.
struct SpanEdge {
    std::int32_t dx = 0, dy = 0, x0 = 0, y0 = 0;
    std::int32_t threshold = 0;  // 0 on top-left edges, 1 elsewhere
};
// A triangle's edges and rows as the span walker prepares them (EdgeSetup). No padding
// anywhere: the front-end oracle compares set-ups byte for byte.
struct EdgeSetup {
    std::int64_t area2 = 0;
    std::int64_t firstRow = 0, endRow = 0;  // rows [first, end) may hold samples
    SpanEdge edges[3];
    // 1 if every corner's coordinates are below 2^24 subpixels in magnitude: the rows' bounds
    // are exact in double (TileSpansKernel).
    std::int32_t exactInDouble = 0;
};
// Per screen triangle, what its walk in any tile needs: the edges, and the barycentrics' set-up
// over the interpolation positions (p0 and the edge vectors from it, in pixels).
struct TriangleWalk {
    EdgeSetup edges;
    double p0x, p0y, ex1, ey1, ex2, ey2, invArea;
    float db1, db2;  // the barycentrics' change per pixel, rounded once
};

// Scope: one triangle's covered samples in one tile, row by row (TileSpans, triangle_setup.cpp:
// the same spans as SpanWalker's, bit for bit), on batches of doubles, a row per lane. Each
// row's bound on each sloped edge is one division: i <= floor(num / den) on a right edge
// (dy > 0), i >= -floor(num / den) on a left one, num = dx (ys - y0) + dy x0 - 128 dy - t at
// the sample line ys = 256 j + 128, den = 256 |dy|; the span is the intersection of the
// three half-planes (horizontal edges bound the rows: [rowBegin, rowEnd)). Exact where every
// snapped coordinate is below 2^24 in magnitude (the caller's test: EdgeSetup::exactInDouble):
// then |num| < 2^51 and den < 2^33 are integers in double, and floor of the correctly rounded
// quotient is the exact floor (span_walker.cpp, FloorDivMod). The barycentrics at each span's
// start as TileSpans computes them: (x0 + 0.5 - p0x, y + 0.5 - p0y), in the same order.
struct TileSpansInput {
    const TriangleWalk* walk = nullptr;
    int rowBegin = 0, rowEnd = 0;  // frame rows
    int xMin = 0, xMax = 0;        // the tile's frame columns, inclusive
    int tileX0 = 0, tileY0 = 0;    // spans are written relative to the tile
    SpanInput* out = nullptr;      // room for rowEnd - rowBegin spans
    // A triangle of fewer rows is left to the caller's walker (returns -1) on targets that
    // store each span by itself (every target but AVX-512's).
    int minRows = 0;
};
struct TileSpansKernel {
    template <class Arch>
    int operator()(Arch, const TileSpansInput& in) const;  // the number of spans written, or -1
};

// Every kernel of one target behind plain functions. Each arch file (simd/arch/) instantiates it
// in one line, with that target's ISA flags; dispatch.cpp and kernel_export.cpp take their entry
// points from it, and no other translation unit instantiates a kernel for slr's targets.
template <class Arch>
struct TargetKernels {
    static void Span(const KernelParams& params, const TriangleConstants& tri, const SpanInput* spans, int numSpans,
                     const FrameView& frame);
    static void Pow(const float* x, float n, float* out, int count);
    static void ArithmeticProbe(const float* a, const float* b, float* quotient, float* invSqrt, std::int32_t* floored,
                                std::int32_t* truncated, int count);
    static void Resolve(const ResolveInput& in);
    static void ClearTile(const ClearTileInput& in);
    static void VertexLighting(const KernelParams& params, const VertexLightingInput& in);
    static void VertexProjection(const VertexProjectionInput& in);
    static int TileSpans(const TileSpansInput& in);  // the number of spans written, or -1
    static void LanesProbe(const LanesProbeInput& in);
};

// The targets compiled in (simd/arch/: x86-64 or AArch64, the build's processor).
#if defined(__aarch64__)
extern template struct TargetKernels<xsimd::neon64>;
#else
extern template struct TargetKernels<xsimd::avx512bw>;
extern template struct TargetKernels<xsimd::fma3<xsimd::avx2> >;
extern template struct TargetKernels<xsimd::sse4_2>;
extern template struct TargetKernels<xsimd::sse2>;
#endif
extern template struct TargetKernels<ScalarArch>;

}  // namespace slr::simd
