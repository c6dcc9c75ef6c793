#pragma once
// Direction sampling shared by the renderers: an orthonormal basis around a normal and the
// cosine-weighted hemisphere.

#include <cmath>
#include <numbers>

#include "mc/vec3.h"

namespace sssval::render {

/// \brief s, t such that (s, t, n) is a right-handed orthonormal basis, for unit n, without a
/// branch on a threshold [Duff et al. 2017, "Building an orthonormal basis, revisited", JCGT
/// 6(1), listing 3].
inline void OrthonormalBasis(const mc::Vec3& n, mc::Vec3& s, mc::Vec3& t) {
    const double sign = std::copysign(1.0, n.z);
    const double a = -1.0 / (sign + n.z);
    const double b = n.x * n.y * a;
    s = {1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x};
    t = {b, sign + n.y * n.y * a, -n.y};
}

/// \brief A direction about unit n with density cos(theta) / pi (Malley's method: a uniform
/// point of the unit disc lifted to the hemisphere); u1, u2 uniform in [0, 1).
inline mc::Vec3 CosineHemisphere(const mc::Vec3& n, double u1, double u2) {
    const double r = std::sqrt(u1);
    const double phi = 2.0 * std::numbers::pi * u2;
    mc::Vec3 s, t;
    OrthonormalBasis(n, s, t);
    const double z = std::sqrt(1.0 - u1 > 0.0 ? 1.0 - u1 : 0.0);
    return (r * std::cos(phi)) * s + (r * std::sin(phi)) * t + z * n;
}

}  // namespace sssval::render
