#include "scene/ply_stl_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <array>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "core/bounded_read.h"
#include "core/errors.h"
#include "scene/mesh_file.h"

namespace sssval::scene {

TriangleMesh LoadPlyOrStl(const std::string& path, const ObjLimits& limits) {
    const std::string bytes = ReadFileBounded(path, limits.max_file_bytes, "mesh file");
    std::string hint = std::filesystem::path(path).extension().string();
    if (!hint.empty()) hint.erase(0, 1);  // assimp's format hint has no dot
    Assimp::Importer importer;
    // aiProcess_Triangulate fans polygons; no other processing (assimp's vertex joining
    // compares normals too, which would keep an STL's shared corners apart).
    const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(),
                                                       aiProcess_Triangulate, hint.c_str());
    if (scene == nullptr) FailMeshFile(path, "not a readable mesh: " + OneLine(importer.GetErrorString()));

    TriangleMesh mesh;
    mesh.name = path;
    std::map<std::array<double, 3>, std::uint32_t> welded;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh& in = *scene->mMeshes[m];
        std::vector<std::uint32_t> index(in.mNumVertices);
        for (unsigned v = 0; v < in.mNumVertices; ++v) {
            const std::array<double, 3> p = {in.mVertices[v].x, in.mVertices[v].y,
                                             in.mVertices[v].z};
            if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
                FailMeshFile(path, "vertex " + std::to_string(v) + " is not finite");
            const auto [at, inserted] =
                welded.emplace(p, static_cast<std::uint32_t>(mesh.vertices.size()));
            if (inserted) mesh.vertices.push_back({p[0], p[1], p[2]});
            index[v] = at->second;
        }
        for (unsigned f = 0; f < in.mNumFaces; ++f) {
            const aiFace& face = in.mFaces[f];
            if (face.mNumIndices != 3)
                FailMeshFile(path, "face " + std::to_string(f) + " has " +
                               std::to_string(face.mNumIndices) +
                               " corners: points and lines are not a surface");
            std::array<std::uint32_t, 3> t{};
            for (int k = 0; k < 3; ++k) {
                if (face.mIndices[k] >= in.mNumVertices)
                    FailMeshFile(path, "face " + std::to_string(f) + ": vertex index out of range");
                t[k] = index[face.mIndices[k]];
            }
            mesh.triangles.push_back(t);
            if (mesh.triangles.size() > limits.max_triangles)
                FailMeshFile(path, "more than " + std::to_string(limits.max_triangles) + " triangles");
        }
    }
    if (mesh.triangles.empty()) FailMeshFile(path, "no triangle");
    return mesh;
}

}  // namespace sssval::scene
