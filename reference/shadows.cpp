// SPDX-License-Identifier: MIT
// Exact segment tests, shadow maps, and the shadow model of a scene.
#include "reference/shadows.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/vertex_stage.h"
#include "reference/raster.h"
#include "reference/scanline.h"

namespace slr::ref {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Distance-like closeness of point q (in the triangle's plane) to the boundary of triangle abc.
double BoundaryDistance(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
    auto edge = [&](const Vec3& p0, const Vec3& p1) {
        const Vec3 e = p1 - p0;
        const double len2 = glm::dot(e, e);
        const double t = std::clamp(glm::dot(q - p0, e) / len2, 0.0, 1.0);
        return glm::length(q - (p0 + t * e));
    };
    return std::min({edge(a, b), edge(b, c), edge(c, a)});
}

// The distance between segments p0p1 and q0q1 (closest points: Ericson, Real-Time Collision
// Detection 5.1.9).
double SegmentDistance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
    const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
    const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), f = glm::dot(d2, r);
    double s = 0, t = 0;
    if (a <= 0 && e <= 0) return glm::length(r);
    if (a <= 0) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = glm::dot(d1, r);
        if (e <= 0) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = glm::dot(d1, d2), denom = a * e - b * b;
            s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0) {
                t = 0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1) {
                t = 1;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    return glm::length((p0 + s * d1) - (q0 + t * d2));
}

// The distance from p to triangle abc (closest point by region: Ericson, Real-Time Collision
// Detection 5.1.5).
double PointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return glm::length(ap);
    const Vec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return glm::length(bp);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return glm::length(p - (a + d1 / (d1 - d3) * ab));
    const Vec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return glm::length(cp);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return glm::length(p - (a + d2 / (d2 - d6) * ac));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
        return glm::length(p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b)));
    const double denom = va + vb + vc;
    if (!(denom > 0)) return BoundaryDistance(p, a, b, c);  // degenerate triangle: its edges
    return glm::length(p - (a + ab * (vb / denom) + ac * (vc / denom)));
}

}  // namespace

TriangleBvh::TriangleBvh(const WorldGeometry& world, std::vector<std::uint32_t> triangles)
    : world_(world), tris_(std::move(triangles)) {
    nodes_.reserve(2 * tris_.size() + 1);
    if (!tris_.empty()) Build(0, std::uint32_t(tris_.size()), 0);
}

std::uint32_t TriangleBvh::Build(std::uint32_t first, std::uint32_t count, int depth) {
    const auto index = std::uint32_t(nodes_.size());
    nodes_.emplace_back();
    Vec3 lo(kInf), hi(-kInf);
    for (std::uint32_t k = first; k < first + count; ++k)
        for (auto v : world_.triangles[tris_[k]].v)
            lo = glm::min(lo, world_.positions[v]), hi = glm::max(hi, world_.positions[v]);
    nodes_[index].lo = lo;
    nodes_[index].hi = hi;
    if (count <= 4 || depth > 40) {
        nodes_[index].first = first;
        nodes_[index].count = count;
        return index;
    }
    // Median split along the longest axis of the centroids.
    const Vec3 extent = hi - lo;
    const int axis = extent.x > extent.y ? (extent.x > extent.z ? 0 : 2) : (extent.y > extent.z ? 1 : 2);
    auto centroid = [&](std::uint32_t t) {
        const auto& tr = world_.triangles[t];
        return world_.positions[tr.v[0]][axis] + world_.positions[tr.v[1]][axis] + world_.positions[tr.v[2]][axis];
    };
    const std::uint32_t mid = first + count / 2;
    std::nth_element(tris_.begin() + first, tris_.begin() + mid, tris_.begin() + first + count,
                     [&](std::uint32_t a, std::uint32_t b) { return centroid(a) < centroid(b); });
    const std::uint32_t left = Build(first, mid - first, depth + 1);
    const std::uint32_t right = Build(mid, first + count - mid, depth + 1);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
}

