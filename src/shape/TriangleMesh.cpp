/// @file shape/TriangleMesh.cpp
#include <vdbpack/shape/TriangleMesh.h>

#include <vdbpack/Error.h>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>
#include <unordered_map>

namespace vdbpack {

namespace {

std::string quoted(const std::string& name) { return "mesh '" + name + "'"; }

/// Append the triangles of @a mesh, transformed by @a xf and then scaled by @a scale.
void collectMesh(const aiMesh& mesh, const Eigen::Matrix4d& xf, double scale, TriangleMesh& out)
{
    const uint32_t base = uint32_t(out.points.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        const aiVector3D& p = mesh.mVertices[v];
        const Eigen::Vector4d q = xf * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
        out.points.push_back(scale * q.head<3>() / q.w());
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;  // points and lines left by the importer
        out.triangles.push_back(
            {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
}

/// Append the meshes referenced by @a node and its children with the accumulated node
/// transforms applied (scene coordinates).
void collectNode(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& parent,
                 double scale, TriangleMesh& out, std::vector<bool>& used)
{
    const aiMatrix4x4& m = node.mTransformation;
    Eigen::Matrix4d local;
    local << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1,
        m.d2, m.d3, m.d4;
    const Eigen::Matrix4d xf = parent * local;
    for (unsigned mi = 0; mi < node.mNumMeshes; ++mi) {
        const unsigned index = node.mMeshes[mi];
        if (index >= scene.mNumMeshes) continue;
        used[index] = true;
        collectMesh(*scene.mMeshes[index], xf, scale, out);
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c)
        collectNode(scene, *node.mChildren[c], xf, scale, out, used);
}

/// Prism along z over a counter-clockwise outline that is star-shaped about the origin;
/// the caps are fans around a centre vertex.
TriangleMesh makePrism(const std::vector<Eigen::Vector2d>& outline, double height)
{
    const uint32_t n = uint32_t(outline.size());
    TriangleMesh mesh;
    mesh.points.reserve(2 * n + 2);
    for (const auto& q : outline) mesh.points.emplace_back(q.x(), q.y(), -0.5 * height);
    for (const auto& q : outline) mesh.points.emplace_back(q.x(), q.y(), 0.5 * height);
    const uint32_t bottom = 2 * n, top = 2 * n + 1;
    mesh.points.emplace_back(0.0, 0.0, -0.5 * height);
    mesh.points.emplace_back(0.0, 0.0, 0.5 * height);
    mesh.triangles.reserve(4 * n);
    for (uint32_t k = 0; k < n; ++k) {
        const uint32_t k1 = (k + 1) % n;
        // Side quad as two triangles, then one triangle of each cap.
        mesh.triangles.push_back({k, k1, n + k1});
        mesh.triangles.push_back({k, n + k1, n + k});
        mesh.triangles.push_back({top, n + k, n + k1});
        mesh.triangles.push_back({bottom, k1, k});
    }
    return mesh;
}

void writeFloat(std::ostream& os, float f)
{
    char b[4];
    std::memcpy(b, &f, 4);  // STL is little endian, as is every platform we build on
    os.write(b, 4);
}

/// Assimp 5.2's PLY reader loops for ever on a header without its end_header line (it
/// reads on past the end of the file; found by tests/fuzz/fuzz_mesh). It takes a file
/// whose extension is .ply, or one of an extension assimp has no reader for that names
/// "ply" in its first 200 bytes. Such a file must have the line end_header, with no NUL
/// byte before it, within its first MAX_PLY_HEADER bytes.
/// @throws MeshError naming the file when it has not
void refuseUnterminatedPlyHeader(const std::string& path, const Assimp::Importer& importer)
{
    constexpr size_t MAX_PLY_HEADER = 1 << 20;
    std::error_code ec;
    const uintmax_t size = std::filesystem::file_size(path, ec);
    std::ifstream in(path, std::ios::binary);
    std::string head(ec ? MAX_PLY_HEADER : size_t(std::min<uintmax_t>(size, MAX_PLY_HEADER)), '\0');
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(size_t(in.gcount()));

    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    bool plyReader = ext == ".ply";
    if (!plyReader && !importer.IsExtensionSupported(ext)) {
        std::string start = head.substr(0, 200);
        std::transform(start.begin(), start.end(), start.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        plyReader = start.find("ply") != std::string::npos;
    }
    if (!plyReader) return;

    // Header lines up to end_header (a line of that word, then spaces or \r). Assimp
    // also crashes on a header line it does not know, or an element count beyond what
    // the file can hold (found by fuzz_mesh), so every line must be a PLY keyword's and
    // every count at most the file's size (an element takes at least a byte).
    size_t pos = 0;
    int lineNo = 0;
    auto refuse = [&](const std::string& why) {
        throw MeshError("mesh file '" + path + "' cannot be read: line " + std::to_string(lineNo) +
                        " of its PLY header " + why);
    };
    while (pos < head.size()) {
        const size_t end = head.find('\n', pos);
        if (end == std::string::npos) break;
        std::string line = head.substr(pos, end - pos);
        if (line.find('\0') != std::string::npos) break;
        ++lineNo;
        line.erase(line.find_last_not_of(" \t\r") + 1);
        if (line == "end_header") return;
        std::istringstream words(line);
        std::string word;
        words >> word;
        if (lineNo == 1) {
            if (word != "ply") refuse("is '" + line.substr(0, 40) + "', not 'ply'");
        } else if (word == "element") {
            std::string name, count;
            words >> name >> count;
            const bool digits = !count.empty() && count.size() <= 19 &&
                                std::all_of(count.begin(), count.end(), [](unsigned char c) { return std::isdigit(c); });
            if (!digits || std::stoull(count) > uintmax_t(ec ? MAX_PLY_HEADER : size))
                refuse("gives element '" + name.substr(0, 40) + "' the count '" + count.substr(0, 40) +
                       "', more than the file can hold");
        } else if (word != "format" && word != "comment" && word != "obj_info" && word != "property" &&
                   !word.empty()) {
            refuse("starts with '" + word.substr(0, 40) + "', not a PLY header keyword (format, comment, "
                   "obj_info, element, property, end_header)");
        }
        pos = end + 1;
    }
    throw MeshError("mesh file '" + path + "' cannot be read: a PLY file needs a header that ends with the line " +
                    "end_header within its first " + std::to_string(MAX_PLY_HEADER >> 20) +
                    " MB, and this one has none (or a NUL byte before it)");
}

} // namespace

Bounds TriangleMesh::bounds() const
{
    Bounds b;
    if (points.empty()) return b;
    b.min = b.max = points.front();
    for (const Vec3d& p : points) {
        b.min = b.min.cwiseMin(p);
        b.max = b.max.cwiseMax(p);
    }
    return b;
}

namespace {

/// The holes of a welded mesh: loops of the edges that belong to one triangle only, each
/// in the direction a patch must run (against its neighbour's edge). Edges that do not
/// chain into a loop are left out (validateMesh() reports the surface).
struct Hole {
    std::vector<uint32_t> loop;
    double size = 0;               ///< largest distance between two of its vertices (mm)
    Vec3d centre = Vec3d::Zero();  ///< mean of its vertices (mm)
};

std::vector<Hole> findHoles(const TriangleMesh& mesh)
{
    // Directed edges a -> b of the triangles; a boundary edge has no b -> a and its
    // undirected edge only one triangle.
    std::map<std::pair<uint32_t, uint32_t>, int> directed;
    for (const auto& t : mesh.triangles)
        for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
    std::multimap<uint32_t, uint32_t> next;  // the patch's edges b -> a
    for (const auto& [edge, count] : directed)
        if (count == 1 && !directed.count({edge.second, edge.first})) next.emplace(edge.second, edge.first);
    std::vector<Hole> holes;
    while (!next.empty()) {
        Hole h;
        auto it = next.begin();
        const uint32_t start = it->first;
        uint32_t at = start;
        bool closed = false;
        for (size_t guard = 0; guard <= mesh.points.size(); ++guard) {
            it = next.find(at);
            if (it == next.end()) break;
            h.loop.push_back(at);
            at = it->second;
            next.erase(it);
            if (at == start) {
                closed = true;
                break;
            }
        }
        if (!closed || h.loop.size() < 3) continue;
        for (uint32_t v : h.loop) h.centre += mesh.points[v];
        h.centre /= double(h.loop.size());
        for (size_t a = 0; a < h.loop.size(); ++a)
            for (size_t b = a + 1; b < h.loop.size(); ++b)
                h.size = std::max(h.size, (mesh.points[h.loop[a]] - mesh.points[h.loop[b]]).norm());
        holes.push_back(std::move(h));
    }
    return holes;
}

/// @return the largest of @a holes (not empty)
const Hole& largestHole(const std::vector<Hole>& holes)
{
    return *std::max_element(holes.begin(), holes.end(), [](const Hole& a, const Hole& b) { return a.size < b.size; });
}

std::string describeHole(const Hole& h)
{
    std::ostringstream os;
    os << h.size << " mm across (" << h.loop.size() << " edges) at (" << h.centre.x() << ", " << h.centre.y() << ", "
       << h.centre.z() << ") mm";
    return os.str();
}

} // namespace

void closeHoles(TriangleMesh& mesh, double maxSize, const std::string& name)
{
    std::vector<Hole> holes = findHoles(mesh);
    if (holes.empty()) return;
    const Hole& largest = largestHole(holes);
    if (!(largest.size <= maxSize)) {
        std::ostringstream msg;
        msg << quoted(name) << " has " << holes.size() << (holes.size() == 1 ? " hole" : " holes")
            << " and the largest, " << describeHole(largest) << ", is larger than close_holes = " << maxSize
            << " mm; repair the mesh, or raise close_holes to " << largest.size << " mm if a patch there is acceptable";
        throw MeshError(msg.str());
    }
    for (const Hole& h : holes) {
        const size_t n = h.loop.size();
        auto area = [&](uint32_t a, uint32_t b, uint32_t c) {
            return 0.5 * (mesh.points[b] - mesh.points[a]).cross(mesh.points[c] - mesh.points[a]).norm();
        };
        if (n == 3) {
            mesh.triangles.push_back({h.loop[0], h.loop[1], h.loop[2]});
            mesh.holePatchArea += area(h.loop[0], h.loop[1], h.loop[2]);
        } else {
            const uint32_t c = uint32_t(mesh.points.size());
            mesh.points.push_back(h.centre);
            for (size_t k = 0; k < n; ++k) {
                mesh.triangles.push_back({h.loop[k], h.loop[(k + 1) % n], c});
                mesh.holePatchArea += area(h.loop[k], h.loop[(k + 1) % n], c);
            }
        }
        ++mesh.holesClosed;
    }
}

TriangleMesh loadMesh(const std::string& path, double unitScale, double closeHolesMm)
{
    namespace fs = std::filesystem;
    if (!(unitScale > 0.0) || !std::isfinite(unitScale)) {
        std::ostringstream msg;
        msg << quoted(path) << ": the unit scale must be a positive number, got " << unitScale;
        throw MeshError(msg.str());
    }

    // Missing or unreadable files, before assimp turns them into a vaguer message.
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (!fs::exists(status))
        throw MeshError("mesh file '" + path + "' does not exist");
    if (fs::is_directory(status))
        throw MeshError("mesh file '" + path + "' is a directory, not a mesh file");
    if (!std::ifstream(path, std::ios::binary))
        throw MeshError("mesh file '" + path + "' cannot be opened for reading");

    // Import, validated first: without aiProcess_ValidateDataStructure a face index beyond
    // the vertices (a corrupt binary PLY, found by tests/fuzz/fuzz_mesh) crashes assimp's
    // triangulation, and would reach collectMesh() as it is.
    Assimp::Importer importer;
    refuseUnterminatedPlyHeader(path, importer);
    const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
    if (!scene) {
        throw MeshError("mesh file '" + path + "' cannot be read: " +
                        std::string(importer.GetErrorString()));
    }
    // Assimp's triangulation trusts each mesh's primitive types and aborts the process
    // (an assertion) when they name polygons the mesh does not have, as its PLY reader
    // can leave them with a face of no vertices (found by tests/fuzz/fuzz_mesh): refuse
    // such a face, and set the types from the faces. The scene is the importer's own,
    // ours to change before its post-processing.
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        aiMesh& mesh = *const_cast<aiMesh*>(scene->mMeshes[m]);
        unsigned types = 0;
        for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
            const unsigned n = mesh.mFaces[f].mNumIndices;
            if (n == 0)
                throw MeshError("mesh file '" + path + "' cannot be read: face " + std::to_string(f + 1) +
                                " of mesh " + std::to_string(m + 1) + " has no vertices");
            types |= n == 1 ? aiPrimitiveType_POINT : n == 2 ? aiPrimitiveType_LINE
                   : n == 3 ? aiPrimitiveType_TRIANGLE : aiPrimitiveType_POLYGON;
        }
        mesh.mPrimitiveTypes = types;
    }
    // Then triangulate; assimp's own vertex joining compares normals too, so weld again below.
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    if (!scene) {
        throw MeshError("mesh file '" + path + "' cannot be read: " +
                        std::string(importer.GetErrorString()));
    }

    // Merge all meshes with their node transforms applied.
    TriangleMesh mesh;
    std::vector<bool> used(scene->mNumMeshes, false);
    if (scene->mRootNode) {
        collectNode(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), unitScale, mesh,
                    used);
    }
    if (std::none_of(used.begin(), used.end(), [](bool u) { return u; })) {
        // No node hierarchy: take the meshes as they are.
        for (unsigned i = 0; i < scene->mNumMeshes; ++i)
            collectMesh(*scene->mMeshes[i], Eigen::Matrix4d::Identity(), unitScale, mesh);
    }
    for (const Vec3d& p : mesh.points) {
        if (!p.allFinite())
            throw MeshError(quoted(path) + " has vertices with non-finite coordinates");
    }

    weldVertices(mesh, WELD_TOLERANCE);
    if (closeHolesMm > 0.0) closeHoles(mesh, closeHolesMm, path);
    validateMesh(mesh, path);
    return mesh;
}

size_t weldVertices(TriangleMesh& mesh, double relativeTolerance)
{
    // Merge by exact position: sort the referenced points lexicographically, then
    // number the distinct positions.
    std::vector<bool> referenced(mesh.points.size(), false);
    for (const auto& t : mesh.triangles)
        for (uint32_t v : t)
            if (v < referenced.size()) referenced[v] = true;
    std::vector<uint32_t> order;
    order.reserve(mesh.points.size());
    for (size_t i = 0; i < mesh.points.size(); ++i)
        if (referenced[i]) order.push_back(uint32_t(i));
    // +0.0 turns -0.0 into 0.0 so that both weld.
    auto key = [&](uint32_t i) {
        const Vec3d& p = mesh.points[i];
        return std::make_tuple(p.x() + 0.0, p.y() + 0.0, p.z() + 0.0);
    };
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return key(a) < key(b); });
    std::vector<uint32_t> remap(mesh.points.size(), 0);
    std::vector<Vec3d> points;
    points.reserve(order.size());
    for (size_t n = 0; n < order.size(); ++n) {
        if (n == 0 || key(order[n]) != key(order[n - 1])) points.push_back(mesh.points[order[n]]);
        remap[order[n]] = uint32_t(points.size() - 1);
    }

