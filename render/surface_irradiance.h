#pragma once
// Irradiance at a point of a surface from every light of a scene
// (docs/rendering.md#3-diffusion-pipeline, "Illumination map"), for the diffusion pipeline: both
// the surface irradiance
//   E(x)   = integral over the outside hemisphere of L(x, w) cos theta dw
// and the transmitted irradiance through a smooth dielectric of relative index eta,
//   E_t(x) = integral of L(x, w) (1 - F_r(cos theta; 1/eta)) cos theta dw
// (exact unpolarized Fresnel at entry, core/fresnel.h; light arrives from n = 1 onto eta).
//
// Each light once, every shadow ray stopped by any surface and by any area light
// (RenderScene::Occluded):
//   point        I / d^2 cos theta, exactly, with one shadow ray
//   spot         I c(w) / d^2 cos theta, c the cone factor of the direction w from the light
//                (scene/spot_cone.h), exactly, with one shadow ray
//   directional  E_perp cos theta, exactly, with one shadow ray (to infinity)
//   area lights  `samples` light samples (AreaLights::Sample, pdf in solid angle), shadow rays
//   environment  `samples` cosine-weighted directions (pdf cos / pi), each occluded by any
//                surface and by any area light (whose light the light samples count), so
//                the estimate of a sample is pi L (1 - F_r) for E_t and pi L for E.
// Random numbers come from the caller's Philox stream: deterministic for a given key.
//
// Alongside E_t, its first moment over the refracted directions, per channel,
//   F_c(x) = sum over the contributions to E_t,c of that contribution times w_12,
// w_12 the direction the light travels after refracting in (Snell, eta): what a directional
// layer (dirpole) needs of the light's direction (docs/rendering.md#directional-layers-dirpole).
// And its cosine moment over the incidence angles outside, per channel,
//   K_c(x) = sum over the contributions to E_t,c of that contribution times cos theta_i,
// from which the illumination map forms an object's typical incidence
// (docs/formulas.md#the-typical-incidence-of-a-rendered-layer).

#include <array>

#include "mc/rng.h"
#include "render/render_scene.h"

namespace sssval::render {

struct SurfaceIrradiance {
    scene::Rgb surface{0.0, 0.0, 0.0};      ///< E (W mm^-2)
    scene::Rgb transmitted{0.0, 0.0, 0.0};  ///< E_t (W mm^-2), 0 <= E_t <= E
    /// Per channel, the sum of E_t's contributions times their refracted direction w_12
    /// (W mm^-2; |F_c| <= E_t,c, equal for light from one direction).
    std::array<Vec3, 3> refracted{};
    /// Per channel, the sum of E_t's contributions times cos theta_i of their direction outside
    /// (W mm^-2; 0 <= K_c <= E_t,c).
    scene::Rgb incident_cos{0.0, 0.0, 0.0};
};

/// \brief The direction w_12 of light travelling along -w (w unit, towards the light, on the
///        side of the outward normal n: dot(w, n) > 0) after refracting into a medium of
///        relative index eta (Snell's law in vector form; 0 cosine at total reflection).
Vec3 RefractedDirection(const Vec3& w, const Vec3& n, double eta);

/// \brief E and E_t at x (outward unit normal n) of a surface with relative index eta
///        (eta = 1 gives E_t = E).
/// \param samples area-light and environment samples each, >= 1
/// \param rays incremented by the rays traced
SurfaceIrradiance IrradianceAt(const RenderScene& scene, const Vec3& x, const Vec3& n, double eta,
                               int samples, mc::PhotonRng& rng, std::uint64_t& rays);

}  // namespace sssval::render
