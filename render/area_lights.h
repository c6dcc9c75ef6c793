#pragma once
// The area emitters of a scene (sphere, quad, disc; docs/rendering.md#2-mc-ground-truth): found by
// rays (a path that escapes towards a light) and sampled for next-event estimation from opaque
// surfaces. Intersections are analytic, in double; lights are not in the Embree scene.
//
// Emission: a sphere emits its radiance outward from every point; a quad and a disc from the
// side their normal points to (quad normal = normalize(edge_u x edge_v)), none from the back.
//
// Sampling, for a shading point x (pdfs in solid angle at x):
//   sphere  uniform in the cone of directions that sees it, pdf 1 / (2 pi (1 - cos theta_max))
//           [pbrt-v4 Sphere::Sample(ctx)]; x inside the sphere: no sample
//   quad    uniform in area, pdf d^2 / (A cos theta_l)
//   disc    uniform in area (concentric map), pdf d^2 / (A cos theta_l)
// One light is chosen uniformly per sample (probability 1 / number of lights).

#include <optional>
#include <vector>

#include "core/vec3.h"
#include "scene/scene.h"

namespace sssval::render {

struct LightHit {
    double distance;      ///< along the ray (mm)
    int light;            ///< index into the scene's area lights
    scene::Rgb radiance;  ///< emitted towards the ray's origin (zero from a back face)
};

/// A point sampled uniformly on the area of a quad or disc light.
struct EmitterPoint {
    Vec3 position;
    Vec3 normal;  ///< the emitting side (unit)
    double area;  ///< the light's area (mm^2): 1 / the point's density per unit area
    scene::Rgb radiance;
};

struct LightSample {
    Vec3 direction;   ///< unit, from the shading point towards the light
    double distance;  ///< to the sampled point (mm)
    double pdf;       ///< solid angle, including the choice of the light
    scene::Rgb radiance;
};

class AreaLights {
  public:
    /// \brief The scene's area lights (delta lights are skipped: render/delta_lights.h has them).
    explicit AreaLights(const std::vector<scene::Light>& lights);

    bool Empty() const { return lights_.empty(); }
    int Count() const { return static_cast<int>(lights_.size()); }

    /// \brief The nearest light along the ray within max_distance, if any.
    std::optional<LightHit> Intersect(const Vec3& origin, const Vec3& direction,
                                      double max_distance) const;

    /// \brief A direction from x towards a light; `choice`, u1, u2 uniform in [0, 1).
    std::optional<LightSample> Sample(const Vec3& x, double choice, double u1, double u2) const;

    /// \brief Whether light i is a quad or a disc (SamplePoint applies).
    bool IsPlanar(int i) const;
    /// \brief A point uniform in the area of quad or disc light i (u1, u2 uniform in [0, 1),
    ///        the same maps as Sample).
    EmitterPoint SamplePoint(int i, double u1, double u2) const;
    /// \brief The largest n . y over the points y of quad or disc light i (its support function
    ///        in direction n, mm): a plane {x : n . x = c} with c above it has the whole light on
    ///        its inner side (render/delta_lights.h culls such planes). Rounded as computed.
    double Support(int i, const Vec3& n) const;

  private:
    struct Emitter {
        scene::Light light;
        Vec3 normal;  ///< quad, disc: emitting side (unit)
        double area = 0.0;
    };
    static Vec3 PointOn(const Emitter& e, double u1, double u2);
    std::vector<Emitter> lights_;
};

}  // namespace sssval::render
