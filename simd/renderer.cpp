// SPDX-License-Identifier: MIT
// The renderer: per-scene set-up (light table, materials, planes) and the frame's stages in
// order; the stages themselves are in the files renderer_state.h lists.
#include "simd/renderer.h"

#include <algorithm>

#include "simd/renderer_state.h"

namespace slr::simd {

// The kernel's light table order: directional light samples first, then point ones.
std::vector<LightSample> KernelLightOrder(const Scene& scene) {
    const std::vector<LightSample> samples = ExpandLights(scene.lights);
    std::vector<LightSample> order;
    for (int pass = 0; pass < 2; ++pass)
        for (const LightSample& s : samples)
            if (s.directional == (pass == 0)) order.push_back(s);
    return order;
}

std::shared_ptr<const ShadowGeometry> BuildShadowGeometry(const Scene& scene, const ref::ShadowModel* reference) {
    if (scene.render.shadows.method == ShadowMethod::kNone) return nullptr;
    if (!reference || scene.render.shadows.method != ShadowMethod::kMap)
        return std::make_shared<const ShadowGeometry>(scene, BuildWorldGeometry(scene), KernelLightOrder(scene));
    // The reference's maps (ExpandLights' order) in the kernel's light order.
    const std::vector<LightSample> samples = ExpandLights(scene.lights);
    const std::vector<ref::ShadowMap>& maps = reference->Maps();
    if (maps.size() != samples.size()) throw std::logic_error("BuildShadowGeometry: the reference's maps");
    std::vector<const ref::ShadowMap*> ordered;
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t l = 0; l < samples.size(); ++l)
            if (samples[l].directional == (pass == 0)) ordered.push_back(&maps[l]);
    return std::make_shared<const ShadowGeometry>(scene, BuildWorldGeometry(scene), KernelLightOrder(scene), &ordered);
}

RendererState::RendererState(const Scene& sceneToRender, Target kernelTarget, FrameFormat format,
                             std::shared_ptr<const ShadowGeometry> shadowGeometry)
    : scene(sceneToRender),
      target(kernelTarget),
      kernel(GetSpanFunction(kernelTarget)),
      resolve(GetResolveFunction(kernelTarget)),
      lightVertices(GetVertexLightingFunction(kernelTarget)),
      projectVertices(GetVertexProjectionFunction(kernelTarget)),
      tileSpans(GetTileSpansFunction(kernelTarget)),
      clearTile(GetClearTileFunction(kernelTarget)),
      triangleSpans(&TileSpans),
      shadowSpans(&TileSpans),
      polygonSpan(&PolygonSpanConstants),
      world(BuildWorldGeometry(scene)),
      camera(MakeCameraTransform(scene.camera, scene.width, scene.height)),
      maskCamera(MakeCameraTransform(
          [&] {
              Camera c = scene.camera;
              c.nearPlane *= 0.5;
              return c;
          }(),
          scene.width, scene.height)),
      shadows(scene.render.shadows.method != ShadowMethod::kNone ? std::move(shadowGeometry) : nullptr) {
    frame.format = format;
    MakeProjectionPlanes(*this);
    const std::vector<LightSample> kernelOrder = KernelLightOrder(scene);
    const std::size_t n = kernelOrder.size();
    lightData.assign(7 * n, 0.0f);
    float* cols[7];
    for (int k = 0; k < 7; ++k) cols[k] = lightData.data() + k * n;
    for (std::size_t slot = 0; slot < n; ++slot) {
        const LightSample& s = kernelOrder[slot];
        const Vec3 xyz = s.directional ? s.toLight : s.position;
        for (int k = 0; k < 3; ++k) cols[k][slot] = float(xyz[k]);
        for (int k = 0; k < 3; ++k) cols[3 + k][slot] = float(s.intensity[k]);
        cols[6][slot] = float(s.attenuation);
        params.lights.numDirectional += s.directional;
        params.lights.numPoint += !s.directional;
    }
    params.lights.x = cols[0];
    params.lights.y = cols[1];
    params.lights.z = cols[2];
    params.lights.r = cols[3];
    params.lights.g = cols[4];
    params.lights.b = cols[5];
    params.lights.attenuation = cols[6];

    for (const Material& m : scene.materials) {
        MaterialConstants c{};
        for (int k = 0; k < 3; ++k) {
            c.ambient[k] = float(scene.ambient[k] * m.ka[k]);
            c.kd[k] = float(m.kd[k]);
            c.ks[k] = float(m.ks[k]);
        }
        c.n = float(m.n);
        materials.push_back(c);
    }
    params.materials = materials.data();
    params.shading = scene.render.shading == Shading::kFlat      ? KernelShading::kFlat
                     : scene.render.shading == Shading::kGouraud ? KernelShading::kGouraud
                                                                 : KernelShading::kPhong;
    params.perspectiveCamera = camera.perspective;
    params.perspectiveInterpolation = scene.render.interpolation == Interpolation::kPerspective;
    params.blinn = scene.render.specular == SpecularModel::kBlinn;
    // The kernel flips a sample's normal only under the per-sample rule; under "facing" the
    // shared stage has negated back faces' normals (VertexColours::negateBackNormals).
    params.twoSided = FlipsPerSample(scene.render);
    for (int k = 0; k < 3; ++k) {
        params.eye[k] = float(camera.eye[k]);
        params.viewVector[k] = float(-camera.forward[k]);
    }

    if (params.shading == KernelShading::kGouraud) vertexLighting = VertexLightingPlanes(world, scene.render.twoSided);
    frame.stride = (std::size_t(scene.width) + 15) / 16 * 16;
    const std::size_t pixels = frame.stride * std::size_t(scene.height);
    frame.z.Resize(pixels);
    if (format == FrameFormat::kFloat) {
        frame.r.Resize(pixels);
        frame.g.Resize(pixels);
        frame.b.Resize(pixels);
        frame.id.Resize(pixels);
    } else {
        frame.rgba.Resize(pixels);
    }
    if (scene.render.shadows.method != ShadowMethod::kNone) {
        switch (scene.render.shadows.method) {
            case ShadowMethod::kMap:
                params.shadows = KernelShadows::kMaps;
                params.maps = this->shadows->maps;
                break;
            case ShadowMethod::kProjected:
                params.receiversOnly = true;
                [[fallthrough]];
            case ShadowMethod::kVolume:
                params.shadows = KernelShadows::kPlanes;
                break;
            case ShadowMethod::kNone:
                break;
        }
    }
    tileSize = std::clamp(scene.render.tileSize, kMinTileSize, kMaxTileSize);
    tileStride = tileSize + 2 * kRowPadding;
    tilesX = (scene.width + tileSize - 1) / tileSize;
    tilesY = (scene.height + tileSize - 1) / tileSize;
    // A chunk's tile counts on cache lines of their own (16 counts to a line).
    frontEnd.tileStride = (std::size_t(tilesX) * std::size_t(tilesY) + 15) / 16 * 16;
}

