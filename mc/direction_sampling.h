#pragma once
// Direction sampling from given uniforms, without rejection and without trigonometric calls.
//
// Isotropic: cos theta = 2u - 1 (uniform on [-1, 1], exact for the uniforms of rng.h) and a
// uniform azimuth (cos phi, sin phi) = UniformAzimuth(v) (uniform_transforms.h); sin theta =
// sqrt((1 - cos)(1 + cos)) = 2 sqrt(u (1 - u)), free of cancellation at both poles.
//
// Rotation to a new direction about the old one uses the branchless orthonormal basis of
// [Duff2017], which has no singular direction (MCML switches formulas near |uz| = 1).
//
// References: [Duff2017] T. Duff et al., "Building an orthonormal basis, revisited", JCGT 6(1).

#include <cmath>

#include "core/vec3.h"
#include "mc/uniform_transforms.h"

namespace sssval::mc {

/// \brief The isotropic direction of polar uniform `mu_u` in (0, 1) and azimuth `phi`.
inline Vec3 IsotropicDirection(double mu_u, const Azimuth& phi) {
    const double cos_theta = 2.0 * mu_u - 1.0;
    const double sin_theta = 2.0 * std::sqrt(mu_u * (1.0 - mu_u));
    return {sin_theta * phi.cos_phi, sin_theta * phi.sin_phi, cos_theta};
}

/// \brief The unit direction at polar angle theta (cos_theta) and azimuth phi about `axis`.
inline Vec3 RotateAbout(const Vec3& axis, double cos_theta, const Azimuth& phi) {
    // [Duff2017] listing 3: t, b, axis form a right-handed orthonormal basis.
    const double sign = std::copysign(1.0, axis.z);
    const double a = -1.0 / (sign + axis.z);
    const double b = axis.x * axis.y * a;
    const Vec3 t = {1.0 + sign * axis.x * axis.x * a, sign * b, -sign * axis.x};
    const Vec3 u = {b, sign + axis.y * axis.y * a, -axis.y};
    const double sin_theta = std::sqrt((1.0 - cos_theta) * (1.0 + cos_theta));
    const double st_c = sin_theta * phi.cos_phi;
    const double st_s = sin_theta * phi.sin_phi;
    return {st_c * t.x + st_s * u.x + cos_theta * axis.x,
            st_c * t.y + st_s * u.y + cos_theta * axis.y,
            st_c * t.z + st_s * u.z + cos_theta * axis.z};
}

}  // namespace sssval::mc