template <class Visit>
void TriangleBvh::ForEachNearSegment(const Vec3& origin, const Vec3& dir, double tMin, double tMax, double widen,
                                     std::uint32_t exclude, Visit visit) const {
    std::vector<std::uint32_t> stack;
    if (!nodes_.empty()) stack.push_back(0);
    while (!stack.empty()) {
        const Node& node = nodes_[stack.back()];
        stack.pop_back();
        double t0 = tMin, t1 = tMax;
        bool inside = true;
        for (int k = 0; k < 3 && inside; ++k) {  // slab test
            const double lo = node.lo[k] - widen, hi = node.hi[k] + widen;
            if (dir[k] == 0) {
                inside = origin[k] >= lo && origin[k] <= hi;
            } else {
                double ta = (lo - origin[k]) / dir[k], tb = (hi - origin[k]) / dir[k];
                if (ta > tb) std::swap(ta, tb);
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
                inside = t0 <= t1;
            }
        }
        if (!inside) continue;
        if (node.count == 0) {
            stack.push_back(node.left);
            stack.push_back(node.right);
            continue;
        }
        for (std::uint32_t k = node.first; k < node.first + node.count; ++k)
            if (tris_[k] != exclude && visit(tris_[k])) return;
    }
}

namespace {

// Moller-Trumbore with inclusive edges: does origin + t dir, tMin < t < tMax, hit triangle abc?
bool SegmentHits(const Vec3& origin, const Vec3& dir, double tMin, double tMax, const Vec3& a, const Vec3& b,
                 const Vec3& c) {
    const Vec3 e1 = b - a, e2 = c - a, p = glm::cross(dir, e2);
    const double det = glm::dot(e1, p);
    if (det == 0) return false;
    const Vec3 s = origin - a;
    const double u = glm::dot(s, p) / det;
    const Vec3 q = glm::cross(s, e1);
    const double v = glm::dot(dir, q) / det;
    const double t = glm::dot(e2, q) / det;
    return t > tMin && t < tMax && u >= 0 && v >= 0 && u + v <= 1;
}

}  // namespace

bool TriangleBvh::Occluded(const Vec3& origin, const Vec3& dir, double tMin, double tMax, std::uint32_t exclude) const {
    bool hit = false;
    ForEachNearSegment(origin, dir, tMin, tMax, 0, exclude, [&](std::uint32_t t) {
        const auto& tr = world_.triangles[t];
        hit = SegmentHits(origin, dir, tMin, tMax, world_.positions[tr.v[0]], world_.positions[tr.v[1]],
                          world_.positions[tr.v[2]]);
        return hit;  // the first hit decides
    });
    return hit;
}

TriangleBvh::Occlusion TriangleBvh::OccludedWithin(const Vec3& origin, const Vec3& dir, double tMin, double tMax,
                                                   double tolerance, std::uint32_t exclude, bool everyBoundary) const {
    bool hit = false, robustHit = false, nearMiss = false;
    const Vec3 from = origin + tMin * dir, to = origin + tMax * dir;
    ForEachNearSegment(origin, dir, tMin, tMax, tolerance, exclude, [&](std::uint32_t t) {
        const auto& tr = world_.triangles[t];
        const Vec3& a = world_.positions[tr.v[0]];
        const Vec3& b = world_.positions[tr.v[1]];
        const Vec3& c = world_.positions[tr.v[2]];
        const bool inTriangle = SegmentHits(origin, dir, tMin, tMax, a, b, c);
        hit |= inTriangle;
        // Within the tolerance of flipping: the segment passes that close to an edge (then a
        // point that close to the origin sees the edge's shadow boundary, the side of its
        // volume, pass by), however the segment meets the triangle's plane.
        const double d = std::min(
            {SegmentDistance(from, to, a, b), SegmentDistance(from, to, b, c), SegmentDistance(from, to, c, a)});
        // A robust hit also needs the origin beyond the tolerance of the triangle's plane (else
        // the point may be on its other side, where the segment misses).
        const double plane = std::abs(glm::dot(tr.faceNormal, origin - a));
        if (inTriangle && d > tolerance && plane > tolerance) robustHit = true;
        if (d <= tolerance) nearMiss = true;
        return robustHit && !everyBoundary;  // a robust hit decides, unless every boundary counts
    });
    const bool ambiguous = everyBoundary ? nearMiss || (hit && !robustHit) : hit ? !robustHit : nearMiss;
    return {hit, ambiguous};
}

