#pragma once
// Scratch directories and raw file bytes for the render tests' file round trips.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace sssval::render::test {

/// \brief An empty directory build/test_render/NAME (removed and made again).
inline std::filesystem::path Scratch(const std::string& name) {
    const std::filesystem::path dir =
        std::filesystem::path(SSSVAL_BINARY_DIR) / "test_render" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

inline std::string ReadBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void WriteBytes(const std::filesystem::path& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

}  // namespace sssval::render::test
