#pragma once
// Reflection and refraction of a photon direction at a smooth dielectric interface, with the
// exact unpolarized Fresnel reflectance of core/fresnel.h (docs/formulas.md#0-conventions
// convention: n_ratio = n_i / n_t, the index the light comes from over the index it goes into).
//
// With the unit normal n pointing into the region beyond (cos_i = d . n > 0):
//   reflected  d_r = d - 2 cos_i n
//   refracted  d_t = eta d + (cos_t - eta cos_i) n,   eta = n_i / n_t   (Snell, vector form
//              [Hecht2002 sec. 4.4; pbrt-v4 Refract()]), |d_t| = 1 since eta^2 sin_i^2 +
//              cos_t^2 = 1.
//
// References: [Hecht2002] E. Hecht, Optics, 4th ed.

#include "core/fresnel.h"
#include "core/vec3.h"

namespace sssval::mc {

/// Fresnel quantities for one photon reaching an interface.
struct FresnelEvent {
    double cos_i;        ///< cosine of incidence, in [0, 1]
    double reflectance;  ///< exact unpolarized R in [0, 1]; 1 under total internal reflection
    double cos_t;        ///< cosine of the refracted direction (0 when R = 1)
    double n_ratio;      ///< n_here / n_beyond
};

/// \brief Fresnel reflectance and refraction cosine for direction d meeting normal n.
inline FresnelEvent EvaluateFresnel(const Vec3& d, const Vec3& n, double n_here, double n_beyond) {
    FresnelEvent e;
    e.cos_i = Dot(d, n);
    e.cos_i = e.cos_i < 0.0 ? 0.0 : (e.cos_i > 1.0 ? 1.0 : e.cos_i);
    e.n_ratio = n_here / n_beyond;
    if (n_here == n_beyond) {  // index-matched: no reflection, no bending
        e.reflectance = 0.0;
        e.cos_t = e.cos_i;
        return e;
    }
    e.reflectance = FresnelReflectance(e.cos_i, e.n_ratio);
    e.cos_t = e.reflectance < 1.0 ? RefractedCosine(e.cos_i, e.n_ratio) : 0.0;
    return e;
}

/// \brief Mirror reflection of d about the plane with normal n.
inline Vec3 ReflectDirection(const Vec3& d, const Vec3& n, double cos_i) {
    return d - (2.0 * cos_i) * n;
}

/// \brief Refraction of d through the interface (requires e.reflectance < 1).
inline Vec3 RefractDirection(const Vec3& d, const Vec3& n, const FresnelEvent& e) {
    if (e.n_ratio == 1.0) return d;
    return e.n_ratio * d + (e.cos_t - e.n_ratio * e.cos_i) * n;
}

}  // namespace sssval::mc
