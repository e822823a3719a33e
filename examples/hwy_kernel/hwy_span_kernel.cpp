// SPDX-License-Identifier: MIT
// An external span kernel for slr, written with Google Highway (Debian's libhwy-dev 1.0.3) against
// slr's C ABI alone (slr/kernel_abi.h): what a kernel author outside slr writes. Built once per
// Highway target this compiler reaches (foreach_target.h), each exported as its own shade entry;
// slr checks and times it with `slr fuzz --kernel libslr_hwy_kernel.so` and the benchmarks.
//
// Built with SLR_HWY_PLANTED_FAULT=1 it carries a bug slr's fuzzer must find and reduce: point
// lights attenuated by 1/(r^2 + l) instead of 1/(r + l).
//
// The arithmetic, as slr's error budget needs it declared (slr_kernel_arithmetic; u = 2^-24):
//  division: Highway's Div, the hardware's correctly rounded division: 1u.
//  1/sqrt(x) as Div(1, Sqrt(x)): sqrt correctly rounded (relative u), then the division (u):
//    (1 + u)^-1 (1 + u) - 1 <= 2u + u^2 < 2.001u.
//  pow(x, n): integer n in 1..65535 by binary exponentiation (as slr's); any other n as
//    Exp(n Log(x)), Highway's contrib math: Log within 4 ulp (8u |ln x|), the product u |n ln x|,
//    Exp within 1 ulp (2u): (9 |n ln x| + 2) u = (9 ln 2 |n log2 x| + 2) u, 9 ln 2 = 6.24 < 6.25,
//    and second-order terms well inside the constant's 2.5.
#include "slr/kernel_abi.h"

// Highway's per-target compilation: this order, the -inl headers after foreach_target.h.
// clang-format off
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "hwy_span_kernel.cpp"
#include <hwy/foreach_target.h>  // re-includes this file once per target
#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>
// clang-format on

#ifndef SLR_HWY_PLANTED_FAULT
#define SLR_HWY_PLANTED_FAULT 0
#endif

