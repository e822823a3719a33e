// SPDX-License-Identifier: MIT
// OFF and OBJ readers.
#include "harness/io/mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <tiny_obj_loader.h>

#include "core/geometry.h"
#include "harness/errors.h"

namespace slr {
namespace {

// Reads an OFF file line by line, skipping comments and blank lines.
class OffLexer {
public:
    OffLexer(std::istream& in, const std::string& name) : in_(in), name_(name) {}

    // The next non-empty line with comments removed, split into tokens; false at EOF.
    bool NextLine(std::vector<std::string>& tokens) {
        std::string line;
        while (std::getline(in_, line)) {
            ++lineNumber_;
            if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
            std::istringstream ss(line);
            tokens.clear();
            for (std::string t; ss >> t;) tokens.push_back(t);
            if (!tokens.empty()) return true;
        }
        return false;
    }
    [[noreturn]] void Fail(const std::string& reason) const {
        throw InputError(name_ + ":" + std::to_string(lineNumber_) + ": " + reason);
    }
    double Number(const std::string& token) const {
        char* end = nullptr;
        const double v = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0') Fail("'" + token + "' is not a number");
        if (!std::isfinite(v)) Fail("'" + token + "' is not finite");
        return v;
    }
    std::size_t Count(const std::string& token, const char* what) const {
        char* end = nullptr;
        const long long v = std::strtoll(token.c_str(), &end, 10);
        if (end == token.c_str() || *end != '\0' || v < 0)
            Fail(std::string(what) + " '" + token + "' is not a non-negative integer");
        if (std::size_t(v) > kMaxMeshElements)
            Fail(std::string(what) + " " + token + " exceeds the limit of " + std::to_string(kMaxMeshElements));
        return std::size_t(v);
    }

private:
    std::istream& in_;
    const std::string& name_;
    int lineNumber_ = 0;
};

}  // namespace

TriangleMesh ReadOff(std::istream& in, const std::string& name) {
    OffLexer lex(in, name);
    std::vector<std::string> tok;
    if (!lex.NextLine(tok)) lex.Fail("empty file, expected 'OFF'");
    std::string keyword = tok[0];
    const bool hasNormals = keyword.find('N') != std::string::npos;
    if (keyword != "OFF" && keyword != "COFF" && keyword != "NOFF" && keyword != "CNOFF")
        lex.Fail("expected 'OFF', 'COFF' or 'NOFF', found '" + keyword + "'");
    tok.erase(tok.begin());
    if (tok.empty() && !lex.NextLine(tok)) lex.Fail("missing the vertex and face counts");
    if (tok.size() < 2) lex.Fail("expected the counts 'vertices faces [edges]'");
    const std::size_t numVertices = lex.Count(tok[0], "vertex count");
    const std::size_t numFaces = lex.Count(tok[1], "face count");

    TriangleMesh mesh;
    // Reserve no more than a sane amount up front: a lying header must not allocate gigabytes.
    mesh.positions.reserve(std::min<std::size_t>(numVertices, 1 << 20));
    for (std::size_t i = 0; i < numVertices; ++i) {
        if (!lex.NextLine(tok))
            lex.Fail("file ends after " + std::to_string(i) + " of " + std::to_string(numVertices) + " vertices");
        if (tok.size() < (hasNormals ? 6u : 3u))
            lex.Fail(hasNormals ? "expected 6 numbers (position and normal)" : "expected 3 coordinates");
        mesh.positions.push_back({lex.Number(tok[0]), lex.Number(tok[1]), lex.Number(tok[2])});
        if (hasNormals) mesh.normals.push_back({lex.Number(tok[3]), lex.Number(tok[4]), lex.Number(tok[5])});
    }
    for (std::size_t f = 0; f < numFaces; ++f) {
        if (!lex.NextLine(tok))
            lex.Fail("file ends after " + std::to_string(f) + " of " + std::to_string(numFaces) + " faces");
        const std::size_t k = lex.Count(tok[0], "polygon size");
        if (k < 3) lex.Fail("a face needs at least 3 vertices, found " + tok[0]);
        if (tok.size() < k + 1) lex.Fail("face lists fewer than " + tok[0] + " vertex indices");
        std::vector<std::uint32_t> poly(k);
        for (std::size_t i = 0; i < k; ++i) {
            const std::size_t idx = lex.Count(tok[i + 1], "vertex index");
            if (idx >= numVertices)
                lex.Fail("vertex index " + tok[i + 1] + " out of range (" + std::to_string(numVertices) + " vertices)");
            poly[i] = std::uint32_t(idx);
        }
        AddFace(mesh, poly);  // polygons kept whole, with their fans
        if (mesh.indices.size() > kMaxMeshElements) lex.Fail("too many triangles");
    }
    if (mesh.indices.empty()) lex.Fail("the mesh has no faces");
    return mesh;
}

TriangleMesh ReadObj(std::istream& in, const std::string& name) {
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    // No material reader: .mtl files carry nothing the textbook model uses.
    const bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, nullptr,
                                     /*triangulate=*/false);  // polygons kept whole
    if (!ok) {
        std::string reason = err.empty() ? "cannot parse" : err;
        std::replace(reason.begin(), reason.end(), '\n', ' ');
        throw InputError(name + ": " + reason);
    }
    const std::size_t numPositions = attrib.vertices.size() / 3;
    const std::size_t numNormals = attrib.normals.size() / 3;
    bool allHaveNormals = numNormals > 0;
    std::size_t numCorners = 0;
    for (const auto& shape : shapes) {
        for (const auto& idx : shape.mesh.indices) {
            if (idx.vertex_index < 0 || std::size_t(idx.vertex_index) >= numPositions)
                throw InputError(name + ": vertex index " + std::to_string(idx.vertex_index + 1) + " out of range (" +
                                 std::to_string(numPositions) + " vertices)");
            if (idx.normal_index < 0 || std::size_t(idx.normal_index) >= numNormals) allHaveNormals = false;
            ++numCorners;
        }
    }
    if (numCorners == 0) throw InputError(name + ": the mesh has no faces");
    if (numCorners / 3 > kMaxMeshElements) throw InputError(name + ": too many triangles");
    for (const auto& shape : shapes)
        for (unsigned n : shape.mesh.num_face_vertices)
            if (n < 3 || n > unsigned(kMaxPolygonVertices))
                throw InputError(name + ": a face has " + std::to_string(n) + " vertices (3 to " +
                                 std::to_string(kMaxPolygonVertices) + ")");

