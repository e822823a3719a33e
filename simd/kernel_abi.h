// SPDX-License-Identifier: MIT
// The span kernel's C ABI (include/slr/kernel_abi.h) and the kernel's C++ interface
// (simd/span_kernel.h) are one layout: every struct the kernel is called with is the same
// bytes in both, checked field by field below, so a call through the ABI is a cast and an
// indirect call, whether the kernel is slr's own or a library's (--kernel).
//
// Not for simd/arch/: the casts are plain inline functions (docs/design.md section 6, "one
// target per object").
#pragma once

#include <cstddef>
#include <type_traits>

#include "simd/span_kernel.h"
#include "slr/kernel_abi.h"

namespace slr::simd {

// Both sides of each pair: standard layout, same size and alignment, every field at the same
// offset with the same size. (The C side's enums are int32_t; the C++ side's are `: int`.)
#define SLR_ABI_SAME_TYPE(CPP, C)                                                                  \
    static_assert(std::is_standard_layout_v<CPP> && std::is_standard_layout_v<C>, #CPP " layout"); \
    static_assert(sizeof(CPP) == sizeof(C) && alignof(CPP) == alignof(C), #CPP " and " #C " differ in size")
#define SLR_ABI_SAME_FIELD(CPP, cppField, C, cField)                                              \
    static_assert(offsetof(CPP, cppField) == offsetof(C, cField), #CPP "::" #cppField " offset"); \
    static_assert(sizeof(CPP::cppField) == sizeof(C::cField), #CPP "::" #cppField " size")

static_assert(int(kNumSlots) == int(SLR_NUM_SLOTS) && int(kSlotZ) == int(SLR_SLOT_Z) &&
              int(kSlotQ) == int(SLR_SLOT_Q) && int(kSlotPosition) == int(SLR_SLOT_POSITION) &&
              int(kSlotNormal) == int(SLR_SLOT_NORMAL) && int(kSlotColour) == int(SLR_SLOT_COLOUR));
static_assert(kRowPadding == SLR_ROW_PADDING && kResolveNoTriangle == SLR_NO_TRIANGLE);
static_assert(int(KernelShading::kFlat) == int(SLR_SHADING_FLAT) &&
              int(KernelShading::kGouraud) == int(SLR_SHADING_GOURAUD) &&
              int(KernelShading::kPhong) == int(SLR_SHADING_PHONG));
static_assert(int(KernelShadows::kNone) == int(SLR_SHADOWS_NONE) &&
              int(KernelShadows::kPlanes) == int(SLR_SHADOWS_PLANES) &&
              int(KernelShadows::kMaps) == int(SLR_SHADOWS_MAPS));
static_assert(int(KernelPass::kShade) == int(SLR_PASS_SHADE) &&
              int(KernelPass::kDepthOnly) == int(SLR_PASS_DEPTH_ONLY) &&
              int(KernelPass::kShadeWinners) == int(SLR_PASS_SHADE_WINNERS));
static_assert(sizeof(KernelShading) == sizeof(std::int32_t) && sizeof(bool) == 1);

SLR_ABI_SAME_TYPE(MaterialConstants, slr_material);
SLR_ABI_SAME_FIELD(MaterialConstants, ambient, slr_material, ambient);
SLR_ABI_SAME_FIELD(MaterialConstants, kd, slr_material, kd);
SLR_ABI_SAME_FIELD(MaterialConstants, ks, slr_material, ks);
SLR_ABI_SAME_FIELD(MaterialConstants, n, slr_material, n);

SLR_ABI_SAME_TYPE(LightTable, slr_light_table);
SLR_ABI_SAME_FIELD(LightTable, numDirectional, slr_light_table, num_directional);
SLR_ABI_SAME_FIELD(LightTable, numPoint, slr_light_table, num_point);
SLR_ABI_SAME_FIELD(LightTable, x, slr_light_table, x);
SLR_ABI_SAME_FIELD(LightTable, y, slr_light_table, y);
SLR_ABI_SAME_FIELD(LightTable, z, slr_light_table, z);
SLR_ABI_SAME_FIELD(LightTable, r, slr_light_table, r);
SLR_ABI_SAME_FIELD(LightTable, g, slr_light_table, g);
SLR_ABI_SAME_FIELD(LightTable, b, slr_light_table, b);
SLR_ABI_SAME_FIELD(LightTable, attenuation, slr_light_table, attenuation);

SLR_ABI_SAME_TYPE(ShadowMaps, slr_shadow_maps);
SLR_ABI_SAME_FIELD(ShadowMaps, size, slr_shadow_maps, size);
SLR_ABI_SAME_FIELD(ShadowMaps, bias, slr_shadow_maps, bias);
SLR_ABI_SAME_FIELD(ShadowMaps, pcf, slr_shadow_maps, pcf);
SLR_ABI_SAME_FIELD(ShadowMaps, depth, slr_shadow_maps, depth);
SLR_ABI_SAME_FIELD(ShadowMaps, faceMatrix, slr_shadow_maps, face_matrix);
SLR_ABI_SAME_FIELD(ShadowMaps, firstFace, slr_shadow_maps, first_face);
SLR_ABI_SAME_FIELD(ShadowMaps, cube, slr_shadow_maps, cube);
SLR_ABI_SAME_FIELD(ShadowMaps, lightPosition, slr_shadow_maps, light_position);

SLR_ABI_SAME_TYPE(KernelParams, slr_kernel_params);
SLR_ABI_SAME_FIELD(KernelParams, shading, slr_kernel_params, shading);
SLR_ABI_SAME_FIELD(KernelParams, shadows, slr_kernel_params, shadows);
SLR_ABI_SAME_FIELD(KernelParams, pass, slr_kernel_params, pass);
SLR_ABI_SAME_FIELD(KernelParams, visibility, slr_kernel_params, visibility);
SLR_ABI_SAME_FIELD(KernelParams, receiversOnly, slr_kernel_params, receivers_only);
SLR_ABI_SAME_FIELD(KernelParams, maps, slr_kernel_params, maps);
SLR_ABI_SAME_FIELD(KernelParams, perspectiveInterpolation, slr_kernel_params, perspective_interpolation);
SLR_ABI_SAME_FIELD(KernelParams, perspectiveCamera, slr_kernel_params, perspective_camera);
SLR_ABI_SAME_FIELD(KernelParams, blinn, slr_kernel_params, blinn);
SLR_ABI_SAME_FIELD(KernelParams, twoSided, slr_kernel_params, two_sided);
SLR_ABI_SAME_FIELD(KernelParams, eye, slr_kernel_params, eye);
SLR_ABI_SAME_FIELD(KernelParams, viewVector, slr_kernel_params, view_vector);
SLR_ABI_SAME_FIELD(KernelParams, lights, slr_kernel_params, lights);
SLR_ABI_SAME_FIELD(KernelParams, materials, slr_kernel_params, materials);

SLR_ABI_SAME_TYPE(TriangleConstants, slr_triangle);
SLR_ABI_SAME_FIELD(TriangleConstants, a0, slr_triangle, a0);
SLR_ABI_SAME_FIELD(TriangleConstants, d1, slr_triangle, d1);
SLR_ABI_SAME_FIELD(TriangleConstants, d2, slr_triangle, d2);
SLR_ABI_SAME_FIELD(TriangleConstants, faceNormal, slr_triangle, face_normal);
SLR_ABI_SAME_FIELD(TriangleConstants, id, slr_triangle, id);
SLR_ABI_SAME_FIELD(TriangleConstants, material, slr_triangle, material);
SLR_ABI_SAME_FIELD(TriangleConstants, receiver, slr_triangle, receiver);
SLR_ABI_SAME_FIELD(TriangleConstants, lightColours, slr_triangle, light_colours);
static_assert(kLightColourFloats == 9);

SLR_ABI_SAME_TYPE(SpanInput, slr_span);
SLR_ABI_SAME_FIELD(SpanInput, y, slr_span, y);
SLR_ABI_SAME_FIELD(SpanInput, x0, slr_span, x0);
SLR_ABI_SAME_FIELD(SpanInput, x1, slr_span, x1);
SLR_ABI_SAME_FIELD(SpanInput, b1, slr_span, b1);
SLR_ABI_SAME_FIELD(SpanInput, b2, slr_span, b2);
SLR_ABI_SAME_FIELD(SpanInput, db1, slr_span, db1);
SLR_ABI_SAME_FIELD(SpanInput, db2, slr_span, db2);

SLR_ABI_SAME_TYPE(FrameView, slr_frame);
SLR_ABI_SAME_FIELD(FrameView, r, slr_frame, r);
SLR_ABI_SAME_FIELD(FrameView, g, slr_frame, g);
SLR_ABI_SAME_FIELD(FrameView, b, slr_frame, b);
SLR_ABI_SAME_FIELD(FrameView, z, slr_frame, z);
SLR_ABI_SAME_FIELD(FrameView, id, slr_frame, id);
SLR_ABI_SAME_FIELD(FrameView, stride, slr_frame, stride);

#undef SLR_ABI_SAME_TYPE
#undef SLR_ABI_SAME_FIELD

// The casts. A kernel called through the ABI reads slr's C++ objects through the C structs
// (across a shared library's boundary, in another language: nothing sees both types); slr's
// own entries cast back to the C++ types the objects were made as.
inline const slr_kernel_params* ToAbi(const KernelParams& p) { return reinterpret_cast<const slr_kernel_params*>(&p); }
inline const slr_triangle* ToAbi(const TriangleConstants& t) { return reinterpret_cast<const slr_triangle*>(&t); }
inline const slr_span* ToAbi(const SpanInput* s) { return reinterpret_cast<const slr_span*>(s); }
inline const slr_frame* ToAbi(const FrameView& f) { return reinterpret_cast<const slr_frame*>(&f); }
inline const KernelParams& FromAbi(const slr_kernel_params* p) { return *reinterpret_cast<const KernelParams*>(p); }
inline const TriangleConstants& FromAbi(const slr_triangle* t) {
    return *reinterpret_cast<const TriangleConstants*>(t);
}
inline const SpanInput* FromAbi(const slr_span* s) { return reinterpret_cast<const SpanInput*>(s); }
inline const FrameView& FromAbi(const slr_frame* f) { return *reinterpret_cast<const FrameView*>(f); }

// A span kernel through the ABI (SpanFunction is slr_shade_fn).
inline void CallSpanKernel(slr_shade_fn kernel, const KernelParams& params, const TriangleConstants& tri,
                           const SpanInput* spans, int numSpans, const FrameView& frame) {
    kernel(ToAbi(params), ToAbi(tri), ToAbi(spans), numSpans, ToAbi(frame));
}

}  // namespace slr::simd
