#include "scene/spot_cone.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sssval::scene {

SpotCone SpotCone::Of(const Light& light) {
    if (light.kind != Light::Kind::kSpot) return Point();
    return FromDegrees(light.direction, light.cone_half_angle_deg, light.falloff_start_deg);
}

SpotCone SpotCone::FromDegrees(const Vec3& axis, double cone_half_angle_deg,
                               double falloff_start_deg) {
    constexpr double kRad = std::numbers::pi / 180.0;
    const double w = cone_half_angle_deg * kRad, s = falloff_start_deg * kRad;
    SpotCone cone;
    cone.axis_ = axis;
    cone.cos_width_ = std::cos(w);
    cone.cos_start_ = std::cos(s);
    // cos s - cos w = 2 sin((w + s) / 2) sin((w - s) / 2): no cancellation for a narrow ramp
    // (w - s of a fraction of a degree), where the difference of the two cosines loses digits.
    cone.ramp_ = 2.0 * std::sin(0.5 * (w + s)) * std::sin(0.5 * (w - s));
    // 1 - cos s = 2 sin^2(s / 2), likewise.
    cone.below_start_ = 2.0 * std::sin(0.5 * s) * std::sin(0.5 * s);
    return cone;
}

double SpotCone::FactorOfCos(double cos_theta) const {
    if (cos_theta >= cos_start_) return 1.0;
    if (!(cos_theta > cos_width_)) return 0.0;  // also a hard edge (ramp 0)
    const double t = std::min(1.0, (cos_theta - cos_width_) / ramp_);
    return t * t * (3.0 - 2.0 * t);
}

double SpotCone::SolidAngle() const {
    if (cos_start_ < -1.0) return 4.0 * std::numbers::pi;  // a point light
    return 2.0 * std::numbers::pi * (below_start_ + 0.5 * ramp_);
}

}  // namespace sssval::scene