    // Within the tolerance: each distinct position (in the sorted order) joins the first
    // kept one within reach, found through a hash of cells one tolerance wide.
    size_t near = 0;
    if (relativeTolerance > 0.0 && points.size() > 1) {
        Bounds box{points.front(), points.front()};
        for (const Vec3d& p : points) {
            box.min = box.min.cwiseMin(p);
            box.max = box.max.cwiseMax(p);
        }
        const double tol = relativeTolerance * (box.max - box.min).norm();
        if (tol > 0.0 && std::isfinite(tol)) {
            struct CellHash {
                size_t operator()(const std::array<int64_t, 3>& c) const
                {
                    return size_t(c[0] * 73856093LL) ^ size_t(c[1] * 19349663LL) ^ size_t(c[2] * 83492791LL);
                }
            };
            std::unordered_map<std::array<int64_t, 3>, std::vector<uint32_t>, CellHash> cells;
            auto cellOf = [&](const Vec3d& p) {
                const Vec3d q = (p - box.min) / tol;
                return std::array<int64_t, 3>{int64_t(std::floor(q.x())), int64_t(std::floor(q.y())),
                                              int64_t(std::floor(q.z()))};
            };
            std::vector<uint32_t> joined(points.size());
            std::vector<Vec3d> kept;
            kept.reserve(points.size());
            for (size_t n = 0; n < points.size(); ++n) {
                const std::array<int64_t, 3> c = cellOf(points[n]);
                int64_t found = -1;
                for (int dx = -1; dx <= 1 && found < 0; ++dx)
                    for (int dy = -1; dy <= 1 && found < 0; ++dy)
                        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
                            const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
                            if (it == cells.end()) continue;
                            for (uint32_t k : it->second)
                                if ((kept[k] - points[n]).norm() <= tol) {
                                    found = k;
                                    break;
                                }
                        }
                if (found >= 0) {
                    joined[n] = uint32_t(found);
                    ++near;
                } else {
                    joined[n] = uint32_t(kept.size());
                    cells[c].push_back(uint32_t(kept.size()));
                    kept.push_back(points[n]);
                }
            }
            if (near > 0) {
                for (uint32_t i : order) remap[i] = joined[remap[i]];
                points = std::move(kept);
            }
        }
    }

    // Drop triangles that use a vertex twice (or refer to no vertex).
    std::vector<std::array<uint32_t, 3>> triangles;
    triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
        if (t[0] >= remap.size() || t[1] >= remap.size() || t[2] >= remap.size()) continue;
        const std::array<uint32_t, 3> w{remap[t[0]], remap[t[1]], remap[t[2]]};
        if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
        triangles.push_back(w);
    }
    mesh.points = std::move(points);
    mesh.triangles = std::move(triangles);
    mesh.weldedNear += near;
    return near;
}