Renderer::Renderer(const Scene& scene, Target target, FrameFormat format, std::shared_ptr<const ShadowGeometry> shadows)
    : state_(std::make_unique<RendererState>(scene, target, format, std::move(shadows))) {
    SetThreads(1);
}

Renderer::Renderer(const Scene& scene, Target target, FrameFormat format)
    : Renderer(scene, target, format, BuildShadowGeometry(scene)) {}

Renderer::Renderer(const Scene& scene, Target target, FrameFormat format, const Stages& stages)
    : Renderer(scene, target, format, BuildShadowGeometry(scene), stages) {}

Renderer::Renderer(const Scene& scene, Target target, FrameFormat format, std::shared_ptr<const ShadowGeometry> shadows,
                   const Stages& stages)
    : Renderer(scene, target, format, std::move(shadows)) {
    RendererState& state = *state_;
    if (stages.kernel) state.kernel = stages.kernel;
    if (stages.resolve) state.resolve = stages.resolve;
    if (stages.vertexLighting) state.lightVertices = stages.vertexLighting;
    if (stages.vertexProjection) state.projectVertices = stages.vertexProjection;
    if (stages.triangleSpans) state.triangleSpans = stages.triangleSpans;
    if (stages.shadowSpans) state.shadowSpans = stages.shadowSpans;
    if (stages.polygonSpan) state.polygonSpan = stages.polygonSpan;
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;

VertexColours FrameColours(const RendererState& state) {
    VertexColours colours;
    colours.negateBackNormals = FlipsBackFaces(state.scene.render);
    if (state.params.shading != KernelShading::kGouraud) return colours;
    colours.front = &state.front;
    colours.back = state.scene.render.twoSided ? &state.back : nullptr;
    return colours;
}

void Renderer::RunFrontEnd(RenderStats* stats) {
    RendererState& state = *state_;
    state.stats = RenderStats{};
    if (state.threads > 1) AlternateSetUps(state);
    const VertexColours colours = FrameColours(state);
    if (colours.front && GouraudLightTerms(state.params))
        LightVertexTerms(state);  // the ambient term as the colours, each light's apart
    else if (colours.front)
        LightVertices(state, state.front, state.scene.render.twoSided ? &state.back : nullptr);
    if (!state.world.polygons.empty()) ScanPolygons(state, colours);
    simd::RunFrontEnd(state, colours);  // vertex stage, set-up, binning
    if (stats) *stats = state.stats;
}

void Renderer::RenderFrame(RenderStats* stats) {
    RunFrontEnd();
    RendererState& state = *state_;
    state.stencilOracle.clear();
    ProjectShadowGeometry(state);
    DrawTiles(state);
    if (stats) *stats = state.stats;
}

void Renderer::SetThreads(int threads) {
    RendererState& state = *state_;
    state.threads = std::max(1, threads);
    if (!state.pool || state.pool->size() != state.threads) state.pool = std::make_shared<WorkerPool>(state.threads);
    ConfigureThreads(state);
}

void Renderer::UsePool(std::shared_ptr<WorkerPool> pool) {
    state_->pool = std::move(pool);
    state_->threads = state_->pool->size();
    ConfigureThreads(*state_);
}

bool Renderer::PinHelpers(const std::vector<int>& cpus) { return state_->pool->PinHelpers(cpus); }
void Renderer::SetStencilCounting(StencilCounting counting) { state_->stencilCounting = counting; }

void Renderer::GuardRowPadding(bool on) { state_->guardPadding = on; }

std::string Renderer::PaddingViolation() const {
    std::lock_guard<std::mutex> hold(state_->paddingLock);
    return state_->paddingViolation;
}
Target Renderer::target() const { return state_->target; }
int Renderer::tileSize() const { return state_->tileSize; }
std::uint64_t Renderer::HelperRuns() const {
    return state_->pool->participation().helperRuns - state_->helperRunsBefore;
}
Image Renderer::ToImage() const { return simd::ToImage(*state_); }
const RendererState& Renderer::State() const { return *state_; }
std::vector<Renderer::DepthCandidate> Renderer::DepthCandidates(int i, int j) const {
    return simd::DepthCandidates(*state_, i, j);
}
std::vector<float> Renderer::VolumeVisibility(int i, int j) const { return simd::VolumeVisibility(*state_, i, j); }

Image Render(const Scene& scene, Target target, const Renderer::Stages& stages) {
    Renderer renderer(scene, target, FrameFormat::kFloat, stages);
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
