/* SPDX-License-Identifier: MIT */
/*
 * slr's span-kernel ABI, version 2: the one file a kernel author needs. (Version 2 added
 * Gouraud with shadows: slr_triangle.light_colours.)
 *
 * A span kernel shades the samples of one triangle's spans in one tile: depth test,
 * interpolation, the lighting model (ambient + Lambert + Phong R.V or Blinn N.H, many lights,
 * attenuation 1/(r + l)) and shadows, written into the tile's planes. slr does the rest
 * (vertex stage, clipping, triangle set-up with exact integer coverage, binning, shadow
 * passes, Gouraud's vertex colours, resolve into the frame) and checks the result against its
 * double-precision reference with a derived error budget (slr fuzz/crosscheck --kernel).
 *
 * A kernel library (a shared object) exports
 *     const slr_kernel_description* slr_kernel_describe(uint32_t host_abi_version);
 * returning a description that lives as long as the library, and one shade entry per target
 * (named in the description, looked up by name), each of type slr_shade_fn. Plain C, no
 * allocation, no global state: slr calls the entries from several threads at once, each on
 * its own tile.
 *
 * Interpolation (all values in the structs are float32):
 *   a sample's barycentrics of vertices 1 and 2 are b1 = span.b1 + t span.db1 and
 *   b2 = span.b2 + t span.db2 at the t-th sample of the span (t = 0 at x0); slot s is
 *   A_s = tri.a0[s] + b1 tri.d1[s] + b2 tri.d2[s]. z (SLR_SLOT_Z) and q = 1/w (SLR_SLOT_Q)
 *   are screen-linear; with params.perspective_interpolation the varyings are stored times q,
 *   so the value is A_s / A_q. Slots a shading does not use hold 0.
 * Depth test: a sample is drawn where its z < the stored z (strictly: at a tie the earlier
 *   triangle, drawn first, keeps the sample); the stored z and id are then replaced.
 * Passes: SLR_PASS_SHADE (test, shade, write r g b z id); SLR_PASS_DEPTH_ONLY (test, write z
 *   and id only; r g b may be null); SLR_PASS_SHADE_WINNERS (no depth test: shade the samples
 *   whose stored id is tri.id, writing r g b).
 * Shading: V = normalize(eye - P) for a perspective camera, params.view_vector otherwise;
 *   flat lights the face normal at the interpolated position, Gouraud interpolates the
 *   colour slots (lit at the vertices by slr), Phong normalizes the interpolated normal; with
 *   params.two_sided the side facing the viewer is lit (N flipped when N.V < 0: the scene's
 *   two_sided "normal"; under "facing" slr passes false and has negated back faces' normals).
 *   Colour = ambient + sum over lights of visibility * att * I * (kd max(N.L, 0) +
 *   ks pow(max(R.V, 0), n)) where N.L > 0 (Blinn: N.H for R.V), att = 1/(r + l) for a point
 *   light with l = attenuation > 0, else 1. L is the light's direction (directional) or
 *   normalize(position - P) (point). Unclamped linear RGB.
 * Shadows: SLR_SHADOWS_PLANES: visibility[l][y * stride + x] per light, applied to every
 *   triangle, or only to tri.receiver triangles when params.receivers_only (visibility null:
 *   this triangle is not in shadow); SLR_SHADOWS_MAPS: the shadow-map lookup described at
 *   slr_shadow_maps (at the interpolated position slots, which slr fills for Gouraud too).
 *   Gouraud with shadows: the colour slots hold the ambient term alone and each light sample
 *   l's diffuse + specular term is interpolated apart, from the 9 floats at
 *   tri.light_colours + 9 l (a0 r g b, d1 r g b, d2 r g b; times q like the slots):
 *   colour = A_colour + sum over l of visibility_l * A_l (visibility 1 without it).
 *
 * Memory: tile rows start on 64-byte boundaries, frame.stride elements apart; every row has at
 * least SLR_ROW_PADDING readable and writable elements after the tile's last pixel. A kernel
 * may read any element of a row from its span's x0 to x1 + SLR_ROW_PADDING - 1 and may store
 * there, but must leave every element outside [x0, x1) with the value it had (a masked store,
 * or a load-blend-store of full vectors). It must not write params, tri, spans or anything
 * they point to except the five planes, and must return (no longjmp, no exit).
 */
