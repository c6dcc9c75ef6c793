#pragma once
// A Phong specular lobe of the S(wi)SS material lit by every light of a scene (swiss_material.h):
//   spec = w F(cos theta_o; 1/ior) integral f(w_i) L(w_i) cos theta_i dw_i,
//   f = color (n + 2) / (2 pi) cos^n(alpha), alpha between w_i and the mirror direction of w_o.
// Delta lights exactly (shadow rays); area lights by `samples` light samples; the environment
// by `samples` directions drawn from the lobe's own density (n + 1) / (2 pi) cos^n(alpha) about
// the mirror direction [Lafortune & Willems 1994], so a sample's estimate is
// color (n + 2) / (n + 1) cos theta_i L (zero below the surface; occluded by surfaces and by
// area lights, whose light the light samples count).
// Traced (PhongLobe::traced): the area lights are not light-sampled; the lobe's own directions
// find them (what a reflected ray hits first: an area light, an occluding surface (black) or the
// environment), which for a narrow lobe sees a light's reflection that light samples almost
// never land in. Delta lights stay exact. The draws are from the pixel sample's own stream, so
// the image is bitwise the same for any thread count. Reflections of other objects' radiance
// (a ray that hits a surface) are not included, traced or not.

#include "mc/rng.h"
#include "render/render_scene.h"
#include "render/swiss_material.h"

namespace sssval::render {

/// \brief spec_k per channel at x (outward unit normal n) seen from unit direction w_o
///        (pointing away from the surface).
scene::Rgb PhongLighting(const RenderScene& scene, const Vec3& x, const Vec3& n, const Vec3& w_o,
                         const PhongLobe& lobe, int samples, mc::PhotonRng& rng,
                         std::uint64_t& rays);

}  // namespace sssval::render
