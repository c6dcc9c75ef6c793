#pragma once
// The illumination map of the diffusion pipeline (docs/rendering.md#3-diffusion-pipeline; thesis
// ch. 5): area-uniform points on the surface of one translucent object, each with its position,
// outward normal, area A_i = total area / N, front/back tag (camera_model.h's rule) and the
// Fresnel-transmitted irradiance E_t from every light (surface_irradiance.h).
//
// Placement, stratified and deterministic: the target number of points is
// N ~ total area / spacing^2; triangle t (in mesh order) receives
//   n_t = round(C_{t+1} / a) - round(C_t / a),   C_t = the area of the triangles before t,
// a = total area / N (so sum n_t = N exactly and each triangle gets its share within one
// point), placed at the first n_t points of the 2-D R2 low-discrepancy sequence [Roberts 2018,
// "The unreasonable effectiveness of quasirandom sequences"], shifted by a per-triangle
// Cranley-Patterson rotation from Philox (key: seed, triangle), and mapped to the triangle
// area-preservingly (b0 = 1 - sqrt(u1), b1 = u2 sqrt(u1); [Shirley & Chiu 1997 / pbrt-v4
// SampleUniformTriangle]). Within a triangle the points are then spaced almost evenly.
// Irradiance samples of point i draw from the Philox stream keyed by (seed, i): the map is
// bitwise the same for any thread count.
//
// Each point also carries, per channel, the irradiance-weighted mean refracted direction of the
// light that entered there, F_c / |F_c| (surface_irradiance.h): what a directional layer (dirpole)
// takes as the incident direction (docs/rendering.md#directional-layers-dirpole). Exact for one
// directional light; for several lights or an environment the mean stands for the distribution.
//
// The map also sums, per channel, the power it lets in and that power's cosine moment over the
// incidence angles outside (surface_irradiance.h's K_c), over all its points in point order
// (the same for any thread count): the object's typical incidence
//   cos theta_c = sum_i A_i K_c,i / sum_i A_i E_t,c,i
// (docs/formulas.md#the-typical-incidence-of-a-rendered-layer), by which cli/ chooses a layer's
// "model": "auto" before it renders with this same map. Nothing else reads these sums.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/errors.h"
#include "render/render_scene.h"

namespace sssval::render {

struct IlluminationPoint {
    Vec3 position;
    Vec3 normal;  ///< outward, unit
    double area = 0.0;
    bool front = false;
    std::array<double, 3> irradiance{};  ///< E_t (W mm^-2) per channel
    /// Per channel, the E_t-weighted mean refracted direction (unit, into the medium); the
    /// refracted normal -normal where no light of that channel entered.
    std::array<Vec3, 3> direction{};
};

struct IlluminationMapOptions {
    double spacing = 0.1;         ///< mm between points (N = area / spacing^2), > 0
    int irradiance_samples = 64;  ///< per point, per area light set and environment
    std::uint64_t seed = 1;
    int threads = 0;  ///< 0 = all cores
    std::uint64_t max_points = 20'000'000;
};

struct IlluminationMap {
    std::vector<IlluminationPoint> points;
    double total_area = 0.0;
    std::uint64_t rays = 0;
    /// Per channel, sum_i A_i E_t,c,i (W): the power transmitted into the object.
    std::array<double, 3> transmitted_power{};
    /// Per channel, sum_i A_i K_c,i (W): that power times cos theta_i, summed.
    std::array<double, 3> incident_cos_power{};
};

/// \brief The typical incidence of channel c's light on the map, in degrees in [0, 90]:
///        arccos(incident_cos_power[c] / transmitted_power[c]); nullopt when no light of
///        channel c entered (docs/formulas.md#the-typical-incidence-of-a-rendered-layer).
std::optional<double> TypicalIncidenceDeg(const IlluminationMap& map, int c);

/// \brief The map of scene object `object` (a translucent object of the scene).
/// \throw BadInput for a spacing that is not > 0, or more than max_points points
///        (the message names --sample-spacing)
IlluminationMap BuildIlluminationMap(const RenderScene& scene, int object,
                                     const IlluminationMapOptions& options);

}  // namespace sssval::render