void validateMesh(TriangleMesh& mesh, const std::string& name)
{
    if (mesh.triangles.empty())
        throw MeshError(quoted(name) + " is empty: it contains no triangles");

    // Every undirected edge must belong to exactly two triangles that traverse it in
    // opposite directions.
    struct Edge {
        uint64_t key;
        bool forward;
        bool operator<(const Edge& o) const { return key < o.key; }
    };
    std::vector<Edge> edges;
    edges.reserve(3 * mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
        for (int e = 0; e < 3; ++e) {
            const uint32_t a = t[e], b = t[(e + 1) % 3];
            const uint64_t lo = std::min(a, b), hi = std::max(a, b);
            edges.push_back({(lo << 32) | hi, a < b});
        }
    }
    std::sort(edges.begin(), edges.end());
    size_t open = 0, nonManifold = 0, flipped = 0;
    for (size_t i = 0; i < edges.size();) {
        size_t j = i, forward = 0;
        for (; j < edges.size() && edges[j].key == edges[i].key; ++j) forward += edges[j].forward;
        const size_t count = j - i;
        if (count == 1) ++open;
        else if (count > 2) ++nonManifold;
        else if (forward != 1) ++flipped;
        i = j;
    }
    if (open > 0) {
        std::ostringstream msg;
        msg << quoted(name) << " is not closed: " << open
            << (open == 1 ? " edge belongs" : " edges belong")
            << " to only one triangle; vdbpack needs a closed (watertight) surface";
        const std::vector<Hole> holes = findHoles(mesh);
        if (!holes.empty()) {
            msg << " (" << holes.size() << (holes.size() == 1 ? " hole" : " holes") << ", the largest "
                << describeHole(largestHole(holes)) << "; a mesh pellet's close_holes key, or voxelize's --close-holes, in mm, closes "
                   "holes up to that size)";
        }
        throw MeshError(msg.str());
    }
    if (nonManifold > 0) {
        std::ostringstream msg;
        msg << quoted(name) << " is not manifold: " << nonManifold
            << (nonManifold == 1 ? " edge is" : " edges are")
            << " shared by more than two triangles; vdbpack needs a closed surface in which "
               "every edge joins exactly two triangles";
        throw MeshError(msg.str());
    }
    if (flipped > 0) {
        std::ostringstream msg;
        msg << quoted(name) << " is not consistently oriented: at " << flipped
            << (flipped == 1 ? " edge" : " edges")
            << " the two triangles run the same way (some triangles are flipped); vdbpack "
               "needs all triangles ordered the same way round";
        throw MeshError(msg.str());
    }

    // Volume: refuse flat or collapsed surfaces, turn inside-out meshes around.
    const MeshProperties props = meshProperties(mesh);
    const Bounds box = mesh.bounds();
    const Vec3d size = box.max - box.min;
    const double diag = size.norm();
    if (!(std::abs(props.volume) > 1e-9 * diag * diag * diag)) {
        std::ostringstream msg;
        msg << quoted(name) << " has (near) zero volume: " << props.volume
            << " mm^3 inside a bounding box of " << size.x() << " x " << size.y() << " x "
            << size.z() << " mm; vdbpack needs a surface that encloses a solid";
        throw MeshError(msg.str());
    }
    if (props.volume < 0)
        for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

MeshProperties meshProperties(const TriangleMesh& mesh)
{
    MeshProperties props;
    if (mesh.triangles.empty()) return props;
    // Tetrahedra from a reference point near the mesh keep the sums well conditioned.
    const Bounds box = mesh.bounds();
    const Vec3d ref = 0.5 * (box.min + box.max);
    double volume = 0, area = 0;
    Vec3d first = Vec3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    for (const auto& t : mesh.triangles) {
        const Vec3d a = mesh.points[t[0]] - ref, b = mesh.points[t[1]] - ref,
                    c = mesh.points[t[2]] - ref;
        area += 0.5 * (b - a).cross(c - a).norm();
        const double det = a.dot(b.cross(c));  // 6 x signed tetrahedron volume
        const Vec3d s = a + b + c;
        volume += det / 6.0;
        first += det / 24.0 * s;
        second += det / 120.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() +
                                 s * s.transpose());
    }
    props.volume = volume;
    props.area = area;
    if (volume != 0.0) {
        const Vec3d centre = first / volume;
        props.centroid = ref + centre;
        props.covariance = second / volume - centre * centre.transpose();
    } else {
        props.centroid = ref;
    }
    return props;
}

