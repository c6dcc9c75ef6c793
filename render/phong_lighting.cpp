#include "render/phong_lighting.h"

#include <cmath>
#include <numbers>

#include "render/sampling.h"
#include "scene/spot_cone.h"

namespace sssval::render {
namespace {

bool Visible(const RenderScene& scene, const Vec3& x, const Vec3& n, const Vec3& w, double distance,
             std::uint64_t& rays) {
    return !scene.Occluded(x, w, distance, n, rays);
}

}  // namespace

scene::Rgb PhongLighting(const RenderScene& scene, const Vec3& x, const Vec3& n, const Vec3& w_o,
                         const PhongLobe& lobe, int samples, mc::PhotonRng& rng,
                         std::uint64_t& rays) {
    scene::Rgb sum{0.0, 0.0, 0.0};
    const double cos_o = Dot(n, w_o);
    if (lobe.weight == 0.0 || !(cos_o > 0.0)) return sum;
    const Vec3 mirror = 2.0 * cos_o * n - w_o;
    auto add = [&](const scene::Rgb& radiance, double scale) {
        for (int c = 0; c < 3; ++c) sum[c] += scale * lobe.color[c] * radiance[c];
    };
    for (const scene::Light& light : scene.Scene().lights) {
        Vec3 w;
        double distance = kInfinity, falloff = 1.0;
        const scene::Rgb* radiance = nullptr;
        if (light.IsPointLike()) {
            const Vec3 to = light.position - x;
            const double d2 = Dot(to, to);
            distance = std::sqrt(d2);
            w = (1.0 / distance) * to;
            // A spot's cone factor (exactly 1 for a point light: docs/rendering.md#spot-lights).
            falloff = scene::SpotCone::Of(light).Factor(-1.0 * w) / d2;
            distance *= 1.0 - 1e-9;
            radiance = &light.intensity;
        } else if (light.kind == scene::Light::Kind::kDirectional) {
            w = -Normalized(light.direction);
            radiance = &light.irradiance;
        } else {
            continue;
        }
        const double cos_i = Dot(w, n);
        if (cos_i > 0.0 && falloff > 0.0 && Visible(scene, x, n, w, distance, rays))
            add(*radiance, PhongShape(lobe.exponent, Dot(w, mirror)) * cos_i * falloff);
    }
    const double per_sample = 1.0 / samples;
    const bool traced = lobe.traced && !scene.Lights().Empty();
    if (!scene.Lights().Empty() && !traced) {
        for (int s = 0; s < samples; ++s) {
            const double choice = rng.Uniform(), u1 = rng.Uniform(), u2 = rng.Uniform();
            const auto sample = scene.Lights().Sample(x, choice, u1, u2);
            if (!sample) continue;
            const double cos_i = Dot(sample->direction, n);
            if (!(cos_i > 0.0)) continue;
            const double f = PhongShape(lobe.exponent, Dot(sample->direction, mirror));
            if (f == 0.0) continue;
            if (!Visible(scene, x, n, sample->direction, sample->distance * (1.0 - 1e-9), rays))
                continue;
            add(sample->radiance, per_sample * f * cos_i / sample->pdf);
        }
    }
    if (!scene.Environment().IsBlack() || traced) {
        Vec3 s_axis, t_axis;
        OrthonormalBasis(mirror, s_axis, t_axis);
        for (int s = 0; s < samples; ++s) {
            const double u1 = rng.Uniform(), u2 = rng.Uniform();
            // cos alpha = u1^(1 / (n + 1)): density (n + 1) / (2 pi) cos^n alpha.
            const double cos_a = std::pow(u1, 1.0 / (lobe.exponent + 1.0));
            const double sin_a = std::sqrt(std::max(0.0, 1.0 - cos_a * cos_a));
            const double phi = 2.0 * std::numbers::pi * u2;
            const Vec3 w = (sin_a * std::cos(phi)) * s_axis + (sin_a * std::sin(phi)) * t_axis +
                           cos_a * mirror;
            const double cos_i = Dot(w, n);
            if (!(cos_i > 0.0)) continue;
            const double scale = per_sample * (lobe.exponent + 2.0) / (lobe.exponent + 1.0) * cos_i;
            if (const auto light = scene.Lights().Intersect(x, w, kInfinity)) {
                // Untraced, the light samples count the area lights.
                if (traced && Visible(scene, x, n, w, light->distance * (1.0 - 1e-9), rays))
                    add(light->radiance, scale);
                continue;
            }
            if (!Visible(scene, x, n, w, kInfinity, rays)) continue;
            add(scene.Environment().Radiance(w), scale);
        }
    }
    const double weight = lobe.weight * LobeFresnel(lobe, cos_o);
    for (double& v : sum) v *= weight;
    return sum;
}

}  // namespace sssval::render