HWY_BEFORE_NAMESPACE();
namespace slr_hwy {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using D = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<D>;
using V = hn::Vec<D>;
using VI = hn::Vec<DI>;
using M = hn::Mask<D>;

struct Vec3 {
    V x, y, z;
};
HWY_INLINE V Dot(const Vec3& a, const Vec3& b) { return hn::MulAdd(a.x, b.x, hn::MulAdd(a.y, b.y, hn::Mul(a.z, b.z))); }
HWY_INLINE V InvSqrt(D d, V x) { return hn::Div(hn::Set(d, 1.0f), hn::Sqrt(x)); }
HWY_INLINE Vec3 Normalize(D d, const Vec3& v) {
    const V inv = InvSqrt(d, Dot(v, v));
    return {hn::Mul(v.x, inv), hn::Mul(v.y, inv), hn::Mul(v.z, inv)};
}

// x^n for x > 0 (0 otherwise).
HWY_INLINE V Pow(D d, V x, float n) {
    const V zero = hn::Zero(d);
    const V positive = hn::IfThenElse(hn::Gt(x, zero), x, zero);
    if (n >= 1.0f && n <= 65535.0f && float(unsigned(n)) == n) {
        unsigned rest = unsigned(n);
        V result = positive;
        while ((rest & 1u) == 0) rest >>= 1, result = hn::Mul(result, result);
        V square = result;
        for (rest >>= 1; rest != 0; rest >>= 1) {
            square = hn::Mul(square, square);
            if (rest & 1u) result = hn::Mul(result, square);
        }
        return result;
    }
    const M normal = hn::Ge(x, hn::Set(d, 1.17549435e-38f));
    const V safe = hn::IfThenElse(normal, x, hn::Set(d, 1.0f));
    return hn::IfThenElseZero(normal, hn::Exp(d, hn::Mul(hn::Set(d, n), hn::Log(d, safe))));
}

// The fraction of light sample l's (2 pcf + 1)^2 shadow-map taps that see P (slr_shadow_maps).
HWY_INLINE V MapVisibility(D d, const slr_shadow_maps& maps, int l, const Vec3& p) {
    const DI di;
    VI face = hn::Set(di, maps.first_face[l]);
    if (maps.cube[l]) {
        const float* c = maps.light_position + 3 * l;
        const V dx = hn::Sub(p.x, hn::Set(d, c[0])), dy = hn::Sub(p.y, hn::Set(d, c[1])),
                dz = hn::Sub(p.z, hn::Set(d, c[2]));
        const V ax = hn::Abs(dx), ay = hn::Abs(dy), az = hn::Abs(dz);
        const M xMajor = hn::And(hn::Ge(ax, ay), hn::Ge(ax, az));
        const M yMajor = hn::AndNot(xMajor, hn::Ge(ay, az));
        const V zero = hn::Zero(d);
        auto pick = [&](const V& axis, float positive) {
            return hn::IfThenElse(hn::Ge(axis, zero), hn::Set(d, positive), hn::Set(d, positive + 1));
        };
        const V local = hn::IfThenElse(xMajor, pick(dx, 0), hn::IfThenElse(yMajor, pick(dy, 2), pick(dz, 4)));
        face = hn::Add(face, hn::ConvertTo(di, local));
    }
    // The face's matrix rows X Y W D, gathered per lane.
    const VI base = hn::Mul(face, hn::Set(di, 16));
    auto row = [&](int r) {
        auto entry = [&](int k) { return hn::GatherIndex(d, maps.face_matrix, hn::Add(base, hn::Set(di, 4 * r + k))); };
        return hn::MulAdd(entry(0), p.x, hn::MulAdd(entry(1), p.y, hn::MulAdd(entry(2), p.z, entry(3))));
    };
    const V w = row(2);
    const V sx = hn::Div(row(0), w), sy = hn::Div(row(1), w);
    const V depth = hn::Sub(row(3), hn::Set(d, maps.bias));
    const VI ci = hn::ConvertTo(di, hn::Floor(sx)), cj = hn::ConvertTo(di, hn::Floor(sy));
    const VI size = hn::Set(di, maps.size), last = hn::Set(di, maps.size - 1), zero = hn::Zero(di);
    const VI faceBase = hn::Mul(face, hn::Set(di, maps.size * maps.size));
    V lit = hn::Zero(d);
    for (int dj = -maps.pcf; dj <= maps.pcf; ++dj)
        for (int dii = -maps.pcf; dii <= maps.pcf; ++dii) {
            const VI i = hn::Min(hn::Max(hn::Add(ci, hn::Set(di, dii)), zero), last);
            const VI j = hn::Min(hn::Max(hn::Add(cj, hn::Set(di, dj)), zero), last);
            const V stored = hn::GatherIndex(d, maps.depth, hn::Add(faceBase, hn::Add(hn::Mul(j, size), i)));
            lit = hn::Add(lit, hn::IfThenElseZero(hn::Le(depth, stored), hn::Set(d, 1.0f)));
        }
    const float taps = float((2 * maps.pcf + 1) * (2 * maps.pcf + 1));
    const M behind = hn::Not(hn::Gt(w, hn::Zero(d)));
    return hn::IfThenElse(behind, hn::Set(d, 1.0f), hn::Div(lit, hn::Set(d, taps)));
}

void Shade(const slr_kernel_params* params, const slr_triangle* tri, const slr_span* spans, int32_t numSpans,
           const slr_frame* frame) {
    const D d;
    const DI di;
    const int lanes = int(hn::Lanes(d));
    const slr_material& m = params->materials[tri->material];
    const slr_light_table& lights = params->lights;
    const bool depthOnly = params->pass == SLR_PASS_DEPTH_ONLY;
    const bool winnersOnly = params->pass == SLR_PASS_SHADE_WINNERS;
    const bool perspective = params->perspective_interpolation && params->perspective_camera;
    const bool planesApply = tri->receiver || !params->receivers_only;
    auto slotAt = [&](int s, const V& b1, const V& b2) {
        return hn::MulAdd(b1, hn::Set(d, tri->d1[s]), hn::MulAdd(b2, hn::Set(d, tri->d2[s]), hn::Set(d, tri->a0[s])));
    };
    for (int si = 0; si < numSpans; ++si) {
        const slr_span& span = spans[si];
        const ptrdiff_t row = span.y * frame->stride + span.x0;
        const int count = span.x1 - span.x0;
        for (int k = 0; k < count; k += lanes) {
            const V t = hn::Add(hn::Iota(d, 0.0f), hn::Set(d, float(k)));
            const M inSpan = hn::FirstN(d, size_t(count - k));
            const V b1 = hn::MulAdd(t, hn::Set(d, span.db1), hn::Set(d, span.b1));
            const V b2 = hn::MulAdd(t, hn::Set(d, span.db2), hn::Set(d, span.b2));
            auto slot = [&](int s) { return slotAt(s, b1, b2); };
            float* const outZ = frame->z + row + k;
            int32_t* const outId = reinterpret_cast<int32_t*>(frame->id + row + k);
            const V z = slot(SLR_SLOT_Z);
            M pass;
            if (winnersOnly) {
                pass = hn::And(inSpan, hn::RebindMask(d, hn::Eq(hn::LoadU(di, outId), hn::Set(di, int32_t(tri->id)))));
            } else {
                pass = hn::And(inSpan, hn::Lt(z, hn::LoadU(d, outZ)));
            }
            if (hn::AllFalse(d, pass)) continue;
            if (depthOnly) {
                hn::BlendedStore(z, pass, d, outZ);
                hn::BlendedStore(hn::Set(di, int32_t(tri->id)), hn::RebindMask(di, pass), di, outId);
                continue;
            }
            const V w = perspective ? hn::Div(hn::Set(d, 1.0f), slot(SLR_SLOT_Q)) : hn::Set(d, 1.0f);
            auto varying = [&](int s) { return perspective ? hn::Mul(slot(s), w) : slot(s); };
            V r, g, b;
            if (params->shading == SLR_SHADING_GOURAUD) {
                r = varying(SLR_SLOT_COLOUR), g = varying(SLR_SLOT_COLOUR + 1), b = varying(SLR_SLOT_COLOUR + 2);
                if (tri->light_colours != nullptr) {  // with shadows: the ambient term, then each light's apart
                    const Vec3 p{varying(SLR_SLOT_POSITION), varying(SLR_SLOT_POSITION + 1),
                                 varying(SLR_SLOT_POSITION + 2)};
                    const int numLights = lights.num_directional + lights.num_point;
                    for (int l = 0; l < numLights; ++l) {
                        const float* c = tri->light_colours + 9 * l;
                        auto term = [&](int k) {
                            const V v = hn::MulAdd(b1, hn::Set(d, c[3 + k]),
                                                   hn::MulAdd(b2, hn::Set(d, c[6 + k]), hn::Set(d, c[k])));
                            return perspective ? hn::Mul(v, w) : v;
                        };
                        V visible = hn::Set(d, 1.0f);
                        if (params->shadows == SLR_SHADOWS_MAPS)
                            visible = MapVisibility(d, params->maps, l, p);
                        else if (params->shadows == SLR_SHADOWS_PLANES && planesApply && params->visibility != nullptr)
                            visible = hn::LoadU(d, params->visibility[l] + row + k);
                        r = hn::MulAdd(visible, term(0), r);
                        g = hn::MulAdd(visible, term(1), g);
                        b = hn::MulAdd(visible, term(2), b);
                    }
                }
            } else {
                const Vec3 p{varying(SLR_SLOT_POSITION), varying(SLR_SLOT_POSITION + 1),
                             varying(SLR_SLOT_POSITION + 2)};
                const Vec3 face{hn::Set(d, tri->face_normal[0]), hn::Set(d, tri->face_normal[1]),
                                hn::Set(d, tri->face_normal[2])};
                Vec3 n = face;
                if (params->shading == SLR_SHADING_PHONG) {
                    const Vec3 ni{varying(SLR_SLOT_NORMAL), varying(SLR_SLOT_NORMAL + 1), varying(SLR_SLOT_NORMAL + 2)};
                    const V len2 = Dot(ni, ni);
                    const M degenerate = hn::Eq(len2, hn::Zero(d));  // opposite vertex normals: the face's
                    const V inv = InvSqrt(d, hn::IfThenElse(degenerate, hn::Set(d, 1.0f), len2));
                    n = {hn::IfThenElse(degenerate, face.x, hn::Mul(ni.x, inv)),
                         hn::IfThenElse(degenerate, face.y, hn::Mul(ni.y, inv)),
                         hn::IfThenElse(degenerate, face.z, hn::Mul(ni.z, inv))};
                }
                Vec3 v;
                if (params->perspective_camera) {
                    v = Normalize(d,
                                  {hn::Sub(hn::Set(d, params->eye[0]), p.x), hn::Sub(hn::Set(d, params->eye[1]), p.y),
                                   hn::Sub(hn::Set(d, params->eye[2]), p.z)});
                } else {
                    v = {hn::Set(d, params->view_vector[0]), hn::Set(d, params->view_vector[1]),
                         hn::Set(d, params->view_vector[2])};
                }
                V nDotV = Dot(n, v);
                if (params->two_sided) {  // the side facing the viewer
                    const M away = hn::Lt(nDotV, hn::Zero(d));
                    n = {hn::IfThenElse(away, hn::Neg(n.x), n.x), hn::IfThenElse(away, hn::Neg(n.y), n.y),
                         hn::IfThenElse(away, hn::Neg(n.z), n.z)};
                    nDotV = hn::Abs(nDotV);
                }
                r = hn::Set(d, m.ambient[0]), g = hn::Set(d, m.ambient[1]), b = hn::Set(d, m.ambient[2]);
                const int numLights = lights.num_directional + lights.num_point;
                for (int l = 0; l < numLights; ++l) {
                    Vec3 toLight;
                    V attenuation = hn::Set(d, 1.0f);
                    if (l < lights.num_directional) {
                        toLight = {hn::Set(d, lights.x[l]), hn::Set(d, lights.y[l]), hn::Set(d, lights.z[l])};
                    } else {
                        const Vec3 dl{hn::Sub(hn::Set(d, lights.x[l]), p.x), hn::Sub(hn::Set(d, lights.y[l]), p.y),
                                      hn::Sub(hn::Set(d, lights.z[l]), p.z)};
                        const V r2 = Dot(dl, dl);
                        const V invR = InvSqrt(d, r2);
                        toLight = {hn::Mul(dl.x, invR), hn::Mul(dl.y, invR), hn::Mul(dl.z, invR)};
                        if (lights.attenuation[l] > 0) {
                            const V distance = SLR_HWY_PLANTED_FAULT ? r2 : hn::Mul(r2, invR);
                            attenuation =
                                hn::Div(hn::Set(d, 1.0f), hn::Add(distance, hn::Set(d, lights.attenuation[l])));
                        }
                    }
                    const V nDotL = Dot(n, toLight);
                    const M lit = hn::Gt(nDotL, hn::Zero(d));
                    if (hn::AllFalse(d, hn::And(lit, pass))) continue;
                    V base;
                    if (params->blinn) {
                        const Vec3 h{hn::Add(toLight.x, v.x), hn::Add(toLight.y, v.y), hn::Add(toLight.z, v.z)};
                        const V h2 = Dot(h, h);
                        const M some = hn::Gt(h2, hn::Zero(d));
                        base = hn::IfThenElseZero(
                            some, hn::Mul(Dot(n, h), InvSqrt(d, hn::IfThenElse(some, h2, hn::Set(d, 1.0f)))));
                    } else {  // R.V with R = 2N(N.L) - L
                        base = hn::MulSub(hn::Mul(hn::Set(d, 2.0f), nDotL), nDotV, Dot(toLight, v));
                    }
                    const V spec = Pow(d, base, m.n);
                    if (params->shadows == SLR_SHADOWS_MAPS) {
                        attenuation = hn::Mul(attenuation, MapVisibility(d, params->maps, l, p));
                    } else if (params->shadows == SLR_SHADOWS_PLANES && planesApply && params->visibility != nullptr) {
                        attenuation = hn::Mul(attenuation, hn::LoadU(d, params->visibility[l] + row + k));
                    }
                    auto add = [&](const V& sum, int c, const float* intensity) {
                        const V term = hn::MulAdd(hn::Set(d, m.kd[c]), nDotL, hn::Mul(hn::Set(d, m.ks[c]), spec));
                        return hn::IfThenElse(
                            lit, hn::MulAdd(hn::Mul(attenuation, hn::Set(d, intensity[l])), term, sum), sum);
                    };
                    r = add(r, 0, lights.r), g = add(g, 1, lights.g), b = add(b, 2, lights.b);
                }
            }
            hn::BlendedStore(r, pass, d, frame->r + row + k);
            hn::BlendedStore(g, pass, d, frame->g + row + k);
            hn::BlendedStore(b, pass, d, frame->b + row + k);
            if (!winnersOnly) {
                hn::BlendedStore(z, pass, d, outZ);
                hn::BlendedStore(hn::Set(di, int32_t(tri->id)), hn::RebindMask(di, pass), di, outId);
            }
        }
    }
}

// This target's shade entry, slr_hwy_shade_N_<TARGET> (the namespace's name).
extern "C" SLR_KERNEL_EXPORT void HWY_CONCAT(slr_hwy_shade_, HWY_NAMESPACE)(const slr_kernel_params* params,
                                                                            const slr_triangle* tri,
                                                                            const slr_span* spans, int32_t numSpans,
                                                                            const slr_frame* frame) {
    Shade(params, tri, spans, numSpans, frame);
}

}  // namespace HWY_NAMESPACE
}  // namespace slr_hwy
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace {

struct Compiled {
    int64_t target;
    const char* name;
    const char* symbol;
};
// The targets compiled in, best first.
constexpr Compiled kCompiled[] = {
#define SLR_HWY_TARGET(BIT, NAME, NS) {BIT, NAME, "slr_hwy_shade_" #NS},
#if HWY_TARGETS & HWY_AVX3_DL
    SLR_HWY_TARGET(HWY_AVX3_DL, "avx3_dl", N_AVX3_DL)
#endif
#if HWY_TARGETS & HWY_AVX3
        SLR_HWY_TARGET(HWY_AVX3, "avx3", N_AVX3)
#endif
#if HWY_TARGETS & HWY_AVX2
            SLR_HWY_TARGET(HWY_AVX2, "avx2", N_AVX2)
#endif
#if HWY_TARGETS & HWY_SSE4
                SLR_HWY_TARGET(HWY_SSE4, "sse4", N_SSE4)
#endif
#if HWY_TARGETS & HWY_SSSE3
                    SLR_HWY_TARGET(HWY_SSSE3, "ssse3", N_SSSE3)
#endif
#if HWY_TARGETS & HWY_NEON
                        SLR_HWY_TARGET(HWY_NEON, "neon", N_NEON)
#endif
#if HWY_TARGETS & HWY_EMU128
                            SLR_HWY_TARGET(HWY_EMU128, "emu128", N_EMU128)
#endif
#if HWY_TARGETS & HWY_SCALAR
                                SLR_HWY_TARGET(HWY_SCALAR, "scalar", N_SCALAR)
#endif
#undef SLR_HWY_TARGET
};
constexpr int kNumCompiled = int(sizeof kCompiled / sizeof kCompiled[0]);

}  // namespace