    auto position = [&](int i) {
        return Vec3(attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]);
    };
    TriangleMesh mesh;
    std::map<std::pair<int, int>, std::uint32_t> corner;  // (position, normal) -> vertex
    for (const auto& shape : shapes) {
        const auto& indices = shape.mesh.indices;
        std::size_t f = 0;
        for (unsigned faceSize : shape.mesh.num_face_vertices) {
            std::vector<std::uint32_t> face(faceSize);
            for (std::size_t k = 0; k < faceSize; ++k) {
                const auto& idx = indices[f + k];
                if (!allHaveNormals) {
                    face[k] = std::uint32_t(idx.vertex_index);
                    continue;
                }
                auto [it, inserted] = corner.emplace(std::make_pair(idx.vertex_index, idx.normal_index),
                                                     std::uint32_t(mesh.positions.size()));
                if (inserted) {
                    mesh.positions.push_back(position(idx.vertex_index));
                    const int n = idx.normal_index;
                    mesh.normals.push_back(
                        {attrib.normals[3 * n], attrib.normals[3 * n + 1], attrib.normals[3 * n + 2]});
                }
                face[k] = it->second;
            }
            f += faceSize;
            AddFace(mesh, face);
        }
    }
    if (!allHaveNormals)
        for (std::size_t i = 0; i < numPositions; ++i) mesh.positions.push_back(position(int(i)));
    for (const auto& p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw InputError(name + ": a vertex coordinate is not finite");
    for (const auto& n : mesh.normals)
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z))
            throw InputError(name + ": a normal is not finite");
    return mesh;
}

TriangleMesh ReadMeshFile(const std::string& path) {
    std::string ext = path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.'));
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext != ".off" && ext != ".obj") throw InputError(path + ": unknown mesh format (expected .off or .obj)");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open the file");
    return ext == ".off" ? ReadOff(in, path) : ReadObj(in, path);
}

}  // namespace slr
