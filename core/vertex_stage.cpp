// SPDX-License-Identifier: MIT
// Transform, clipping in homogeneous space, projection and snapping.
#include "core/vertex_stage.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "core/clip.h"

namespace slr {
namespace {

// A vertex during clipping: everything in it is linear along an edge in clip space.
struct ClipVertex {
    Vec4 clip;
    double viewDepth;
    std::array<double, kNumVaryings + 3> varyings;  // + the back-lit colour
};
constexpr int kVaryingBackColour = kNumVaryings;

using Polygon = std::vector<ClipVertex>;

ClipVertex Lerp(const ClipVertex& a, const ClipVertex& b, double t) {
    ClipVertex r;
    r.clip = a.clip + t * (b.clip - a.clip);
    r.viewDepth = a.viewDepth + t * (b.viewDepth - a.viewDepth);
    for (std::size_t k = 0; k < r.varyings.size(); ++k)
        r.varyings[k] = a.varyings[k] + t * (b.varyings[k] - a.varyings[k]);
    return r;
}

// The polygon where distance(clip position) >= 0.
template <class PlaneDistance>
Polygon ClipAgainst(const Polygon& in, PlaneDistance distance) {
    return ClipToHalfSpace(
        in, [&](const ClipVertex& v) { return distance(v.clip); }, Lerp);
}

// Near plane of GL clip space: z >= -w.
double NearDistance(const Vec4& c) { return c.z + c.w; }

// The per-vertex part of the stage: one world vertex into clip space, and its projection.
// (ProjectWorldVertex exposes it, so that scanned polygons get the very vertices their fans do.)
struct Projector {
    const CameraTransform& camera;
    const WorldGeometry& world;
    VertexColours colours;
    double guard;  // the guard band in NDC

    Projector(const CameraTransform& c, const WorldGeometry& w, const VertexColours& col)
        : camera(c), world(w), colours(col), guard(GuardBandNdc(c)) {}

    ClipVertex MakeClipVertex(std::size_t i) const {
        const Vec3& p = world.positions[i];
        ClipVertex v;
        v.clip = camera.viewProjection * Vec4(p, 1.0);
        v.viewDepth = glm::dot(p - camera.eye, camera.forward);
        v.varyings.fill(0.0);
        for (int k = 0; k < 3; ++k) {
            v.varyings[kVaryingPosition + k] = p[k];
            v.varyings[kVaryingNormal + k] = world.normals[i][k];
            if (colours.front) v.varyings[kVaryingColour + k] = (*colours.front)[i][k];
            if (colours.back) v.varyings[kVaryingBackColour + k] = (*colours.back)[i][k];
        }
        return v;
    }

    bool Inside(const Vec4& c) const {
        return NearDistance(c) >= 0 && std::abs(c.x) <= guard * c.w && std::abs(c.y) <= guard * c.w;
    }

    ScreenVertex Project(const ClipVertex& c, bool back) const {
        ScreenVertex s;
        const double invW = 1.0 / c.clip.w;
        const double xNdc = c.clip.x * invW, yNdc = c.clip.y * invW, zNdc = c.clip.z * invW;
        s.sx = (xNdc * 0.5 + 0.5) * camera.width;
        s.sy = (0.5 - yNdc * 0.5) * camera.height;
        s.x = SnapToSubpixel(s.sx);
        s.y = SnapToSubpixel(s.sy);
        s.zWin = zNdc * 0.5 + 0.5;
        s.q = invW;
        s.viewDepth = c.viewDepth;
        std::copy_n(c.varyings.begin(), kNumVaryings, s.varyings.begin());
        if (back) std::copy_n(c.varyings.begin() + kVaryingBackColour, 3, s.varyings.begin() + kVaryingColour);
        if (back && colours.negateBackNormals)
            for (int k = 0; k < 3; ++k) s.varyings[kVaryingNormal + k] = -s.varyings[kVaryingNormal + k];
        return s;
    }
};

}  // namespace

std::optional<ScreenVertex> ProjectWorldVertex(const CameraTransform& camera, const WorldGeometry& world,
                                               const VertexColours& colours, std::uint32_t i, bool back) {
    const Projector projector(camera, world, colours);
    const ClipVertex c = projector.MakeClipVertex(i);
    if (!projector.Inside(c.clip)) return std::nullopt;
    return projector.Project(c, back);
}

namespace {

class VertexStage {
public:
    // Working memory kept between runs.
    struct Buffers {
        std::vector<ClipVertex> clip;
        std::vector<std::uint32_t> frontIndex, backIndex;
    };
    VertexStage(const VertexStageRunner::Job& job, VertexStageStats& stats, Buffers& buffers, ScreenGeometry& out)
        : rejectBeyondFar_(job.rejectBeyondFar),
          camera_(job.camera),
          world_(job.world),
          cull_(job.cull),
          colours_(job.colours),
          stats_(stats),
          projector_(job.camera, job.world, job.colours),
          guard_(projector_.guard),
          clip_(buffers.clip),
          frontIndex_(buffers.frontIndex),
          backIndex_(buffers.backIndex),
          out_(out) {}