#ifndef SLR_KERNEL_ABI_H
#define SLR_KERNEL_ABI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SLR_KERNEL_ABI_VERSION 2u

/* Interpolant slots of slr_triangle. */
enum {
    SLR_SLOT_Z = 0,        /* window depth */
    SLR_SLOT_Q = 1,        /* 1/w */
    SLR_SLOT_POSITION = 2, /* world position x y z (3 slots) */
    SLR_SLOT_NORMAL = 5,   /* world normal x y z */
    SLR_SLOT_COLOUR = 8,   /* Gouraud vertex colour r g b */
    SLR_NUM_SLOTS = 11
};
#define SLR_ROW_PADDING 16          /* elements after a tile row's last pixel (>= the widest vector) */
#define SLR_NO_TRIANGLE 0xFFFFFFFFu /* the id plane where nothing has been drawn */

enum { SLR_SHADING_FLAT = 0, SLR_SHADING_GOURAUD = 1, SLR_SHADING_PHONG = 2 };
enum { SLR_SHADOWS_NONE = 0, SLR_SHADOWS_PLANES = 1, SLR_SHADOWS_MAPS = 2 };
enum { SLR_PASS_SHADE = 0, SLR_PASS_DEPTH_ONLY = 1, SLR_PASS_SHADE_WINNERS = 2 };

typedef struct slr_material {
    float ambient[3]; /* Ia * ka, the whole ambient term */
    float kd[3];
    float ks[3];
    float n; /* specular exponent */
} slr_material;

/* Light samples as arrays: the directional ones first (x y z: unit vector to the light),
 * then the point ones (x y z: position); r g b intensity; attenuation l of 1/(r + l), 0 none. */
typedef struct slr_light_table {
    int32_t num_directional, num_point;
    const float *x, *y, *z, *r, *g, *b, *attenuation;
} slr_light_table;

/* Per light sample l, the faces of its map: one face (spot or directional light; cube[l] 0)
 * or six (a point light's cube, cube[l] 1: face = first_face[l] + the major axis of
 * P - light_position[3l..3l+2], +x -x +y -y +z -z). Face f's matrix M = face_matrix + 16 f,
 * rows X Y W D: with P1 = (P, 1), texel coordinates sx = (X.P1)/(W.P1), sy = (Y.P1)/(W.P1)
 * and depth d = D.P1; a tap (tx, ty) is lit where d - bias <= depth[f size^2 + ty size + tx];
 * the visibility is the lit fraction of the (2 pcf + 1)^2 taps tx = floor(sx) + i,
 * ty = floor(sy) + j, |i|, |j| <= pcf, each clamped to [0, size - 1]; 1 where W.P1 <= 0. */
typedef struct slr_shadow_maps {
    int32_t size;
    float bias;
    int32_t pcf;
    const float* depth;
    const float* face_matrix;
    const int32_t* first_face;
    const int32_t* cube;
    const float* light_position;
} slr_shadow_maps;

/* The frame's (or pass's) constants: the same for every call of a pass. */
typedef struct slr_kernel_params {
    int32_t shading;                /* SLR_SHADING_* */
    int32_t shadows;                /* SLR_SHADOWS_* */
    int32_t pass;                   /* SLR_PASS_* */
    const float* const* visibility; /* SLR_SHADOWS_PLANES: per light sample, frame layout */
    bool receivers_only;
    slr_shadow_maps maps;
    bool perspective_interpolation;
    bool perspective_camera;
    bool blinn;
    bool two_sided;
    float eye[3];
    float view_vector[3]; /* orthographic camera: V */
    slr_light_table lights;
    const slr_material* materials;
} slr_kernel_params;

