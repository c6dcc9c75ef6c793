// Traced Phong lobes (render/phong_lighting.h, PhongLobe::traced): the lobe's own rays find the
// area lights. A mirror-like lobe seen along the normal over a uniform environment L reflects
// w F(1) L (the lobe-sampling estimator's mean is exactly that when the lobe lies above the
// surface), traced or not, and the two are bitwise equal without area lights (off = as before);
// under a large quad light it reflects w F(1) L_e when traced; its directional albedo over a
// white environment stays <= 1; the result is a function of the sample's own stream only.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/fresnel.h"
#include "diffusion_scenes.h"
#include "render/phong_lighting.h"

namespace sssval::render {
namespace {

// The flat box of diffusion_scenes.h without its light, under an environment of radiance L.
scene::Scene Box(double environment) {
    scene::Scene s = test::FlatBoxScene({40.0, 4.0, 40.0}, 0.1, 0.9, 1.3);
    s.lights.clear();
    if (environment > 0.0) {
        s.environment.kind = scene::Environment::Kind::kConstant;
        s.environment.radiance = {environment, environment, environment};
    }
    return s;
}

scene::Rgb Reflect(const RenderScene& scene, const PhongLobe& lobe, const Vec3& w_o, int samples,
                   std::uint64_t stream = 7) {
    mc::PhotonRng rng(1, stream, mc::kSourceStreamBlock);
    std::uint64_t rays = 0;
    return PhongLighting(scene, {0.0, 2.0, 0.0}, {0.0, 1.0, 0.0}, w_o, lobe, samples, rng, rays);
}

}  // namespace

TEST_CASE("traced lobe: a mirror-like lobe over a uniform environment reflects w F L", "[swiss]") {
    const RenderScene scene(Box(2.5));
    PhongLobe lobe;
    lobe.weight = 0.8;
    lobe.exponent = 1e4;
    lobe.ior = 1.5;
    const double expected = 0.8 * FresnelReflectance(1.0, 1.0 / 1.5) * 2.5;
    for (bool traced : {false, true}) {
        lobe.traced = traced;
        const scene::Rgb s = Reflect(scene, lobe, {0.0, 1.0, 0.0}, 256);
        // Per sample (n + 2) / (n + 1) cos theta_i, cos theta_i in [0.99, 1] for n = 1e4: the
        // mean of 256 is within 1e-4 of its expectation.
        for (double v : s) CHECK(v == Approx(expected).epsilon(1e-4));
    }
    // Without area lights, traced and untraced draw and add the same: bitwise equal.
    PhongLobe off = lobe, on = lobe;
    off.traced = false;
    on.traced = true;
    const Vec3 slanted = Normalized(Vec3{0.3, 1.0, 0.1});
    CHECK(Reflect(scene, off, slanted, 64) == Reflect(scene, on, slanted, 64));
}

TEST_CASE("traced lobe: a mirror-like lobe reflects the area light it sees", "[swiss]") {
    scene::Scene s = Box(0.0);
    scene::Light quad;  // 200 x 200 mm at y = 50, emitting downwards: the whole narrow lobe
    quad.kind = scene::Light::Kind::kQuad;
    quad.position = {-100.0, 50.0, -100.0};
    quad.edge_u = {200.0, 0.0, 0.0};
    quad.edge_v = {0.0, 0.0, 200.0};  // u x v = -y: emits downwards
    quad.radiance = {3.0, 3.0, 3.0};
    s.lights.push_back(quad);
    const RenderScene scene(s);
    PhongLobe lobe;
    lobe.weight = 1.0;
    lobe.exponent = 1e4;
    lobe.ior = 1.4;
    lobe.traced = true;
    const double expected = FresnelReflectance(1.0, 1.0 / 1.4) * 3.0;
    const scene::Rgb traced = Reflect(scene, lobe, {0.0, 1.0, 0.0}, 256);
    for (double v : traced) CHECK(v == Approx(expected).epsilon(1e-4));
    // The same stream gives the same value (the image's thread independence rests on this).
    CHECK(Reflect(scene, lobe, {0.0, 1.0, 0.0}, 256) == traced);
}

TEST_CASE("traced lobe: the directional albedo over a white environment is at most 1", "[swiss]") {
    const RenderScene scene(Box(1.0));
    for (double n : {0.0, 1.0, 10.0, 100.0})
        for (double mu_o : {1.0, 0.7, 0.3, 0.05}) {
            PhongLobe lobe;
            lobe.weight = 1.0;
            lobe.exponent = n;
            lobe.traced = true;
            lobe.ior = 1e6;  // F ~ 1 at every angle: the lobe's whole albedo is seen
            const Vec3 w_o{std::sqrt(1.0 - mu_o * mu_o), mu_o, 0.0};
            const scene::Rgb a = Reflect(scene, lobe, w_o, 4096);
            INFO("n " << n << " mu_o " << mu_o << ": " << a[0]);
            // Per sample at most (n + 2) / (n + 1) <= 2, standard deviation <= 0.6: the mean of
            // 4096 exceeds its expectation (<= 1) by 3 sigma = 0.03 with probability ~1e-3.
            CHECK(a[0] <= 1.03);
            CHECK(a[0] > 0.0);
        }
}

}  // namespace sssval::render