extern "C" SLR_KERNEL_EXPORT const slr_kernel_description* slr_kernel_describe(uint32_t /*host_abi_version*/) {
    static slr_kernel_target targets[kNumCompiled];
    static slr_kernel_description description;
    static const bool filled = [] {
        const int64_t runs = hwy::SupportedTargets();
        for (int k = 0; k < kNumCompiled; ++k) {
            slr_kernel_target& t = targets[k];
            t.name = kCompiled[k].name;
            t.shade_symbol = kCompiled[k].symbol;
            t.available = (runs & kCompiled[k].target) != 0;
            t.arithmetic.division_error = 1;
            t.arithmetic.inv_sqrt_error = 2.001f;
            t.arithmetic.pow_log_slope = 6.25f;
            t.arithmetic.pow_constant = 2.5f;
            t.arithmetic.pow_integer_products = true;
            t.arithmetic.fused_multiply_add = kCompiled[k].target == HWY_AVX2 || kCompiled[k].target == HWY_AVX3 ||
                                              kCompiled[k].target == HWY_AVX3_DL;
        }
        description = {SLR_KERNEL_ABI_VERSION, SLR_HWY_PLANTED_FAULT ? "hwy-faulty" : "hwy", kNumCompiled, targets};
        return true;
    }();
    (void)filled;
    return &description;
}
#endif  // HWY_ONCE
