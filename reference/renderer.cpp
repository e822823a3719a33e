// SPDX-License-Identifier: MIT
// The reference renderer: vertex stage, scanline walk, span shading.
#include "reference/renderer.h"

#include "reference/scanline.h"
#include "reference/shadows.h"

namespace slr::ref {

ShadingContext MakeShadingContext(const Scene& scene, const CameraTransform& camera,
                                  const std::vector<LightSample>& lights) {
    ShadingContext ctx;
    ctx.shading = scene.render.shading;
    ctx.interpolation = scene.render.interpolation;
    ctx.twoSided = scene.render.twoSided;
    ctx.sidePerSample = FlipsPerSample(scene.render);
    ctx.backFacesFlipped = FlipsBackFaces(scene.render);
    ctx.lighting = {scene.ambient, &lights, scene.render.specular};
    ctx.materials = &scene.materials;
    ctx.camera = &camera;
    return ctx;
}

SampleVaryings RecoverVaryings(const std::array<double, kNumInterpolants>& values, Interpolation interpolation) {
    const double q = values[kInterpQ];
    const double scale = interpolation == Interpolation::kPerspective ? 1.0 / q : 1.0;
    auto vec = [&](int first) {
        return Vec3(values[kInterpVaryings + first], values[kInterpVaryings + first + 1],
                    values[kInterpVaryings + first + 2]) *
               scale;
    };
    return {vec(kVaryingPosition), vec(kVaryingNormal), vec(kVaryingColour), values[kInterpDepthQ] / q};
}

Vec3 SurfacePoint(const SampleVaryings& s, Interpolation interpolation, const CameraTransform& camera, int i, int j) {
    if (interpolation == Interpolation::kPerspective || !camera.perspective) return s.position;
    // Screen interpolation under perspective: the view depth (d q / q, both affine in screen
    // space) is exact, the position is not.
    return camera.PointAtViewDepth(i + 0.5, j + 0.5, s.viewDepth);
}

Vec3 ShadeSample(const SampleVaryings& s, const SpanSetup& span, const ShadingContext& ctx, int i, int j) {
    if (ctx.shading == Shading::kGouraud) return s.colour;
    Vec3 normal = span.faceNormal;
    if (ctx.shading == Shading::kPhong) {
        const double len = glm::length(s.normal);
        // Opposite vertex normals can interpolate to zero: fall back to the face normal.
        if (len > 0) normal = s.normal / len;
    }
    const Vec3 view = ctx.camera->ViewVector(s.position);
    if (ctx.sidePerSample && glm::dot(normal, view) < 0) normal = -normal;
    const Material& material = (*ctx.materials)[span.material];
    if (!ctx.visibility) return Illuminate(ctx.lighting, material, s.position, normal, view);
    std::vector<double> vis(ctx.lighting.lights->size());
    const Vec3 surface = SurfacePoint(s, ctx.interpolation, *ctx.camera, i, j);
    ctx.visibility->Evaluate({s.position, surface, normal, span.source, span.receiver, i, j}, vis.data());
    return Illuminate(ctx.lighting, material, s.position, normal, view, vis.data());
}

void ShadeSpan(const SpanSetup& span, const ShadingContext& ctx, Image& image, std::vector<double>& zBuffer,
               std::vector<SampleVaryings>* samples) {
    std::array<double, kNumInterpolants> values = span.start;
    std::array<double, 2> plane = {span.planeDepthQ[0], span.planeQ[0]};  // (polygon pieces)
    for (int x = span.x0; x < span.x1; ++x) {
        const std::size_t index = image.Index(x, span.y);
        if (values[kInterpZWin] < zBuffer[index]) {
            const SampleVaryings s = RecoverVaryings(values, ctx.interpolation);
            const Vec3 colour = ShadeSample(s, span, ctx, x, span.y);
            zBuffer[index] = values[kInterpZWin];
            image.depth[index] = span.polygonPiece ? plane[0] / plane[1] : s.viewDepth;
            image.triangle[index] = span.triangle;
            for (int c = 0; c < 3; ++c) image.rgb[3 * index + c] = colour[c];
            if (samples) (*samples)[index] = s;
        }
        for (int k = 0; k < kNumInterpolants; ++k) values[k] += span.step[k];  // I(x+1) = I(x) + dI
        plane[0] += span.planeDepthQ[1], plane[1] += span.planeQ[1];
    }
}

Vec3 ShadeTriangleAt(const ScreenTriangle& tri, const WorldGeometry::Triangle& source, const ShadingContext& ctx,
                     int width, int height, int i, int j) {
    const ScanlineWalker walker(tri, ctx.interpolation, width, height);
    std::array<double, kNumInterpolants> values;
    for (int k = 0; k < kNumInterpolants; ++k) values[k] = walker.DirectValue(k, i, j);
    SpanSetup span;
    span.faceNormal = tri.backFacing && ctx.backFacesFlipped ? -source.faceNormal : source.faceNormal;
    span.material = source.material;
    span.source = tri.source;
    span.receiver = source.receiver;
    return ShadeSample(RecoverVaryings(values, ctx.interpolation), span, ctx, i, j);
}

void LightVertices(const WorldGeometry& world, const ShadingContext& ctx, std::vector<Vec3>* front,
                   std::vector<Vec3>* back) {
    front->resize(world.positions.size());
    if (back) back->resize(world.positions.size());
    for (std::size_t v = 0; v < world.positions.size(); ++v) {
        const Vec3& p = world.positions[v];
        const Vec3& n = world.normals[v];
        const Vec3 view = ctx.camera->ViewVector(p);
        const Material& material = (*ctx.materials)[world.vertexMaterial[v]];
        (*front)[v] = Illuminate(ctx.lighting, material, p, n, view);
        if (back) (*back)[v] = Illuminate(ctx.lighting, material, p, -n, view);
    }
}

Image Render(const Scene& scene, RenderOutputs* outputs, const LightVisibility* visibility) {
    RenderOutputs local;
    RenderOutputs& out = outputs ? *outputs : local;
    RenderStats& st = out.stats;
    st = RenderStats{};
    const WorldGeometry world = BuildWorldGeometry(scene);
    const CameraTransform camera = MakeCameraTransform(scene.camera, scene.width, scene.height);
    const std::vector<LightSample> lights = ExpandLights(scene.lights);

    ShadingContext ctx = MakeShadingContext(scene, camera, lights);
    out.shadows = ShadowModel::Create(scene, world, lights);
    ctx.visibility = visibility ? visibility : out.shadows.get();

    std::vector<Vec3> front, back;
    VertexColours colours;
    if (ctx.shading == Shading::kGouraud) {
        LightVertices(world, ctx, &front, ctx.twoSided ? &back : nullptr);
        colours = {&front, ctx.twoSided ? &back : nullptr};
    }
    colours.negateBackNormals = ctx.backFacesFlipped;
    out.triangles = RunVertexStage(camera, world, scene.render.cull, colours, &st.vertex);
    out.polygons = ProjectPolygons(camera, world, scene.render.cull, colours, &st.polygons);
    std::vector<PolygonRows> polygonRows(out.polygons.size());
    for (std::size_t p = 0; p < out.polygons.size(); ++p) {
        if (out.polygons[p].fate != ScreenPolygon::Fate::kScanned) continue;
        std::vector<double> values;
        for (const ScreenVertex& v : out.polygons[p].v) {
            const auto i = VertexInterpolants(v, ctx.interpolation);
            values.insert(values.end(), i.begin(), i.end());
        }
        polygonRows[p] = PolygonRows(out.polygons[p], values, kNumInterpolants, scene.height);
    }
    const std::vector<ScreenTriangle>& triangles = out.triangles;
    std::vector<SampleVaryings>* samples = nullptr;
    if (out.wantSamples) {
        out.samples.assign(std::size_t(scene.width) * std::size_t(scene.height), SampleVaryings{});
        samples = &out.samples;
    }
    st.screenTriangles = triangles.size();
    st.droppedDegenerate = world.droppedDegenerate;

    Image image(scene.width, scene.height, scene.background);
    std::vector<double> zBuffer(std::size_t(scene.width) * std::size_t(scene.height), 1.0);
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const ScreenTriangle& tri = triangles[t];
        const auto& source = world.triangles[tri.source];
        ScanlineWalker walker(tri, ctx.interpolation, scene.width, scene.height);
        SpanSetup span;
        span.triangle = static_cast<std::uint32_t>(t);
        span.faceNormal = tri.backFacing && ctx.backFacesFlipped ? -source.faceNormal : source.faceNormal;
        span.material = source.material;
        span.source = tri.source;
        span.receiver = source.receiver;
        // A scanned polygon's fan triangle: its own coverage and depth plane (so that the
        // samples and depths are the fan's), the polygon's edge-and-span values for the rest.
        const PolygonRows* rows =
            source.polygon != WorldGeometry::kNoPolygon &&
                    out.polygons[std::size_t(source.polygon)].fate == ScreenPolygon::Fate::kScanned
                ? &polygonRows[std::size_t(source.polygon)]
                : nullptr;
        while (walker.Next(span)) {
            span.polygonPiece = rows != nullptr;
            if (rows) {
                span.planeDepthQ = {span.start[kInterpDepthQ], span.step[kInterpDepthQ]};
                span.planeQ = {span.start[kInterpQ], span.step[kInterpQ]};
                std::array<double, kNumInterpolants> start, step;
                rows->Span(span.y, span.x0, start.data(), step.data());
                for (int k = 0; k < kNumInterpolants; ++k) {
                    if (k == kInterpZWin) continue;
                    span.start[k] = start[k];
                    span.step[k] = step[k];
                }
            }
            ++st.spans;
            st.samplesCovered += std::size_t(span.x1 - span.x0);
            ShadeSpan(span, ctx, image, zBuffer, samples);
        }
    }
    for (auto id : image.triangle) st.pixelsCovered += id != kNoTriangle;
    return image;
}

}  // namespace slr::ref