    // The world triangles [begin, end), in order. Each vertex is transformed when a triangle
    // first uses it, and projected once if it needs no clipping.
    void Run(std::size_t begin, std::size_t end) {
        Reset(3 * (end - begin), end - begin);
        // The whole mesh: every vertex up front, in world order (a sequential pass, faster than
        // transforming them in the triangles' order).
        const std::size_t n = world_.positions.size();
        if (begin == 0 && end == world_.triangles.size())
            for (std::size_t i = 0; i < n; ++i) Transform(std::uint32_t(i));
        for (std::size_t t = begin; t < end; ++t) Emit(t);
    }

    // Empties out_; no vertex transformed yet.
    void Reset(std::size_t vertexGuess, std::size_t triangleGuess) {
        const std::size_t n = world_.positions.size();
        clip_.resize(n);
        frontIndex_.assign(n, kUnvisited);
        backIndex_.assign(n, kNone);
        out_.vertices.clear();
        out_.triangles.clear();
        out_.vertices.reserve(std::min(n, vertexGuess));
        out_.triangles.reserve(triangleGuess);
    }

    // The world triangles [begin, end) after what out_ holds (vertices already transformed are
    // reused).
    void Append(std::size_t begin, std::size_t end) {
        for (std::size_t t = begin; t < end; ++t) Emit(t);
    }
    std::size_t Triangles() const { return world_.triangles.size(); }

private:
    static constexpr std::uint32_t kNone = 0xFFFFFFFFu;       // no projection: needs clipping
    static constexpr std::uint32_t kUnvisited = 0xFFFFFFFEu;  // not transformed yet

    // World vertex i transformed (once); the index of its projection, or kNone.
    std::uint32_t Visit(std::uint32_t i) {
        if (frontIndex_[i] == kUnvisited) Transform(i);
        return frontIndex_[i];
    }
    void Transform(std::uint32_t i) {
        clip_[i] = MakeClipVertex(i);
        frontIndex_[i] = Inside(clip_[i].clip) ? Append(Project(clip_[i], false)) : kNone;
    }

    ClipVertex MakeClipVertex(std::size_t i) const { return projector_.MakeClipVertex(i); }
    bool Inside(const Vec4& c) const { return projector_.Inside(c); }
    ScreenVertex Project(const ClipVertex& c, bool back) const { return projector_.Project(c, back); }

    std::uint32_t Append(const ScreenVertex& v) {
        out_.vertices.push_back(v);
        return std::uint32_t(out_.vertices.size() - 1);
    }

    // Index of world vertex i's projection lit for the given side.
    std::uint32_t Projected(std::uint32_t i, bool back) {
        if (!back) return frontIndex_[i];
        if (backIndex_[i] == kNone) backIndex_[i] = Append(Project(clip_[i], true));
        return backIndex_[i];
    }

    // Facing, culling, orientation, off-screen test; appends the triangle if it survives.
    // reindex(k, back): the index of corner k's vertex lit for that side.
    template <class Reindex>
    void Finish(std::array<std::uint32_t, 3> idx, std::uint32_t source, const Reindex& reindex) {
        const TriangleVerdict verdict =
            JudgeTriangle(out_.vertices[idx[0]], out_.vertices[idx[1]], out_.vertices[idx[2]], cull_, camera_.width,
                          camera_.height, rejectBeyondFar_);
        if (!KeptAndCounted(verdict, stats_)) return;
        if (verdict.backFacing && (colours_.back || colours_.negateBackNormals))
            for (std::size_t k = 0; k < 3; ++k) idx[k] = reindex(k, true);
        if (verdict.swap12) std::swap(idx[1], idx[2]);
        out_.triangles.push_back({idx, source, verdict.backFacing, verdict.snappedInterpolation});
    }

    void Emit(std::size_t t) {
        const auto& tri = world_.triangles[t];
        bool inside = true;
        for (std::uint32_t v : tri.v) inside &= Visit(v) != kNone;
        if (inside)
            EmitFast(t);
        else
            EmitClipped(t);
    }

    void EmitFast(std::size_t t) {
        const auto& tri = world_.triangles[t];
        const std::array<std::uint32_t, 3> idx = {frontIndex_[tri.v[0]], frontIndex_[tri.v[1]], frontIndex_[tri.v[2]]};
        Finish(idx, std::uint32_t(t), [&](std::size_t k, bool back) { return Projected(tri.v[k], back); });
    }

