#pragma once
// Scenes for the renderer tests, written as scene-file JSON (so they also exercise the reader).

#include <cstdio>
#include <string>

#include "render/mc_renderer.h"
#include "scene/scene_file.h"

namespace sssval::render::test {

inline std::string Num(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", v);
    return text;
}

/// \brief A translucent object's material JSON with one medium in every channel.
inline std::string MediumJson(double mua, double mus, double g, double eta) {
    return R"({"type": "translucent", "mua": )" + Num(mua) + R"(, "mus": )" + Num(mus) +
           R"(, "g": )" + Num(g) + R"(, "eta": )" + Num(eta) + "}";
}

/// \brief Renders `spp` samples of a scene into fresh sums.
inline McRenderSums Render(const RenderScene& scene, std::uint64_t spp, std::uint64_t seed = 1,
                           int threads = 0) {
    McRenderOptions options;
    options.seed = seed;
    options.threads = threads;
    McRenderSums sums(scene.Camera().Width(), scene.Camera().Height());
    RenderMcPass(scene, options, spp, sums);
    return sums;
}

}  // namespace sssval::render::test
