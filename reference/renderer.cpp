// SPDX-License-Identifier: MIT
// The reference renderer: vertex stage, scanline walk, span shading.
#include "reference/renderer.h"

#include <algorithm>
#include <stdexcept>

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
    return {vec(kVaryingPosition), vec(kVaryingNormal), vec(kVaryingColour), values[kInterpDepthQ] / q, {}};
}

Vec3 SurfacePoint(const SampleVaryings& s, Interpolation interpolation, const CameraTransform& camera, int i, int j) {
    if (interpolation == Interpolation::kPerspective || !camera.perspective) return s.position;
    // Screen interpolation under perspective: the view depth (d q / q, both affine in screen
    // space) is exact, the position is not.
    return camera.PointAtViewDepth(i + 0.5, j + 0.5, s.viewDepth);
}

Vec3 ShadeSample(const SampleVaryings& s, const ScanSpan& span, const ShadingContext& ctx, int i, int j,
                 const Vec3* lightColours) {
    if (ctx.shading == Shading::kGouraud) {
        if (!ctx.gouraudLightTerms) return s.colour;
        // The textbook's shadow in any shading: a light's term counts where the light is seen.
        std::vector<double> vis(ctx.lighting.lights->size());
        const Vec3 surface = SurfacePoint(s, ctx.interpolation, *ctx.camera, i, j);
        ctx.visibility->Evaluate({s.position, surface, s.normal, span.source, span.receiver, i, j}, vis.data());
        Vec3 colour = s.colour;
        for (std::size_t l = 0; l < vis.size(); ++l) colour += vis[l] * lightColours[l];
        return colour;
    }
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

void ShadeSpan(const ScanSpan& span, const ShadingContext& ctx, Image& image, std::vector<double>& zBuffer,
               std::vector<SampleVaryings>* samples) {
    std::array<double, kNumInterpolants> values = span.start;
    std::array<double, 2> plane = {span.planeDepthQ[0], span.planeQ[0]};  // (polygon pieces)
    std::vector<Vec3> lightValues = span.lightStart, lightColours(span.lightStart.size());
    const std::size_t numLights = lightValues.size();
    for (int x = span.x0; x < span.x1; ++x) {
        const std::size_t index = image.Index(x, span.y);
        if (values[kInterpZWin] < zBuffer[index]) {
            const SampleVaryings s = RecoverVaryings(values, ctx.interpolation);
            const double scale = ctx.interpolation == Interpolation::kPerspective ? 1.0 / values[kInterpQ] : 1.0;
            for (std::size_t l = 0; l < numLights; ++l) lightColours[l] = lightValues[l] * scale;
            const Vec3 colour = ShadeSample(s, span, ctx, x, span.y, lightColours.data());
            zBuffer[index] = values[kInterpZWin];
            image.depth[index] = span.polygonPiece ? plane[0] / plane[1] : s.viewDepth;
            image.triangle[index] = span.triangle;
            for (int c = 0; c < 3; ++c) image.rgb[3 * index + c] = colour[c];
            if (samples) {
                (*samples)[index] = s;
                (*samples)[index].lightColours = lightColours;
            }
        }
        for (int k = 0; k < kNumInterpolants; ++k) values[k] += span.step[k];  // I(x+1) = I(x) + dI
        for (std::size_t l = 0; l < numLights; ++l) lightValues[l] += span.lightStep[l];
        plane[0] += span.planeDepthQ[1], plane[1] += span.planeQ[1];
    }
}

Vec3 ShadeTriangleAt(const ScreenTriangle& tri, const WorldGeometry::Triangle& source, const ShadingContext& ctx,
                     int width, int height, int i, int j) {
    if (ctx.gouraudLightTerms) throw std::logic_error("ShadeTriangleAt: Gouraud with shadows has light terms apart");
    const ScanlineWalker walker(tri, ctx.interpolation, width, height);
    std::array<double, kNumInterpolants> values;
    for (int k = 0; k < kNumInterpolants; ++k) values[k] = walker.DirectValue(k, i, j);
    ScanSpan span;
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

VertexColours GouraudTerms::Ambient(bool twoSided, bool negateBackNormals) const {
    VertexColours c{&ambientFront, twoSided ? &ambientBack : nullptr};
    c.negateBackNormals = negateBackNormals;
    return c;
}

VertexColours GouraudTerms::Light(std::size_t l, bool twoSided, bool negateBackNormals) const {
    VertexColours c{&front[l], twoSided ? &back[l] : nullptr};
    c.negateBackNormals = negateBackNormals;
    return c;
}

GouraudTerms LightVertexTerms(const WorldGeometry& world, const ShadingContext& ctx) {
    GouraudTerms terms;
    const std::vector<LightSample>& lights = *ctx.lighting.lights;
    const std::size_t n = world.positions.size();
    const std::vector<LightSample> none;
    terms.ambientFront.resize(n);
    terms.ambientBack.resize(n);
    terms.front.assign(lights.size(), std::vector<Vec3>(n));
    terms.back.assign(lights.size(), std::vector<Vec3>(n));
    std::vector<LightingModel> alone(lights.size());
    std::vector<std::vector<LightSample>> one(lights.size());
    for (std::size_t l = 0; l < lights.size(); ++l) {
        one[l] = {lights[l]};
        alone[l] = {Vec3(0), &one[l], ctx.lighting.specular};
    }
    const LightingModel ambientOnly{ctx.lighting.ambient, &none, ctx.lighting.specular};
    for (std::size_t v = 0; v < n; ++v) {
        const Vec3& p = world.positions[v];
        const Vec3& normal = world.normals[v];
        const Vec3 view = ctx.camera->ViewVector(p);
        const Material& material = (*ctx.materials)[world.vertexMaterial[v]];
        terms.ambientFront[v] = terms.ambientBack[v] = Illuminate(ambientOnly, material, p, normal, view);
        for (std::size_t l = 0; l < lights.size(); ++l) {
            terms.front[l][v] = Illuminate(alone[l], material, p, normal, view);
            terms.back[l][v] = Illuminate(alone[l], material, p, -normal, view);
        }
    }
    return terms;
}

std::vector<std::vector<ScreenTriangle>> LightTermTriangles(const CameraTransform& camera, const WorldGeometry& world,
                                                            Cull cull, const GouraudTerms& terms, bool twoSided,
                                                            bool negateBackNormals,
                                                            const std::vector<ScreenTriangle>& triangles) {
    std::vector<std::vector<ScreenTriangle>> out(terms.front.size());
    for (std::size_t l = 0; l < out.size(); ++l) {
        out[l] = RunVertexStage(camera, world, cull, terms.Light(l, twoSided, negateBackNormals));
        bool same = out[l].size() == triangles.size();
        for (std::size_t t = 0; same && t < triangles.size(); ++t)
            for (int k = 0; k < 3; ++k)
                same &= out[l][t].v[std::size_t(k)].x == triangles[t].v[std::size_t(k)].x &&
                        out[l][t].v[std::size_t(k)].y == triangles[t].v[std::size_t(k)].y &&
                        out[l][t].source == triangles[t].source;
        if (!same) throw std::logic_error("LightTermTriangles: the vertex stage made other triangles for a light");
    }
    return out;
}

namespace {

// The rows of each scanned polygon (the textbook's scan: values along its edges, steps along
// each span) of its interpolants, and of each light term's colour.
void ScanPolygonRows(const std::vector<ScreenPolygon>& polygons,
                     const std::vector<std::vector<ScreenPolygon>>& lightPolygons, Interpolation interpolation,
                     int height, std::vector<PolygonRows>& polygonRows,
                     std::vector<std::vector<PolygonRows>>& lightRows) {
    for (std::size_t p = 0; p < polygons.size(); ++p) {
        if (polygons[p].fate != ScreenPolygon::Fate::kScanned) continue;
        std::vector<double> values;
        for (const ScreenVertex& v : polygons[p].v) {
            const auto i = VertexInterpolants(v, interpolation);
            values.insert(values.end(), i.begin(), i.end());
        }
        polygonRows[p] = PolygonRows(polygons[p], values, kNumInterpolants, height);
        for (const std::vector<ScreenPolygon>& lp : lightPolygons) {
            std::vector<double> colour;
            for (const ScreenVertex& v : lp[p].v) {
                const auto i = VertexInterpolants(v, interpolation);
                colour.insert(colour.end(), i.begin() + kInterpVaryings + kVaryingColour,
                              i.begin() + kInterpVaryings + kVaryingColour + 3);
            }
            lightRows[p].emplace_back(lp[p], colour, 3, height);
        }
    }
}

}  // namespace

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
    GouraudTerms terms;
    ctx.gouraudLightTerms = ctx.shading == Shading::kGouraud && ctx.visibility != nullptr;
    if (ctx.gouraudLightTerms) {
        terms = LightVertexTerms(world, ctx);
        colours = terms.Ambient(ctx.twoSided, ctx.backFacesFlipped);
    } else if (ctx.shading == Shading::kGouraud) {
        LightVertices(world, ctx, &front, ctx.twoSided ? &back : nullptr);
        colours = {&front, ctx.twoSided ? &back : nullptr};
    }
    colours.negateBackNormals = ctx.backFacesFlipped;
    out.triangles = RunVertexStage(camera, world, scene.render.cull, colours, &st.vertex);
    out.polygons = ProjectPolygons(camera, world, scene.render.cull, colours, &st.polygons);
    out.lightTriangles.clear();
    std::vector<std::vector<ScreenPolygon>> lightPolygons;
    if (ctx.gouraudLightTerms) {
        out.lightTriangles = LightTermTriangles(camera, world, scene.render.cull, terms, ctx.twoSided,
                                                ctx.backFacesFlipped, out.triangles);
        for (std::size_t l = 0; l < lights.size(); ++l)
            lightPolygons.push_back(
                ProjectPolygons(camera, world, scene.render.cull, terms.Light(l, ctx.twoSided, ctx.backFacesFlipped)));
    }
    // A scanned polygon's rows: its interpolants, and each light term's colour (3 values).
    std::vector<PolygonRows> polygonRows(out.polygons.size());
    std::vector<std::vector<PolygonRows>> lightRows(out.polygons.size());
    ScanPolygonRows(out.polygons, lightPolygons, ctx.interpolation, scene.height, polygonRows, lightRows);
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
        // Each light term's walk: the same triangle (so the same spans), its own colours.
        std::vector<ScanlineWalker> lightWalkers;
        for (const auto& lt : out.lightTriangles)
            lightWalkers.emplace_back(lt[t], ctx.interpolation, scene.width, scene.height);
        ScanSpan span, lightSpan;
        span.lightStart.resize(lightWalkers.size());
        span.lightStep.resize(lightWalkers.size());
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
            for (std::size_t l = 0; l < lightWalkers.size(); ++l) {
                if (!lightWalkers[l].Next(lightSpan) || lightSpan.y != span.y || lightSpan.x0 != span.x0)
                    throw std::logic_error("reference: a light term's walk left its triangle's spans");
                for (int c = 0; c < 3; ++c) {
                    span.lightStart[l][c] = lightSpan.start[kInterpVaryings + kVaryingColour + c];
                    span.lightStep[l][c] = lightSpan.step[kInterpVaryings + kVaryingColour + c];
                }
            }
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
                const std::size_t p = std::size_t(source.polygon);
                for (std::size_t l = 0; l < lightRows[p].size(); ++l) {
                    lightRows[p][l].Span(span.y, span.x0, start.data(), step.data());
                    for (int c = 0; c < 3; ++c)
                        span.lightStart[l][c] = start[std::size_t(c)], span.lightStep[l][c] = step[std::size_t(c)];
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
