#pragma once
// Point, spot and directional lights in the MC renderer (docs/rendering.md#25-delta-lights): a
// camera path cannot reach a delta light through a smooth dielectric boundary by sampling, so it is
// reached by next-event estimation through the boundary, deterministically.
//
// At every scattering event v of a camera path inside a translucent object (the MC kernel's
// Collision hook, mc/transport.h), for every delta light and every plane of the object's faces
// (coplanar triangles grouped) that the light can lie above (the others give no beam: skipped
// from a per-light list; a plane's triangles found through its grid when it has many;
// docs/rendering.md#26-area-lights-from-inside), the unique refracted ray from the light
// through that plane to v is constructed:
//   directional light (travels along w): the refracted direction d_T is the same for every point
//     of the plane (Snell's law on a constant normal); trace from v along -d_T;
//   point or spot light at L: the refraction point x on the plane solves Snell's law in the plane
//   of
//     incidence (L, v and the normal): a 1-D root find, monotone, so the root is unique.
// The contribution counts only if the ray from v along -d_T leaves the object first through a
// face of that plane (the segment v-x stays inside: the object's own Embree scene, the faces it
// leaves through) and x sees the light (the scene's shadow ray). Its value, per unit of the
// camera path's weight, in the renderer's units (radiance / n^2 inside a medium of index n):
//   E_perp(v) exp(-sigma_t |v - x|) p_HG(d_T . (-incident)) / eta^2,
// E_perp the light's irradiance across the refracted beam at v (RefractedBeam::spread), p_HG per
// steradian. Every path with >= 1 volume vertex is the sum over its vertices of these terms, so
// the estimator is unbiased (docs/rendering.md#25-delta-lights says why and how it is checked).
// Light reflected inside (Fresnel or total) between its entry and v: chains of mirror planes
// drawn with Russian roulette from the camera path's own stream (kReflectionStreamBlock),
// unfolded into v's mirror image so that the same construction applies (unbiased; the
// docs say why). Reproducibility is the camera path's.
//
// A spot light is a point light whose intensity is times the cone factor of the direction from
// the light to x (scene/spot_cone.h). Every shadow ray stops at surfaces and at area lights
// (emitters are opaque: RenderScene::Occluded). At an opaque Lambert surface point, delta lights
// are a shadow ray each (LambertIrradiance).

#include <cstdint>
#include <optional>
#include <vector>

#include "core/vec3.h"
#include "mc/rng.h"
#include "render/render_scene.h"
#include "scene/spot_cone.h"

namespace sssval::render {

/// The most face planes a quad or disc light may lie above, in any translucent object, for the
/// area lights to be reached from inside by default (DeltaLights; the measurements in
/// docs/rendering.md#26-area-lights-from-inside).
inline constexpr std::size_t kAutoInsidePlanes = 1;

/// First block of a camera path's stream for the reflection chains (InScattered): after the
/// kernel's (0, 1, ...) and the outside stream's (mc::kSourceStreamBlock, ...), far from both.
inline constexpr std::uint64_t kReflectionStreamBlock =
    mc::kSourceStreamBlock + (std::uint64_t{1} << 62);

/// The light of one delta light refracted through one plane to a point inside.
struct RefractedBeam {
    Vec3 entry;          ///< the refraction point x on the plane
    Vec3 direction;      ///< the light's direction inside, unit (from x towards v)
    double inside = 0;   ///< |v - x| (mm)
    double cos_i = 0;    ///< incidence cosine outside
    double cos_t = 0;    ///< refraction cosine inside
    double outside = 0;  ///< point light: |x - L| (mm); directional: 0
    /// E_perp(v) per unit irradiance E (directional) or intensity I (point), without the
    /// attenuation inside: T_F cos_i / cos_t for a directional light; for a point light
    /// T_F cos_i (r / rho) / (l_o^2 cos_t drho/dr) (docs/rendering.md#25-delta-lights).
    double spread = 0;
};

/// \brief A directional light travelling along `w` (unit) refracted into a medium of relative
///        index eta through a plane of outward normal n; nullopt when the plane faces away.
///        `entry` and `inside` are left 0 (they depend on v).
std::optional<RefractedBeam> RefractDirectional(const Vec3& w, const Vec3& n, double eta);

/// \brief A point light at L refracted through the plane {x : n . x = offset} (n outward) to
///        v inside; nullopt when L is not strictly outside or v not strictly inside the plane.
std::optional<RefractedBeam> RefractPoint(const Vec3& light, const Vec3& v, const Vec3& n,
                                          double offset, double eta);

class DeltaLights {
  public:
    /// \brief The scene's point, spot and directional lights, and the face planes of every
    ///        translucent object (nothing when the scene has no delta light).
    /// \param planar_lights also reach the quad and disc lights from inside (InScattered); nullopt:
    ///        when it pays, i.e. every translucent object has at most kAutoInsidePlanes face
    ///        planes that some quad or disc light can lie above (the cost per scattering event
    ///        grows with them; docs/rendering.md#26-area-lights-from-inside)
    /// \param shortcuts visit per light only the planes it can lie above, and find a point's
    ///        triangle of a plane through the plane's grid
    ///        (docs/rendering.md#26-area-lights-from-inside); false visits every plane and every
    ///        triangle, the same results bitwise, slower (for tests)
    explicit DeltaLights(const RenderScene& scene, std::optional<bool> planar_lights = false,
                         bool shortcuts = true);