bool TriangleBvh::NearPoint(const Vec3& p, double radius, std::uint32_t exclude) const {
    std::vector<std::uint32_t> stack;
    if (!nodes_.empty()) stack.push_back(0);
    while (!stack.empty()) {
        const Node& node = nodes_[stack.back()];
        stack.pop_back();
        if (glm::any(glm::lessThan(p, node.lo - radius)) || glm::any(glm::greaterThan(p, node.hi + radius))) continue;
        if (node.count == 0) {
            stack.push_back(node.left);
            stack.push_back(node.right);
            continue;
        }
        for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
            if (tris_[k] == exclude) continue;
            const auto& tr = world_.triangles[tris_[k]];
            if (PointTriangleDistance(p, world_.positions[tr.v[0]], world_.positions[tr.v[1]],
                                      world_.positions[tr.v[2]]) <= radius)
                return true;
        }
    }
    return false;
}

int CubeFace(const Vec3& d) {
    const Vec3 a = glm::abs(d);
    if (a.x >= a.y && a.x >= a.z) return d.x >= 0 ? 0 : 1;
    if (a.y >= a.z) return d.y >= 0 ? 2 : 3;
    return d.z >= 0 ? 4 : 5;
}

ShadowMap BuildShadowMap(const WorldGeometry& world, const LightSample& light, int size, double slopeBias, int pcf) {
    ShadowMap map;
    map.size = size;
    Vec3 lo(kInf), hi(-kInf);
    for (const auto& p : world.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const Vec3 centre = world.positions.empty() ? Vec3(0) : 0.5 * (lo + hi);
    const double radius = world.positions.empty() ? 1.0 : std::max(1e-6, glm::length(hi - lo) / 2);
    std::vector<Camera> cameras;
    if (light.directional) {
        Camera c;
        c.projection = Projection::kOrthographic;
        c.eye = centre + light.toLight * (2 * radius + 1);
        c.target = centre;
        c.up = std::abs(light.toLight.y) > 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
        c.height = 2 * radius;
        c.nearPlane = 0;
        c.farPlane = 4 * radius + 2;
        cameras.push_back(c);
    } else {
        map.cube = true;
        const double reach = glm::length(light.position - centre) + radius;
        const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        const Vec3 ups[6] = {{0, -1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0, -1, 0}, {0, -1, 0}};
        for (int f = 0; f < 6; ++f) {
            Camera c;
            c.eye = light.position;
            c.target = light.position + axes[f];
            c.up = ups[f];
            c.fovYDeg = 90;
            c.nearPlane = std::max(1e-4 * reach, 1e-6);
            c.farPlane = 2 * reach + 1;
            cameras.push_back(c);
        }
    }
    for (const Camera& c : cameras) {
        ShadowMapFace face;
        face.camera = MakeCameraTransform(c, size, size);
        face.depth.assign(std::size_t(size) * std::size_t(size), std::numeric_limits<float>::infinity());
        const ScreenGeometry g = RunVertexStageIndexed(face.camera, world, Cull::kNone, {});
        for (std::size_t t = 0; t < g.size(); ++t) {
            const ScreenTriangle tri = g.Get(t);
            const ScanlineWalker walker(tri, Interpolation::kPerspective, size, size);
            const TriangleCoverage cov = SetupCoverage(tri, size);
            for (int j = cov.rowBegin; j < cov.rowEnd; ++j) {
                const Span s = CoveredSpan(cov, j, size);
                for (int i = s.begin; i < s.end; ++i) {
                    auto depthAt = [&](int x, int y) {
                        return walker.DirectValue(kInterpDepthQ, x, y) / walker.DirectValue(kInterpQ, x, y);
                    };
                    const double d = depthAt(i, j);
                    double offset = 0;
                    if (slopeBias > 0) {
                        // The plane's depth change to the four neighbouring texel centres: a
                        // lookup within half a texel of this centre, or a tap pcf texels away,
                        // sees at most (2 pcf + 1) times it. Clamped at kMaxShadowSlope texel
                        // widths (a texel spans c.height / size, or 2 d / size on a cube face).
                        double slope = 0;
                        for (const auto& [di, dj] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}})
                            slope = std::max(slope, std::abs(depthAt(i + di, j + dj) - d));
                        const double texelWidth = (c.projection == Projection::kOrthographic ? c.height : 2 * d) / size;
                        slope = std::min(slope, kMaxShadowSlope * texelWidth);
                        offset = slopeBias * (2 * pcf + 1) * slope;
                    }
                    float& texel = face.depth[std::size_t(j) * std::size_t(size) + std::size_t(i)];
                    texel = std::min(texel, float(d + offset));
                }
            }
        }
        map.faces.push_back(std::move(face));
    }
    return map;
}

