#include "render/surface_irradiance.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/fresnel.h"
#include "render/sampling.h"
#include "scene/spot_cone.h"

namespace sssval::render {
namespace {

using scene::Facing;

// Adds L cos and L (1 - F_r) cos, each times `scale`, for light arriving from direction w
// (towards the light), and the transmitted part times its refracted direction and times
// cos_theta.
void Accumulate(SurfaceIrradiance& e, const scene::Rgb& radiance, const Vec3& w, const Vec3& n,
                double cos_theta, double eta, double scale) {
    const double transmit = 1.0 - FresnelReflectance(cos_theta, 1.0 / eta);
    const Vec3 refracted = RefractedDirection(w, n, eta);
    for (int c = 0; c < 3; ++c) {
        e.surface[c] += scale * radiance[c];
        const double t = scale * radiance[c] * transmit;
        e.transmitted[c] += t;
        e.refracted[c] = e.refracted[c] + t * refracted;
        e.incident_cos[c] += t * cos_theta;
    }
}

bool Visible(const RenderScene& scene, const Vec3& x, const Vec3& n, const Vec3& w, double distance,
             std::uint64_t& rays) {
    return !scene.Occluded(x, w, distance, n, rays);
}

}  // namespace

Vec3 RefractedDirection(const Vec3& w, const Vec3& n, double eta) {
    // w_12 = -w / eta + (cos_i / eta - cos_t) n, the form of diffusion/dirpole.h's
    // DirpoleRefract for the travel direction -w.
    const double cos_i = Dot(w, n);
    const double sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    const double cos_t = std::sqrt(std::max(0.0, 1.0 - sin2_t));
    return (-1.0 / eta) * w + (cos_i / eta - cos_t) * n;
}

SurfaceIrradiance IrradianceAt(const RenderScene& scene, const Vec3& x, const Vec3& n, double eta,
                               int samples, mc::PhotonRng& rng, std::uint64_t& rays) {
    SurfaceIrradiance e;
    for (const scene::Light& light : scene.Scene().lights) {
        if (light.IsPointLike()) {
            const Vec3 to = light.position - x;
            const double d2 = Dot(to, to);
            const double d = std::sqrt(d2);
            const Vec3 w = (1.0 / d) * to;
            const double cos_theta = Dot(w, n);
            // A spot's cone factor of the direction from the light to x (1 for a point light,
            // exactly: docs/rendering.md#spot-lights).
            const double cone = scene::SpotCone::Of(light).Factor(-1.0 * w);
            if (cos_theta > 0.0 && cone > 0.0 && Visible(scene, x, n, w, d * (1.0 - 1e-9), rays))
                Accumulate(e, light.intensity, w, n, cos_theta, eta, cone * cos_theta / d2);
        } else if (light.kind == scene::Light::Kind::kDirectional) {
            const Vec3 w = -Normalized(light.direction);
            const double cos_theta = Dot(w, n);
            if (cos_theta > 0.0 && Visible(scene, x, n, w, kInfinity, rays))
                Accumulate(e, light.irradiance, w, n, cos_theta, eta, cos_theta);
        }
    }
    const double per_sample = 1.0 / samples;
    if (!scene.Lights().Empty()) {
        for (int s = 0; s < samples; ++s) {
            const double choice = rng.Uniform(), u1 = rng.Uniform(), u2 = rng.Uniform();
            const auto sample = scene.Lights().Sample(x, choice, u1, u2);
            if (!sample) continue;
            const double cos_theta = Dot(sample->direction, n);
            if (!(cos_theta > 0.0)) continue;
            if (!Visible(scene, x, n, sample->direction, sample->distance * (1.0 - 1e-9), rays))
                continue;
            Accumulate(e, sample->radiance, sample->direction, n, cos_theta, eta,
                       per_sample * cos_theta / sample->pdf);
        }
    }
    if (!scene.Environment().IsBlack()) {
        for (int s = 0; s < samples; ++s) {
            const double u1 = rng.Uniform(), u2 = rng.Uniform();
            const Vec3 w = CosineHemisphere(n, u1, u2);
            const double cos_theta = Dot(w, n);
            if (!(cos_theta > 0.0)) continue;
            // An area light in the way hides the environment (Visible); its own light is
            // sampled above.
            if (!Visible(scene, x, n, w, kInfinity, rays)) continue;
            Accumulate(e, scene.Environment().Radiance(w), w, n, cos_theta, eta,
                       per_sample * std::numbers::pi);
        }
    }
    return e;
}

}  // namespace sssval::render
