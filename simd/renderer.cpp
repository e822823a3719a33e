// SPDX-License-Identifier: MIT
// Per-scene and per-frame set-up around the span kernel.
#include "simd/renderer.h"

#include <cmath>
#include <limits>

#include "simd/span_walker.h"

namespace slr::simd {
namespace {

std::ptrdiff_t RowStride(int width) { return (std::ptrdiff_t(width) + 15) / 16 * 16 + kRowPadding; }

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
        const float spec = base > 0.0f ? std::pow(base, m.n) : 0.0f;
        const glm::vec3 ip(lights.r[l], lights.g[l], lights.b[l]);
        const glm::vec3 kd(m.kd[0], m.kd[1], m.kd[2]), ks(m.ks[0], m.ks[1], m.ks[2]);
        c += att * ip * (kd * nl + ks * spec);
    }
    return c;
}

}  // namespace

Renderer::Renderer(const Scene& scene, Target target)
    : scene_(scene),
      target_(target),
      kernel_(GetSpanFunction(target)),
      world_(BuildWorldGeometry(scene)),
      camera_(MakeCameraTransform(scene.camera, scene.width, scene.height)) {
    const std::vector<LightSample> samples = ExpandLights(scene.lights);
    const std::size_t n = samples.size();
    lightData_.assign(7 * n, 0.0f);
    float* cols[7];
    for (int k = 0; k < 7; ++k) cols[k] = lightData_.data() + k * n;
    std::size_t slot = 0;
    for (int pass = 0; pass < 2; ++pass) {  // directional lights first
        for (const LightSample& s : samples) {
            if (s.directional != (pass == 0)) continue;
            const Vec3 xyz = s.directional ? s.toLight : s.position;
            for (int k = 0; k < 3; ++k) cols[k][slot] = float(xyz[k]);
            for (int k = 0; k < 3; ++k) cols[3 + k][slot] = float(s.intensity[k]);
            cols[6][slot] = float(s.attenuation);
            params_.lights.numDirectional += s.directional;
            params_.lights.numPoint += !s.directional;
            ++slot;
        }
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

    stride_ = RowStride(scene.width);
    const std::size_t size = std::size_t(stride_) * std::size_t(scene.height) + kRowPadding;
    r_.resize(size);
    g_.resize(size);
    b_.resize(size);
    z_.resize(size);
    depth_.resize(size);
    id_.resize(size);
}

void Renderer::LightVertices(std::vector<Vec3>& front, std::vector<Vec3>* back) const {
    front.resize(world_.positions.size());
    if (back) back->resize(world_.positions.size());
    const glm::vec3 eye(params_.eye[0], params_.eye[1], params_.eye[2]);
    const glm::vec3 viewVector(params_.viewVector[0], params_.viewVector[1], params_.viewVector[2]);
    for (std::size_t v = 0; v < world_.positions.size(); ++v) {
        const glm::vec3 p(world_.positions[v]);
        const glm::vec3 n(world_.normals[v]);
        const glm::vec3 view = camera_.perspective ? glm::normalize(eye - p) : viewVector;
        const MaterialConstants& m = materials_[std::size_t(world_.vertexMaterial[v])];
        front[v] = Vec3(IlluminateFloat(params_, m, p, n, view));
        if (back) (*back)[v] = Vec3(IlluminateFloat(params_, m, p, -n, view));
    }
}

void Renderer::RenderFrame(RenderStats* stats) {
    RenderStats local;
    RenderStats& st = stats ? *stats : local;
    st = RenderStats{};
    VertexColours colours;
    if (params_.shading == KernelShading::kGouraud) {
        LightVertices(front_, params_.twoSided ? &back_ : nullptr);
        colours = {&front_, params_.twoSided ? &back_ : nullptr};
    }
    triangles_ = RunVertexStage(camera_, world_, scene_.render.cull, colours, &st.vertex);
    st.screenTriangles = triangles_.size();

    const Vec3& bg = scene_.background;
    std::fill(r_.begin(), r_.end(), float(bg.x));
    std::fill(g_.begin(), g_.end(), float(bg.y));
    std::fill(b_.begin(), b_.end(), float(bg.z));
    std::fill(z_.begin(), z_.end(), 1.0f);
    std::fill(depth_.begin(), depth_.end(), std::numeric_limits<float>::infinity());
    std::fill(id_.begin(), id_.end(), kNoTriangle);
    const FrameView frame{r_.data(), g_.data(), b_.data(), z_.data(), depth_.data(), id_.data(), stride_};

    const bool perspective = params_.perspectiveInterpolation && camera_.perspective;
    for (std::size_t t = 0; t < triangles_.size(); ++t) {
        const ScreenTriangle& tri = triangles_[t];
        const auto& source = world_.triangles[tri.source];
        TriangleConstants tc;
        tc.id = std::uint32_t(t);
        tc.material = source.material;
        for (int k = 0; k < 3; ++k) tc.faceNormal[k] = float(source.faceNormal[k]);
        // Per-vertex slot values in double; the kernel gets a0 and the differences in float.
        double values[3][kNumSlots] = {};
        for (int v = 0; v < 3; ++v) {
            const ScreenVertex& sv = tri.v[v];
            const double weight = perspective ? sv.q : 1.0;
            values[v][kSlotZ] = sv.zWin;
            values[v][kSlotQ] = sv.q;
            values[v][kSlotDepth] = sv.viewDepth;
            for (int k = 0; k < 3; ++k) {
                values[v][kSlotPosition + k] = sv.varyings[kVaryingPosition + k] * weight;
                values[v][kSlotNormal + k] = sv.varyings[kVaryingNormal + k] * weight;
                values[v][kSlotColour + k] = sv.varyings[kVaryingColour + k] * weight;
            }
        }
        for (int s = 0; s < kNumSlots; ++s) {
            tc.a0[s] = float(values[0][s]);
            tc.d1[s] = float(values[1][s] - values[0][s]);
            tc.d2[s] = float(values[2][s] - values[0][s]);
        }

        SpanWalker walker(tri, scene_.width, scene_.height);
        // Barycentrics: b1 = E_2 / A (edge 2 is opposite vertex 1), b2 = E_0 / A.
        const double invArea = 1.0 / double(walker.Area2());
        const float db1 = float(double(walker.EdgeStepX(2)) * invArea);
        const float db2 = float(double(walker.EdgeStepX(0)) * invArea);
        SpanWalker::Span span;
        while (walker.Next(span)) {
            const SpanInput input{span.y,
                                  span.x0,
                                  span.x1,
                                  float(double(span.edgeAtX0[2]) * invArea),
                                  float(double(span.edgeAtX0[0]) * invArea),
                                  db1,
                                  db2};
            kernel_(params_, tc, input, frame);
            ++st.spans;
            st.samplesCovered += std::size_t(span.x1 - span.x0);
        }
    }
}

Image Renderer::ToImage() const {
    Image img(scene_.width, scene_.height, scene_.background);
    for (int j = 0; j < scene_.height; ++j) {
        for (int i = 0; i < scene_.width; ++i) {
            const std::size_t src = std::size_t(j * stride_ + i), dst = img.Index(i, j);
            img.rgb[3 * dst] = r_[src];
            img.rgb[3 * dst + 1] = g_[src];
            img.rgb[3 * dst + 2] = b_[src];
            img.depth[dst] = depth_[src];
            img.triangle[dst] = id_[src];
        }
    }
    return img;
}

Image Render(const Scene& scene, Target target, RenderStats* stats) {
    Renderer renderer(scene, target);
    renderer.RenderFrame(stats);
    return renderer.ToImage();
}

}  // namespace slr::simd