namespace {

/// @a v pointing to the positive side of its largest component (of @a axis when that
/// component is not zero).
Vec3d positiveAlong(Vec3d v, int axis)
{
    int k = axis;
    if (v(axis) == 0.0) v.cwiseAbs().maxCoeff(&k);
    return v(k) < 0 ? Vec3d(-v) : v;
}

/// One closed surface of a mesh: its triangles, box and an inside test.
struct Surface {
    std::vector<uint32_t> triangles;
    Bounds box;
};

/// @return true when a ray from @a p along a fixed, irrational direction crosses the
///         triangles of @a s an odd number of times (Moeller-Trumbore).
bool insideSurface(const TriangleMesh& mesh, const Surface& s, const Vec3d& p)
{
    const Vec3d dir = Vec3d(0.5773502691896258, 0.6180339887498949, 0.5345224838248488).normalized();
    int crossings = 0;
    for (uint32_t ti : s.triangles) {
        const auto& t = mesh.triangles[ti];
        const Vec3d a = mesh.points[t[0]], e1 = mesh.points[t[1]] - a, e2 = mesh.points[t[2]] - a;
        const Vec3d q = dir.cross(e2);
        const double det = e1.dot(q);
        if (det == 0.0) continue;
        const Vec3d r = p - a;
        const double u = r.dot(q) / det;
        if (u < 0 || u > 1) continue;
        const Vec3d w = r.cross(e1);
        const double v = dir.dot(w) / det;
        if (v < 0 || u + v > 1) continue;
        if (e2.dot(w) / det > 0) ++crossings;
    }
    return crossings % 2 == 1;
}

std::string describeSurface(const Surface& s, size_t n)
{
    const Vec3d size = s.box.max - s.box.min, centre = 0.5 * (s.box.min + s.box.max);
    std::ostringstream os;
    os << "body " << n << ": " << s.triangles.size() << " triangles, " << size.x() << " x " << size.y() << " x "
       << size.z() << " mm about (" << centre.x() << ", " << centre.y() << ", " << centre.z() << ") mm";
    return os.str();
}

} // namespace