    void EmitClipped(std::size_t t) {
        const auto& tri = world_.triangles[t];
        Polygon poly = {clip_[tri.v[0]], clip_[tri.v[1]], clip_[tri.v[2]]};
        if (std::any_of(poly.begin(), poly.end(), [](const ClipVertex& v) { return NearDistance(v.clip) < 0; })) {
            poly = ClipAgainst(poly, NearDistance);
            ++stats_.clippedNear;
            if (poly.size() < 3) return;
        }
        auto outsideGuard = [&](const ClipVertex& v) {
            return std::abs(v.clip.x) > guard_ * v.clip.w || std::abs(v.clip.y) > guard_ * v.clip.w;
        };
        if (std::any_of(poly.begin(), poly.end(), outsideGuard)) {
            const double g = guard_;
            poly = ClipAgainst(poly, [g](const Vec4& c) { return g * c.w - c.x; });
            poly = ClipAgainst(poly, [g](const Vec4& c) { return g * c.w + c.x; });
            poly = ClipAgainst(poly, [g](const Vec4& c) { return g * c.w - c.y; });
            poly = ClipAgainst(poly, [g](const Vec4& c) { return g * c.w + c.y; });
            ++stats_.clippedGuard;
            if (poly.size() < 3) return;
        }
        // The polygon's own vertices, front-lit, and back-lit copies on demand.
        std::vector<std::uint32_t> front(poly.size()), back(poly.size(), kNone);
        for (std::size_t i = 0; i < poly.size(); ++i) front[i] = Append(Project(poly[i], false));
        for (std::size_t k = 1; k + 1 < poly.size(); ++k) {  // fan of the convex polygon
            const std::array<std::size_t, 3> corner = {0, k, k + 1};
            Finish({front[0], front[k], front[k + 1]}, std::uint32_t(t), [&](std::size_t c, bool) {
                const std::size_t i = corner[c];
                if (back[i] == kNone) back[i] = Append(Project(poly[i], true));
                return back[i];
            });
        }
    }

    bool rejectBeyondFar_;
    const CameraTransform& camera_;
    const WorldGeometry& world_;
    Cull cull_;
    VertexColours colours_;
    VertexStageStats& stats_;
    Projector projector_;
    double guard_;
    std::vector<ClipVertex>& clip_;
    std::vector<std::uint32_t>&frontIndex_, &backIndex_;
    ScreenGeometry& out_;
};

}  // namespace

std::int64_t SnapToSubpixel(double pixels) {
    return static_cast<std::int64_t>(std::nearbyint(pixels * double(kSubpixelScale)));
}

struct VertexStageRunner::State {
    VertexStage::Buffers buffers;
    VertexStageStats discarded;  // for a caller that passes no stats
    std::optional<VertexStage> parts;
};

VertexStageRunner::VertexStageRunner() : state_(std::make_unique<State>()) {}
VertexStageRunner::~VertexStageRunner() = default;
VertexStageRunner::VertexStageRunner(VertexStageRunner&&) noexcept = default;
VertexStageRunner& VertexStageRunner::operator=(VertexStageRunner&&) noexcept = default;

void VertexStageRunner::Run(const Job& job, ScreenGeometry& out, VertexStageStats* stats) {
    state_->parts.reset();
    VertexStage(job, stats ? *stats : state_->discarded, state_->buffers, out).Run(0, job.world.triangles.size());
}

void VertexStageRunner::Start(const Job& job, ScreenGeometry& out, VertexStageStats* stats) {
    state_->parts.emplace(job, stats ? *stats : state_->discarded, state_->buffers, out);
    state_->parts->Reset(0, 0);
}

void VertexStageRunner::Append(std::size_t begin, std::size_t end) {
    if (!state_->parts) throw std::logic_error("VertexStageRunner::Append before Start");
    state_->parts->Append(begin, std::min(end, state_->parts->Triangles()));
}

ScreenGeometry RunVertexStageIndexed(const CameraTransform& camera, const WorldGeometry& world, Cull cull,
                                     const VertexColours& colours, VertexStageStats* stats, bool rejectBeyondFar) {
    ScreenGeometry out;
    VertexStageRunner().Run({camera, world, cull, colours, rejectBeyondFar}, out, stats);
    return out;
}

std::vector<ScreenTriangle> RunVertexStage(const CameraTransform& camera, const WorldGeometry& world, Cull cull,
                                           const VertexColours& colours, VertexStageStats* stats) {
    const ScreenGeometry g = RunVertexStageIndexed(camera, world, cull, colours, stats);
    std::vector<ScreenTriangle> out;
    out.reserve(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) out.push_back(g.Get(i));
    return out;
}

}  // namespace slr
