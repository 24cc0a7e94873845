/// @file io/MeshWrite.cpp
/// @brief Writing a PartMesh: binary STL, OBJ and PLY through assimp's exporter, and the
/// multi-solid ASCII STL that CFD meshers read for a mesh of named parts.
#include <vdbpack/io/SurfaceExport.h>

#include <vdbpack/Error.h>
#include <vdbpack/Files.h>

#include <assimp/Exporter.hpp>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

namespace vdbpack {

namespace {

std::string lowerExtension(const std::string& path)
{
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return e;
}

/// The parts of @a mesh as an assimp scene: one aiMesh per part (with only the points it
/// uses), all under the root node, one default material.
std::unique_ptr<aiScene> toScene(const PartMesh& mesh)
{
    auto scene = std::make_unique<aiScene>();
    scene->mRootNode = new aiNode("bed");
    scene->mNumMaterials = 1;
    scene->mMaterials = new aiMaterial*[1]{new aiMaterial()};
    const unsigned n = unsigned(mesh.parts.size());
    scene->mNumMeshes = n;
    scene->mMeshes = new aiMesh*[n];
    scene->mRootNode->mNumMeshes = n;
    scene->mRootNode->mMeshes = new unsigned[n];
    for (unsigned m = 0; m < n; ++m) {
        const PartMesh::Part& part = mesh.parts[m];
        std::vector<int64_t> local(mesh.points.size(), -1);
        std::vector<uint32_t> used;
        for (const auto& t : part.triangles)
            for (uint32_t v : t)
                if (local[v] < 0) {
                    local[v] = int64_t(used.size());
                    used.push_back(v);
                }
        aiMesh* am = new aiMesh();
        scene->mMeshes[m] = am;
        scene->mRootNode->mMeshes[m] = m;
        am->mName = aiString(part.name);
        am->mMaterialIndex = 0;
        am->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
        am->mNumVertices = unsigned(used.size());
        am->mVertices = new aiVector3D[used.size()];
        for (size_t v = 0; v < used.size(); ++v) {
            const Vec3d& p = mesh.points[used[v]];
            am->mVertices[v] = aiVector3D(ai_real(p.x()), ai_real(p.y()), ai_real(p.z()));
        }
        am->mNumFaces = unsigned(part.triangles.size());
        am->mFaces = new aiFace[part.triangles.size()];
        for (size_t f = 0; f < part.triangles.size(); ++f) {
            aiFace& face = am->mFaces[f];
            face.mNumIndices = 3;
            face.mIndices = new unsigned[3];
            for (int k = 0; k < 3; ++k) face.mIndices[k] = unsigned(local[part.triangles[f][size_t(k)]]);
        }
    }
    return scene;
}

void writeAsciiStl(const std::string& path, const PartMesh& mesh)
{
    std::ofstream out(path, std::ios::binary);
    if (!out) throw IoError("cannot write " + path + ": " + std::strerror(errno));
    char line[160];
    for (const PartMesh::Part& part : mesh.parts) {
        out << "solid " << part.name << "\n";
        for (const auto& t : part.triangles) {
            const Vec3d &a = mesh.points[t[0]], &b = mesh.points[t[1]], &c = mesh.points[t[2]];
            Vec3d n = (b - a).cross(c - a);
            if (n.norm() > 0) n.normalize();
            std::snprintf(line, sizeof line, "facet normal %.6g %.6g %.6g\n", n.x(), n.y(), n.z());
            out << line << " outer loop\n";
            for (const Vec3d* p : {&a, &b, &c}) {
                std::snprintf(line, sizeof line, "  vertex %.9g %.9g %.9g\n", p->x(), p->y(), p->z());
                out << line;
            }
            out << " endloop\nendfacet\n";
        }
        out << "endsolid " << part.name << "\n";
    }
    out.close();
    if (!out) throw IoError("cannot write " + path + ": the disk may be full");
}

} // namespace

void checkMeshPath(const std::string& path, bool severalParts)
{
    const std::string ext = lowerExtension(path);
    if (ext != ".stl" && ext != ".obj" && ext != ".ply")
        throw ExportError(path + ": unknown mesh format \"" + ext + "\"; use .stl (binary, or ASCII with one solid per part), .obj or .ply");
    if (ext == ".ply" && severalParts)
        throw ExportError(path + ": PLY has no named parts and this mesh has several (inlet, outlet, wall, pellets, ...): "
                          "write .stl or .obj instead");
}

void writePartMesh(const std::string& path, const PartMesh& mesh)
{
    checkMeshPath(path, mesh.parts.size() > 1);
    const std::string ext = lowerExtension(path);
    const std::string format = ext == ".stl" ? (mesh.parts.size() > 1 ? "" : "stlb") : ext == ".obj" ? "objnomtl" : "plyb";
    writeAtomic(path, [&](const std::string& tmp) {
        if (format.empty()) {
            writeAsciiStl(tmp, mesh);
            return;
        }
        std::unique_ptr<aiScene> scene = toScene(mesh);
        Assimp::Exporter exporter;
        // The extension of the temporary file does not matter: the format is given.
        if (exporter.Export(scene.get(), format, tmp) != aiReturn_SUCCESS)
            throw IoError("cannot write " + path + ": " + exporter.GetErrorString());
    });
}

} // namespace vdbpack
