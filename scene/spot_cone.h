#pragma once
// The cone of a spot light (docs/rendering.md#spot-lights): a point light whose intensity in the
// direction w (unit, from the light) is I c(w), with I in W sr^-1 on the axis a and
//   c = 1                          for cos theta >= cos theta_s   (theta = angle(w, a))
//   c = smoothstep(t), t = (cos theta - cos theta_w) / (cos theta_s - cos theta_w)
//                                   for cos theta_w < cos theta < cos theta_s
//   c = 0                          for cos theta <= cos theta_w,
// smoothstep(t) = t^2 (3 - 2 t), theta_s the falloff start and theta_w the cone's total width
// (half-angles from the axis, 0 <= theta_s <= theta_w <= 180 degrees, theta_w > 0): pbrt-v4's
// SpotLight::Falloff, a ramp smooth in cos theta. Its power is exact in closed form:
//   Phi = I 2 pi [(1 - cos theta_s) + (cos theta_s - cos theta_w) / 2]
// (the smoothstep ramp integrates to half its width in cos theta).
//
// A point light is the cone of every direction: SpotCone::Point() gives c = 1 exactly, so that
// both renderers treat point and spot lights with one code path, and a spot whose cone holds
// every lit point renders bitwise as the point light.

#include "core/vec3.h"
#include "scene/scene.h"

namespace sssval::scene {

class SpotCone {
  public:
    /// \brief c = 1 in every direction (a point light).
    static SpotCone Point() { return SpotCone(); }
    /// \brief The cone of a spot light (Light::Kind::kSpot: direction, cone_half_angle_deg,
    ///        falloff_start_deg); any other light kind gives Point().
    static SpotCone Of(const Light& light);
    /// \brief The cone about the unit axis `axis` with half-angles in degrees
    ///        (0 <= falloff_start_deg <= cone_half_angle_deg <= 180, cone_half_angle_deg > 0:
    ///        the scene reader's range; not checked here).
    static SpotCone FromDegrees(const Vec3& axis, double cone_half_angle_deg,
                                double falloff_start_deg);

    /// \brief c(w) in [0, 1] for the unit direction w from the light.
    double Factor(const Vec3& w) const { return FactorOfCos(Dot(w, axis_)); }
    /// \brief c as a function of cos theta (theta from the axis).
    double FactorOfCos(double cos_theta) const;
    /// \brief The cone's effective solid angle Phi / I = integral of c over the sphere (sr).
    double SolidAngle() const;

    double CosWidth() const { return cos_width_; }
    double CosStart() const { return cos_start_; }

  private:
    SpotCone() = default;
    Vec3 axis_{0.0, 0.0, 1.0};
    // The point light's cone: every cos theta >= -1 > cos_start_, so c = 1 exactly.
    double cos_width_ = -3.0;
    double cos_start_ = -2.0;
    double ramp_ = 1.0;         ///< cos theta_s - cos theta_w, computed without cancellation
    double below_start_ = 0.0;  ///< 1 - cos theta_s, likewise
};

}  // namespace sssval::scene
