#pragma once
// Direction sampling shared by the renderers: an orthonormal basis around a normal and the
// cosine-weighted hemisphere.

#include <cmath>
#include <numbers>

#include "core/vec3.h"

namespace sssval::render {

/// \brief A direction about unit n with density cos(theta) / pi (Malley's method: a uniform
/// point of the unit disc lifted to the hemisphere); u1, u2 uniform in [0, 1).
inline Vec3 CosineHemisphere(const Vec3& n, double u1, double u2) {
    const double r = std::sqrt(u1);
    const double phi = 2.0 * std::numbers::pi * u2;
    Vec3 s, t;
    OrthonormalBasis(n, s, t);
    const double z = std::sqrt(1.0 - u1 > 0.0 ? 1.0 - u1 : 0.0);
    return (r * std::cos(phi)) * s + (r * std::sin(phi)) * t + z * n;
}

}  // namespace sssval::render
