#pragma once
// Scenes for the renderer tests, written as scene-file JSON (so they also exercise the reader).

#include <catch2/catch.hpp>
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

/// \brief A JSON array of three numbers, "[a, b, c]" (a point, a direction or a colour).
inline std::string NumArray(double a, double b, double c) {
    // Appended: "literal" + std::string&& trips GCC 12's false -Wrestrict (GCC bug 105329).
    return std::string("[")
        .append(Num(a))
        .append(", ")
        .append(Num(b))
        .append(", ")
        .append(Num(c))
        .append("]");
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

/// \brief Renders `spp` samples with `options` into fresh sums.
inline McRenderSums RenderWithOptions(const RenderScene& scene, const McRenderOptions& options,
                                      std::uint64_t spp) {
    McRenderSums sums(scene.Camera().Width(), scene.Camera().Height());
    RenderMcPass(scene, options, spp, sums);
    return sums;
}

/// \brief Checks the renderer's reproducibility for `options` (its estimator switches; the
///        seed and threads are set here): 4 samples on 1 thread, on 2 threads and in passes of
///        3 + 1 samples give the same sums and counters, bit for bit.
inline void CheckBitwiseOverThreadsAndPasses(const RenderScene& scene, McRenderOptions options) {
    options.seed = 5;
    options.threads = 1;
    const McRenderSums one = RenderWithOptions(scene, options, 4);
    options.threads = 2;
    const McRenderSums two = RenderWithOptions(scene, options, 4);
    McRenderSums passes = RenderWithOptions(scene, options, 3);
    RenderMcPass(scene, options, 1, passes);
    CHECK(one.sum == two.sum);
    CHECK(one.sum2 == two.sum2);
    CHECK(one.odd_sum == two.odd_sum);
    CHECK(one.odd_sum2 == two.odd_sum2);
    CHECK(one.geometry == two.geometry);
    CHECK(one.steps == two.steps);
    CHECK(one.sum == passes.sum);
    CHECK(one.sum2 == passes.sum2);
    CHECK(one.odd_sum == passes.odd_sum);
    CHECK(one.rays == passes.rays);
}

}  // namespace sssval::render::test
