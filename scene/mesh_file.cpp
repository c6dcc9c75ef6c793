#include "scene/mesh_file.h"

#include <cctype>
#include <filesystem>

#include "core/errors.h"
#include "scene/obj_loader.h"
#include "scene/ply_loader.h"
#include "scene/stl_loader.h"

namespace sssval::scene {

void FailMeshFile(const std::string& path, const std::string& reason) {
    throw BadInput(path + ": " + reason);
}

std::string OneLine(std::string text) {
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    for (char& c : text)
        if (c == '\n' || c == '\r') c = ' ';
    return text;
}

TriangleMesh LoadMeshFile(const std::string& path) {
    std::string extension = std::filesystem::path(path).extension().string();
    for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (extension == ".obj") return LoadObj(path);
    if (extension == ".ply") return LoadPly(path);
    if (extension == ".stl") return LoadStl(path);
    throw BadInput(path + ": unknown mesh format '" + extension + "': OBJ, PLY or STL");
}

}  // namespace sssval::scene