std::unique_ptr<ShadowModel> ShadowModel::Create(const Scene& scene, const WorldGeometry& world,
                                                 const std::vector<LightSample>& lights) {
    const ShadowSettings& s = scene.render.shadows;
    if (s.method == ShadowMethod::kNone) return nullptr;
    std::unique_ptr<ShadowModel> m(new ShadowModel());
    m->method_ = s.method;
    m->world_ = world;
    m->lights_ = lights;
    m->bias_ = s.bias;
    m->pcf_ = s.pcf;
    Vec3 lo(kInf), hi(-kInf);
    for (const auto& p : world.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    m->sceneRadius_ = world.positions.empty() ? 1.0 : std::max(1e-6, glm::length(hi - lo) / 2);
    if (s.method == ShadowMethod::kMap) {
        for (const LightSample& l : lights)
            m->maps_.push_back(BuildShadowMap(m->world_, l, s.mapSize, s.slopeBias, s.pcf));
    } else {
        std::vector<std::uint32_t> occluders;
        for (std::uint32_t t = 0; t < m->world_.triangles.size(); ++t)
            if (s.method == ShadowMethod::kVolume || !m->world_.triangles[t].receiver) occluders.push_back(t);
        m->occluders_ = std::make_unique<TriangleBvh>(m->world_, std::move(occluders));
    }
    return m;
}

void ShadowModel::Evaluate(const ShadowQuery& query, double* vis) const {
    EvaluateWithAmbiguity(query, 0.0, vis, nullptr);
}

double ShadowModel::MapLookup(const ShadowMap& map, const Vec3& p, const Vec3& lightPos, double tolerance,
                              double positionError, double* ambiguity) const {
    const Vec3 toPoint = p - lightPos;
    const ShadowMapFace& face = map.faces[map.cube ? std::size_t(CubeFace(toPoint)) : 0];
    if (map.cube) {  // another face if the major axis is within reach of a tie
        const Vec3 a = glm::abs(toPoint);
        const double top = std::max({a.x, a.y, a.z}), reach = 2 * positionError + tolerance * top;
        const int nearTop = (top - a.x <= reach) + (top - a.y <= reach) + (top - a.z <= reach);
        if (nearTop > 1 && ambiguity) *ambiguity = 1;
    }
    const Vec4 clip = face.camera.viewProjection * Vec4(p, 1.0);
    if (!(clip.w > 0)) return 1.0;
    const double sx = (clip.x / clip.w * 0.5 + 0.5) * map.size, sy = (0.5 - clip.y / clip.w * 0.5) * map.size;
    const double depth = glm::dot(p - face.camera.eye, face.camera.forward);
    // The texel whose centre is nearest, and its neighbours within the PCF radius.
    const int ci = int(std::floor(sx)), cj = int(std::floor(sy));
    // How near the lookup came to a texel boundary (in texels) or to the compare flipping.
    const double fx = sx - std::floor(sx), fy = sy - std::floor(sy);
    // A position error e moves the texel coordinate by <= e size proj[0][0] / 2 per unit of NDC
    // (orthographic), or by <= e size proj[0][0] / depth (a 90-degree cube face, |NDC| <= 1).
    const double texelsPerUnit = face.camera.perspective ? map.size * face.camera.projection[0][0] / depth
                                                         : map.size * face.camera.projection[0][0] / 2;
    const bool nearTexelEdge =
        std::min({fx, 1 - fx, fy, 1 - fy}) <= tolerance * map.size + positionError * texelsPerUnit;
    int lit = 0, uncertain = 0, taps = 0;
    for (int dj = -pcf_; dj <= pcf_; ++dj) {
        for (int di = -pcf_; di <= pcf_; ++di) {
            const int i = std::clamp(ci + di, 0, map.size - 1), j = std::clamp(cj + dj, 0, map.size - 1);
            const double stored = face.depth[std::size_t(j) * std::size_t(map.size) + std::size_t(i)];
            ++taps;
            const bool tapLit = depth - bias_ <= stored;
            lit += tapLit;
            if (nearTexelEdge || std::abs(depth - bias_ - stored) <=
                                     tolerance * (std::abs(depth) + std::abs(stored) + 1) + positionError)
                ++uncertain;
        }
    }
    if (ambiguity) *ambiguity = std::max(*ambiguity, double(uncertain) / taps);
    return double(lit) / taps;
}

void ShadowModel::EvaluateWithAmbiguity(const ShadowQuery& query, double tolerance, double* vis, double* ambiguity,
                                        double positionError) const {
    for (std::size_t l = 0; l < lights_.size(); ++l) {
        const LightSample& light = lights_[l];
        vis[l] = 1.0;
        if (ambiguity) ambiguity[l] = 0.0;
        if (method_ == ShadowMethod::kProjected && !query.receiver) continue;  // only receivers get them
        if (method_ == ShadowMethod::kMap) {
            vis[l] = MapLookup(maps_[l], query.position, light.position, tolerance, positionError,
                               ambiguity ? &ambiguity[l] : nullptr);
            continue;
        }
        // The segment to the light sample (a directional light: beyond every object).
        const Vec3 dir = light.directional ? light.toLight * (4 * sceneRadius_ + glm::length(query.surface) + 1)
                                           : light.position - query.surface;
        // Hits within the touching distance of the point are surfaces touching it (neighbours
        // across an edge), measured in world units at the point's own magnitude: a fraction of
        // the segment would grow with a directional light's segment, i.e. with the scene's size.
        const double length = glm::length(dir);
        const double touching = kTouchingDistance * (glm::length(query.surface) + 1);
        const double tMin = touching / length, tMax = 1 - 1e-9;
        // The surface does not shadow itself (rounding may graze its own plane).
        const bool volume = method_ == ShadowMethod::kVolume;
        if (!ambiguity) {
            vis[l] = occluders_->Occluded(query.surface, dir, tMin, tMax, query.sourceTriangle) ? 0.0 : 1.0;
            continue;
        }
        const TriangleBvh::Occlusion occlusion =
            occluders_->OccludedWithin(query.surface, dir, tMin, tMax, tolerance, query.sourceTriangle, volume);
        const bool blocked = occlusion.blocked;
        bool uncertain = occlusion.ambiguous;
        vis[l] = blocked ? 0.0 : 1.0;
        // Another surface within the tolerance of the point (a neighbour across an edge, an
        // object touching or piercing the receiver) bounds its shadow there: volumes compare
        // depths at the point, projected polygons end where an occluder meets the receiver.
        // The radius also covers the touching distance, so that a surface ignored as touching
        // is never a confident answer.
        if (!uncertain && (volume || !blocked) &&
            occluders_->NearPoint(query.surface, std::max(tolerance, touching), query.sourceTriangle))
            uncertain = true;
        ambiguity[l] = uncertain ? 1.0 : 0.0;
    }
}

}  // namespace slr::ref
