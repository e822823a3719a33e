// SPDX-License-Identifier: MIT
#include "harness/io/scene_fields.h"

#include <cmath>
#include <set>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "core/geometry.h"
#include "harness/errors.h"
#include "harness/io/mesh_io.h"
#include "harness/io/scene_io.h"

namespace slr::scene_fields {

[[noreturn]] void Fail(const std::string& path, const std::string& reason) { throw InputError(path + ": " + reason); }

std::string Key(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string At(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

void ExpectObject(const json& v, const std::string& path) {
    if (!v.is_object()) Fail(path, std::string("expected an object, found ") + v.type_name());
}
void ExpectArray(const json& v, const std::string& path) {
    if (!v.is_array()) Fail(path, std::string("expected an array, found ") + v.type_name());
}

// Unknown keys are errors: a misspelt key must not silently fall back to a default.
void CheckKeys(const json& obj, const std::string& path, std::initializer_list<const char*> allowed) {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
        const bool known = std::any_of(allowed.begin(), allowed.end(), [&](const char* k) { return it.key() == k; });
        if (!known) Fail(Key(path, it.key()), "unknown key");
    }
}

const json* Find(const json& obj, const char* key) {
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
}
const json& Require(const json& obj, const char* key, const std::string& path) {
    const json* v = Find(obj, key);
    if (!v) Fail(Key(path, key), "required key is missing");
    return *v;
}

double Number(const json& v, const std::string& path) {
    if (!v.is_number()) Fail(path, std::string("expected a number, found ") + v.type_name());
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(path, "must be finite");
    return d;
}
double Positive(const json& v, const std::string& path) {
    const double d = Number(v, path);
    if (!(d > 0)) Fail(path, "must be > 0");
    return d;
}
int Integer(const json& v, const std::string& path, long long lo, long long hi) {
    const double d = Number(v, path);
    if (d != std::floor(d)) Fail(path, "must be an integer");
    if (d < double(lo) || d > double(hi)) Fail(path, "must be in " + std::to_string(lo) + ".." + std::to_string(hi));
    return int(d);
}
bool Boolean(const json& v, const std::string& path) {
    if (!v.is_boolean()) Fail(path, std::string("expected true or false, found ") + v.type_name());
    return v.get<bool>();
}
std::string String(const json& v, const std::string& path) {
    if (!v.is_string()) Fail(path, std::string("expected a string, found ") + v.type_name());
    return v.get<std::string>();
}
Vec3 Vector(const json& v, const std::string& path) {
    ExpectArray(v, path);
    if (v.size() != 3) Fail(path, "expected 3 numbers, found " + std::to_string(v.size()));
    Vec3 r;
    for (int k = 0; k < 3; ++k) r[k] = Number(v[k], At(path, k));
    return r;
}
Vec3 Point(const json& v, const std::string& path) {
    const Vec3 p = Vector(v, path);
    for (int k = 0; k < 3; ++k)
        if (std::abs(p[k]) > kMaxCoordinate) Fail(At(path, k), "magnitude exceeds the limit of 1e9 world units");
    return p;
}
Vec3 NonZero(const json& v, const std::string& path) {
    const Vec3 d = Point(v, path);
    if (!(glm::length(d) > 1e-12)) Fail(path, "must be a non-zero vector");
    return d;
}
Vec3 Colour(const json& v, const std::string& path) {
    const Vec3 c = Vector(v, path);
    for (int k = 0; k < 3; ++k)
        if (c[k] < 0) Fail(At(path, k), "must be >= 0");
    return c;
}
Vec3 ColourOrScalar(const json& v, const std::string& path) {
    if (v.is_number()) {
        const double s = Number(v, path);
        if (s < 0) Fail(path, "must be >= 0");
        return Vec3(s);
    }
    return Colour(v, path);
}

// Rejects duplicate keys while parsing: nlohmann would silently keep the last one.
// Where a SAX parse stops (bytes read): what nlohmann-json's DOM parser knows but does not say
// for a number out of range (its parse errors carry their place; that one does not).
struct StopPlace : json::json_sax_t {
    std::size_t offset = 0;
    bool null() override { return true; }
    bool boolean(bool) override { return true; }
    bool number_integer(number_integer_t) override { return true; }
    bool number_unsigned(number_unsigned_t) override { return true; }
    bool number_float(number_float_t, const string_t&) override { return true; }
    bool string(string_t&) override { return true; }
    bool binary(binary_t&) override { return true; }
    bool start_object(std::size_t) override { return true; }
    bool key(string_t&) override { return true; }
    bool end_object() override { return true; }
    bool start_array(std::size_t) override { return true; }
    bool end_array() override { return true; }
    bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception&) override {
        offset = position;
        return false;
    }
};

json ParseJsonStrict(const std::string& text, const std::string& name) {
    std::vector<std::set<std::string>> keys;
    std::vector<std::string> where;
    std::string duplicate;
    auto callback = [&](int, json::parse_event_t event, json& parsed) {
        if (event == json::parse_event_t::object_start)
            keys.emplace_back();
        else if (event == json::parse_event_t::object_end && !keys.empty())
            keys.pop_back();
        else if (event == json::parse_event_t::key && !keys.empty() && duplicate.empty()) {
            const std::string k = parsed.get<std::string>();
            if (!keys.back().insert(k).second) duplicate = k;
        }
        return true;
    };
    try {
        json doc = json::parse(text, callback, /*allow_exceptions=*/true, /*ignore_comments=*/false);
        if (!duplicate.empty()) throw InputError(name + ": duplicate key '" + duplicate + "'");
        return doc;
    } catch (const json::exception& e) {  // parse_error, or out_of_range on number overflow
        std::string msg = e.what();
        if (const auto p = msg.find("] "); p != std::string::npos) msg = msg.substr(p + 2);
        if (e.id == 406) {  // placed as parse errors are: line, and characters read on it
            StopPlace stop;
            json::sax_parse(text, &stop);
            const std::size_t end = std::min(stop.offset, text.size());
            const auto first = text.begin(), at = text.begin() + std::ptrdiff_t(end);
            const std::size_t line = 1 + std::size_t(std::count(first, at, '\n'));
            const std::size_t lineStart = text.rfind('\n', end == 0 ? 0 : end - 1);
            const std::size_t column = lineStart == std::string::npos ? end : end - lineStart - 1;
            msg = "parse error at line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + msg;
        }
        throw InputError(name + ": " + msg);
    }
}

Mat4 ParseTransform(const json& v, const std::string& path) {
    ExpectObject(v, path);
    if (const json* m = Find(v, "matrix")) {
        CheckKeys(v, path, {"matrix"});
        const std::string mp = Key(path, "matrix");
        ExpectArray(*m, mp);
        if (m->size() != 4) Fail(mp, "expected 4 rows");
        Mat4 r(1.0);
        for (int row = 0; row < 4; ++row) {
            const json& rv = (*m)[row];
            ExpectArray(rv, At(mp, row));
            if (rv.size() != 4) Fail(At(mp, row), "expected 4 numbers");
            for (int col = 0; col < 4; ++col) r[col][row] = Number(rv[col], At(At(mp, row), col));
        }
        if (r[0][3] != 0 || r[1][3] != 0 || r[2][3] != 0 || r[3][3] != 1)
            Fail(mp, "the last row must be [0, 0, 0, 1] (affine transforms only)");
        if (!(std::abs(glm::determinant(glm::dmat3(r))) > 1e-12)) Fail(mp, "is singular");
        return r;
    }
    CheckKeys(v, path, {"scale", "rotate", "translate"});
    Mat4 s(1.0), rot(1.0), t(1.0);
    if (const json* sv = Find(v, "scale")) {
        const Vec3 scale = sv->is_number() ? Vec3(Number(*sv, Key(path, "scale"))) : Vector(*sv, Key(path, "scale"));
        for (int k = 0; k < 3; ++k)
            if (!(std::abs(scale[k]) > 1e-9) || std::abs(scale[k]) > kMaxCoordinate)
                Fail(Key(path, "scale"), "components must be non-zero and below 1e9 in magnitude");
        s = glm::scale(Mat4(1.0), scale);
    }
    if (const json* rv = Find(v, "rotate")) {
        const std::string rp = Key(path, "rotate");
        ExpectObject(*rv, rp);
        CheckKeys(*rv, rp, {"axis", "deg"});
        const Vec3 axis = NonZero(Require(*rv, "axis", rp), Key(rp, "axis"));
        const double deg = Number(Require(*rv, "deg", rp), Key(rp, "deg"));
        rot = glm::rotate(Mat4(1.0), glm::radians(deg), glm::normalize(axis));
    }
    if (const json* tv = Find(v, "translate")) t = glm::translate(Mat4(1.0), Point(*tv, Key(path, "translate")));
    return t * rot * s;  // scale, then rotate, then translate
}

TriangleMesh ParseInlineTriangles(const json& v, const std::string& path) {
    ExpectObject(v, path);
    CheckKeys(v, path, {"positions", "normals", "indices", "polygons"});
    TriangleMesh mesh;
    const json& pos = Require(v, "positions", path);
    const std::string pp = Key(path, "positions");
    ExpectArray(pos, pp);
    if (pos.empty()) Fail(pp, "must not be empty");
    if (pos.size() > kMaxMeshElements) Fail(pp, "too many vertices");
    for (std::size_t i = 0; i < pos.size(); ++i) mesh.positions.push_back(Point(pos[i], At(pp, i)));
    if (const json* nv = Find(v, "normals")) {
        const std::string np = Key(path, "normals");
        ExpectArray(*nv, np);
        if (nv->size() != pos.size()) Fail(np, "expected one normal per position (" + std::to_string(pos.size()) + ")");
        for (std::size_t i = 0; i < nv->size(); ++i) mesh.normals.push_back(NonZero((*nv)[i], At(np, i)));
    }
    const long long last = static_cast<long long>(pos.size()) - 1;
    const json* polys = Find(v, "polygons");
    const json* idxp = Find(v, "indices");
    if (!polys && !idxp) Fail(path, "needs indices (triangles) or polygons, or both");
    if (idxp) {
        const json& idx = *idxp;
        const std::string ip = Key(path, "indices");
        ExpectArray(idx, ip);
        if (idx.empty() && !polys) Fail(ip, "must not be empty");
        if (idx.size() > kMaxMeshElements) Fail(ip, "too many triangles");
        for (std::size_t i = 0; i < idx.size(); ++i) {
            const std::string tp = At(ip, i);
            ExpectArray(idx[i], tp);
            if (idx[i].size() != 3) Fail(tp, "expected 3 vertex indices");
            std::array<std::uint32_t, 3> t{};
            for (int k = 0; k < 3; ++k) t[k] = std::uint32_t(Integer(idx[i][k], At(tp, k), 0, last));
            mesh.indices.push_back(t);
        }
    }
    if (polys) {  // faces of 3 or more vertices, after the triangles
        const std::string pp2 = Key(path, "polygons");
        ExpectArray(*polys, pp2);
        if (polys->empty() && mesh.indices.empty()) Fail(pp2, "must not be empty");
        if (polys->size() > kMaxMeshElements) Fail(pp2, "too many polygons");
        for (std::size_t i = 0; i < polys->size(); ++i) {
            const std::string fp = At(pp2, i);
            ExpectArray((*polys)[i], fp);
            const std::size_t n = (*polys)[i].size();
            if (n < 3 || n > std::size_t(kMaxPolygonVertices))
                Fail(fp, "expected 3 to " + std::to_string(kMaxPolygonVertices) + " vertex indices");
            std::vector<std::uint32_t> face(n);
            for (std::size_t k = 0; k < n; ++k) face[k] = std::uint32_t(Integer((*polys)[i][k], At(fp, k), 0, last));
            AddFace(mesh, face);
            if (mesh.indices.size() > kMaxMeshElements) Fail(fp, "too many triangles");
        }
    }
    return mesh;
}

// All vertices within 1e-9 (relative) of the plane of the first non-degenerate triangle.
bool IsPlanar(const TriangleMesh& mesh) {
    for (const auto& t : mesh.indices) {
        const Vec3 n = FaceNormal(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]);
        if (n == Vec3(0)) continue;
        double size = 0;
        for (const auto& p : mesh.positions) size = std::max(size, glm::length(p - mesh.positions[t[0]]));
        for (const auto& p : mesh.positions)
            if (std::abs(glm::dot(p - mesh.positions[t[0]], n)) > 1e-9 * size) return false;
        return true;
    }
    return false;
}

}  // namespace slr::scene_fields