Eigen::Matrix3d principalAxes(const Eigen::Matrix3d& covariance)
{
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
    const Vec3d m = eig.eigenvalues();  // ascending
    const Eigen::Matrix3d v = eig.eigenvectors();
    const double tol = PRINCIPAL_TOLERANCE * std::max(std::abs(m(2)), std::abs(m(0)));
    if (!(m(2) - m(0) > tol)) return Eigen::Matrix3d::Identity();  // a sphere, a cube: the mesh's axes

    // Body z: the moment apart from the other two.
    const int unique = m(1) - m(0) > m(2) - m(1) ? 0 : 2;
    const int a = unique == 0 ? 1 : 0, b = unique == 0 ? 2 : 1;
    int k = 0;
    v.col(unique).cwiseAbs().maxCoeff(&k);
    const Vec3d z = positiveAlong(v.col(unique), k).normalized();
    // Body x: nearest the mesh axis after z's, in the plane of the other two.
    const int kx = (k + 1) % 3;
    Vec3d x;
    if (!(m(b) - m(a) > tol)) {
        x = Vec3d::Unit(kx) - z(kx) * z;
        if (x.norm() < 1e-3) x = Vec3d::Unit((k + 2) % 3) - z((k + 2) % 3) * z;
    } else {
        x = std::abs(v.col(a)(kx)) >= std::abs(v.col(b)(kx)) ? v.col(a) : v.col(b);
        x -= z.dot(x) * z;
    }
    x = positiveAlong(x.normalized(), kx);
    Eigen::Matrix3d r;
    r.col(0) = x;
    r.col(1) = z.cross(x).normalized();
    r.col(2) = z;

    // A signed permutation of the mesh's axes, within rounding: exactly that.
    const Eigen::Matrix3d p = (r.array().round() + 0.0).matrix();  // + 0.0: no signed zeros
    if ((r - p).cwiseAbs().maxCoeff() < 1e-6 && std::abs(p.determinant() - 1.0) < 1e-12) return p;
    return r;
}