    /// \brief Whether the quad and disc lights are reached from inside (see the constructor).
    bool AreaLightsFromInside() const { return !planar_.empty(); }

    /// No delta light and no quad or disc light: nothing to do at a scattering event.
    bool Empty() const { return lights_.empty() && planar_.empty(); }
    /// \brief Whether area light i (an index of RenderScene::Lights()) is reached from every
    ///        scattering event inside a medium by InScattered (a quad or a disc): a camera path
    ///        that leaves a medium after scattering must not count it again when it hits it.
    bool CoversAreaLight(int i) const {
        for (const int j : planar_)
            if (j == i) return true;
        return false;
    }

    /// \brief Light of every delta light scattered at v (inside object `object`) towards
    ///        -incident (the camera path arrives along `incident`), per unit weight, in every
    ///        channel (one geometric construction and one draw of reflection chains for all
    ///        three: the channels differ only in the light's power, the attenuation and the phase
    ///        function): out[0] entered through faces in front of the camera, out[1] behind
    ///        (CameraModel::IsFront). `rays` counts the rays traced.
    /// \param rng the path's own stream (the choice of reflection chains)
    void InScattered(int object, const Vec3& v, const Vec3& incident, scene::Rgb out[2],
                     mc::PhotonRng& rng, std::uint64_t& rays) const;

    /// \brief Irradiance of the delta lights on an opaque surface point x of outward normal n,
    ///        per channel (shadow rays through every surface).
    scene::Rgb LambertIrradiance(const Vec3& x, const Vec3& n, std::uint64_t& rays) const;

  private:
    struct Plane {
        Vec3 normal;  ///< outward, unit
        double offset = 0;
        std::vector<std::uint32_t> triangles;
        Vec3 centre;        ///< of a sphere holding the plane's triangles
        double radius = 0;  ///< (a cheap test before the exact ones)
        /// A plane of many triangles: a grid of cells x cells over their extent in the plane's
        /// axes (u, w), each cell listing the triangles that reach within `margin` of it
        /// (InGroupTriangle tests only those). Empty: test every triangle.
        Vec3 axis_u, axis_w;
        double min_u = 0, min_w = 0, cell = 0, margin = 0;
        int cells = 0;
        std::vector<std::uint32_t> cell_start;  ///< cells^2 + 1 offsets into cell_triangles
        std::vector<std::uint32_t> cell_triangles;
    };
    struct ObjectPlanes {
        std::vector<Plane> planes;
        std::vector<std::uint32_t> plane_of;  ///< per triangle
        /// [light of lights_][i]: the planes that light can lie strictly outside of, in
        /// increasing order (a point or spot light above the plane, a directional light's
        /// refracted beam; every plane without shortcuts). The others give it no beam.
        std::vector<std::vector<std::uint32_t>> lit;
        /// [i of planar_][j]: the same for the quad and disc lights (some point of the light
        /// above the plane, by its support function with a margin).
        std::vector<std::vector<std::uint32_t>> planar_lit;
        /// [light][plane]: the refracted beam of a directional light (nullopt: faces away)
        std::vector<std::vector<std::optional<RefractedBeam>>> beams;
        /// Every vertex on the inner side of every plane: a segment from inside to the boundary
        /// stays inside, so the exit query can be skipped (exactly).
        bool convex = false;
    };
    bool InGroupTriangle(int object, const Plane& plane, const Vec3& p) const;
    // `area`: the lights are points sampled on area lights (intensity L A in `intensity`, the
    // emitting side in `normal`; weighted by cos theta_y, and shadowed by other area lights).
    // `cones`: the spot cone of each light (nullptr: none, the area lights' points).
    // `lit`: per light, the planes to visit (ObjectPlanes::lit or planar_lit).
    void AddDirect(int object, const std::vector<scene::Light>& lights,
                   const std::vector<scene::SpotCone>* cones, bool area,
                   const std::vector<std::vector<std::uint32_t>>& lit, const Vec3& v,
                   const Vec3& incident, scene::Rgb out[2], std::uint64_t& rays) const;
    void AddChain(int object, const std::vector<scene::Light>& lights,
                  const std::vector<scene::SpotCone>* cones, bool area,
                  const std::vector<std::vector<std::uint32_t>>& lit, const Vec3& image,
                  const std::vector<std::uint32_t>& chain, double weight, const Vec3& incident,
                  scene::Rgb out[2], std::uint64_t& rays) const;
    static void BuildGrid(Plane& plane, const scene::TriangleMesh& mesh, double scale);
    void Add(int object, const Plane& plane, std::uint32_t plane_index, const RefractedBeam& beam,
             const Vec3& v, const Vec3& incident, const scene::Light& light,
             const scene::SpotCone& cone, bool area, const Vec3& to_light, double light_distance,
             scene::Rgb out[2], std::uint64_t& rays) const;

    const RenderScene& scene_;
    std::vector<scene::Light> lights_;
    std::vector<scene::SpotCone> cones_;  ///< per light of lights_ (SpotCone::Point() but spots)
    std::vector<int> planar_;  ///< the quad and disc lights (indices of RenderScene::Lights())
    std::vector<ObjectPlanes> objects_;  ///< per scene object (empty for opaque ones)
    /// One convex object and nothing else: no surface can shadow a point of its boundary
    /// facing the light, so shadow rays are skipped (exactly).
    bool alone_ = false;
};

}  // namespace sssval::render