/* One screen triangle: slot values at vertex 0 and the differences to vertices 1 and 2. */
typedef struct slr_triangle {
    float a0[SLR_NUM_SLOTS];
    float d1[SLR_NUM_SLOTS];
    float d2[SLR_NUM_SLOTS];
    float face_normal[3]; /* unit, world space (flat shading) */
    uint32_t id;          /* written to the id plane */
    int32_t material;     /* index into params.materials */
    bool receiver;        /* receives projected shadows */
    /* Gouraud with shadows: 9 floats per light sample (see Shadows above); otherwise null. */
    const float* light_colours;
} slr_triangle;

/* Row y's covered samples [x0, x1) (tile coordinates; exact, never empty), and the
 * barycentrics of vertices 1 and 2 at the centre of sample x0 with their change per sample. */
typedef struct slr_span {
    int32_t y, x0, x1;
    float b1, b2, db1, db2;
} slr_span;

/* The tile's planes: element (x, y) of each at [y * stride + x]. */
typedef struct slr_frame {
    float *r, *g, *b;
    float* z; /* window depth, cleared to 1 */
    uint32_t* id;
    ptrdiff_t stride;
} slr_frame;

/* Shades num_spans (>= 1) spans of one triangle in one tile. */
typedef void (*slr_shade_fn)(const slr_kernel_params* params, const slr_triangle* tri, const slr_span* spans,
                             int32_t num_spans, const slr_frame* frame);

/* The arithmetic a target uses where slr's error budget depends on it (its derivation: slr's
 * oracle/error_budget.h; docs/design.md section 7); errors in units of the float32 unit
 * roundoff u = 2^-24 (a correctly rounded operation is 1). A field left 0 means "not
 * declared": the budget then takes the conservative fallback stated beside it, and
 * `slr archs --kernel` names it. */
typedef struct slr_kernel_arithmetic {
    /* Relative error of a / b. Fallback: 2^-11 / u (an estimate with one refinement). */
    float division_error;
    /* Relative error of 1/sqrt(x) as the kernel computes it (estimate and refinement).
     * Fallback: 2^-11 / u (x86's rsqrt estimate, 1.5 * 2^-12, unrefined, rounded up). */
    float inv_sqrt_error;
    /* pow(x, n), x > 0: relative error <= pow_log_slope |n log2 x| + pow_constant (in u); with
     * pow_integer_products, integer n in 1..65535 go by binary exponentiation instead
     * ((n - 1) u (1 + n u)). Fallback (both 0): 2^-11 |n log2 x| / u + 2^-11 / u. */
    float pow_log_slope, pow_constant;
    bool pow_integer_products;
    /* a * b + c rounded once (informational: the budget assumes two roundings). */
    bool fused_multiply_add;
} slr_kernel_arithmetic;

typedef struct slr_kernel_target {
    const char* name;         /* e.g. "avx2": --arch LIBRARY:NAME */
    const char* shade_symbol; /* the exported slr_shade_fn for this target */
    bool available;           /* this CPU runs it (the library checks, e.g. with CPUID) */
    slr_kernel_arithmetic arithmetic;
} slr_kernel_target;

typedef struct slr_kernel_description {
    uint32_t abi_version; /* SLR_KERNEL_ABI_VERSION the library was built against */
    const char* name;     /* the library's kernel, e.g. "hwy" */
    int32_t num_targets;
    const slr_kernel_target* targets; /* best first */
} slr_kernel_description;

typedef const slr_kernel_description* (*slr_kernel_describe_fn)(uint32_t host_abi_version);
#define SLR_KERNEL_DESCRIBE_SYMBOL "slr_kernel_describe"

#if defined(__GNUC__)
#define SLR_KERNEL_EXPORT __attribute__((visibility("default")))
#else
#define SLR_KERNEL_EXPORT
#endif

#ifdef __cplusplus
}
#endif

#endif /* SLR_KERNEL_ABI_H */