size_t checkOneBody(const TriangleMesh& mesh, const std::string& name)
{
    // Connected surfaces: triangles joined through shared vertices (union-find).
    std::vector<uint32_t> parent(mesh.points.size());
    for (uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
    auto root = [&](uint32_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    };
    for (const auto& t : mesh.triangles) {
        const uint32_t r0 = root(t[0]);
        for (int c = 1; c < 3; ++c) {
            const uint32_t rc = root(t[c]);
            if (rc != r0) parent[rc] = r0;
        }
    }
    std::map<uint32_t, size_t> index;  // root -> surface, in order of first triangle
    std::vector<Surface> surfaces;
    for (uint32_t ti = 0; ti < mesh.triangles.size(); ++ti) {
        const uint32_t r = root(mesh.triangles[ti][0]);
        auto [it, added] = index.emplace(r, surfaces.size());
        if (added) surfaces.emplace_back();
        Surface& s = surfaces[it->second];
        for (uint32_t vi : mesh.triangles[ti]) {
            const Vec3d& p = mesh.points[vi];
            if (s.triangles.empty()) s.box.min = s.box.max = p;
            s.box.min = s.box.min.cwiseMin(p);
            s.box.max = s.box.max.cwiseMax(p);
        }
        s.triangles.push_back(ti);
    }
    if (surfaces.size() <= 1) return 0;

    auto separate = [&](const std::vector<size_t>& outer) {
        std::ostringstream msg;
        msg << quoted(name) << ": holds " << outer.size() << " separate bodies, and a pellet must be one body ("
            << describeSurface(surfaces[outer[0]], 1) << "; " << describeSurface(surfaces[outer[1]], 2);
        if (outer.size() > 2) msg << "; and " << outer.size() - 2 << " more";
        msg << "); write each body to a file of its own, one [[pellets]] kind per file";
        throw MeshError(msg.str());
    };
    constexpr size_t MAX_SURFACES = 64;
    if (surfaces.size() > MAX_SURFACES) {
        std::vector<size_t> all(surfaces.size());
        for (size_t i = 0; i < all.size(); ++i) all[i] = i;
        separate(all);
    }
    // Each surface inside another (all of a few of its vertices inside), outside all, or
    // across one (some vertices inside, some not). Surfaces that cross are one body with
    // the surfaces they cross (union-find over the surfaces).
    std::vector<size_t> group(surfaces.size());
    for (size_t i = 0; i < group.size(); ++i) group[i] = i;
    auto top = [&](size_t i) {
        while (group[i] != i) i = group[i] = group[group[i]];
        return i;
    };
    std::vector<bool> crosses(surfaces.size(), false), within(surfaces.size(), false);
    for (size_t i = 0; i < surfaces.size(); ++i) {
        const Surface& s = surfaces[i];
        for (size_t j = 0; j < surfaces.size(); ++j) {
            if (j == i) continue;
            const Surface& o = surfaces[j];
            const bool boxWithin = (s.box.min.array() >= o.box.min.array()).all() &&
                                   (s.box.max.array() <= o.box.max.array()).all();
            const bool boxApart = (s.box.min.array() > o.box.max.array()).any() ||
                                  (s.box.max.array() < o.box.min.array()).any();
            if (boxApart) continue;
            int in = 0, tested = 0;
            const size_t step = std::max<size_t>(1, s.triangles.size() / 8);
            for (size_t t = 0; t < s.triangles.size(); t += step, ++tested)
                in += insideSurface(mesh, o, mesh.points[mesh.triangles[s.triangles[t]][0]]);
            if (in == tested && boxWithin) {
                within[i] = true;
            } else if (in > 0) {
                crosses[i] = crosses[j] = true;
                group[top(i)] = top(j);
            }
        }
    }
    // The bodies: one per group of crossing surfaces that is not inside another surface.
    std::vector<size_t> outer;
    std::vector<bool> counted(surfaces.size(), false);
    for (size_t i = 0; i < surfaces.size(); ++i) {
        if (within[i] || counted[top(i)]) continue;
        counted[top(i)] = true;
        outer.push_back(i);
    }
    if (outer.size() > 1) separate(outer);
    return size_t(std::count(crosses.begin(), crosses.end(), true));
}

void writeStl(const std::string& path, const TriangleMesh& mesh, bool binary)
{
    std::ofstream os(path, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
    if (!os) throw IoError("cannot open '" + path + "' for writing");
    auto normal = [&](const std::array<uint32_t, 3>& t) {
        const Vec3d n = (mesh.points[t[1]] - mesh.points[t[0]])
                            .cross(mesh.points[t[2]] - mesh.points[t[0]]);
        const double len = n.norm();
        return len > 0 ? Vec3d(n / len) : Vec3d::Zero();
    };
    if (binary) {
        // The header must not start with "solid", or readers take it for ascii.
        char header[80] = {};
        std::snprintf(header, sizeof header, "binary STL written by vdbpack, units mm");
        os.write(header, sizeof header);
        const uint32_t count = uint32_t(mesh.triangles.size());
        char c[4];
        std::memcpy(c, &count, 4);
        os.write(c, 4);
        for (const auto& t : mesh.triangles) {
            const Vec3d n = normal(t);
            for (int i = 0; i < 3; ++i) writeFloat(os, float(n[i]));
            for (uint32_t v : t)
                for (int i = 0; i < 3; ++i) writeFloat(os, float(mesh.points[v][i]));
            os.write("\0\0", 2);
        }
    } else {
        // %.9g keeps every float exact, so a binary and an ascii file weld identically.
        char line[160];
        os << "solid vdbpack\n";
        for (const auto& t : mesh.triangles) {
            const Vec3d n = normal(t);
            std::snprintf(line, sizeof line, "  facet normal %.9g %.9g %.9g\n    outer loop\n",
                          float(n.x()), float(n.y()), float(n.z()));
            os << line;
            for (uint32_t v : t) {
                const Vec3d& p = mesh.points[v];
                std::snprintf(line, sizeof line, "      vertex %.9g %.9g %.9g\n", float(p.x()),
                              float(p.y()), float(p.z()));
                os << line;
            }
            os << "    endloop\n  endfacet\n";
        }
        os << "endsolid vdbpack\n";
    }
    os.close();
    if (!os) throw IoError("writing '" + path + "' failed");
}

TriangleMesh makeCylinderMesh(double diameter, double height, int segments)
{
    if (!(diameter > 0) || !std::isfinite(diameter))
        throw GeometryError("cylinder mesh: diameter must be > 0 mm");
    if (!(height > 0) || !std::isfinite(height))
        throw GeometryError("cylinder mesh: height must be > 0 mm");
    if (segments < 3) throw GeometryError("cylinder mesh: segments must be >= 3");
    std::vector<Eigen::Vector2d> outline(static_cast<size_t>(segments));
    for (int k = 0; k < segments; ++k) {
        const double a = 2.0 * M_PI * k / segments;
        outline[size_t(k)] = 0.5 * diameter * Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    return makePrism(outline, height);
}

TriangleMesh makeTrilobeMesh(double lobeDiameter, double length, int arcSegments)
{
    if (!(lobeDiameter > 0) || !std::isfinite(lobeDiameter))
        throw GeometryError("trilobe mesh: lobe diameter must be > 0 mm");
    if (!(length > 0) || !std::isfinite(length))
        throw GeometryError("trilobe mesh: length must be > 0 mm");
    if (arcSegments < 3) throw GeometryError("trilobe mesh: arc segments must be >= 3");
    // Lobe centres on a circle of radius d / sqrt(3): neighbouring lobes touch at the
    // midpoints of the triangle's sides, which are also the points where the lobes'
    // tangents pass through the origin, so the outline is star-shaped about it.
    const double r = 0.5 * lobeDiameter, rc = lobeDiameter / std::sqrt(3.0);
    auto centre = [rc](int i) {
        const double a = 2.0 * M_PI * i / 3.0;
        return Eigen::Vector2d(rc * std::cos(a), rc * std::sin(a));
    };
    std::vector<Eigen::Vector2d> outline;
    for (int i = 0; i < 3; ++i) {
        const Eigen::Vector2d c = centre(i);
        const double a0 = 2.0 * M_PI * i / 3.0 - 150.0 * M_PI / 180.0;
        const double span = 300.0 * M_PI / 180.0;
        for (int k = 1; k < arcSegments; ++k) {
            const double a = a0 + span * k / arcSegments;
            outline.push_back(c + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
        }
        outline.push_back(0.5 * (c + centre((i + 1) % 3)));  // contact with the next lobe
    }
    return makePrism(outline, length);
}

} // namespace vdbpack
