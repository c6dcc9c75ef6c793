#include "render/illumination_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "core/parallel_loop.h"
#include "render/surface_irradiance.h"

namespace sssval::render {
namespace {

// R2 sequence constants: 1 / phi_2 and 1 / phi_2^2, phi_2 the plastic number [Roberts 2018].
constexpr double kR2A = 0.7548776662466927;
constexpr double kR2B = 0.5698402909980532;
/// Block of the per-triangle rotation streams (far from the irradiance streams' blocks).
constexpr std::uint64_t kPlacementBlock = std::uint64_t{1} << 62;

double Fraction(double v) {
    return v - std::floor(v);
}

}  // namespace

IlluminationMap BuildIlluminationMap(const RenderScene& scene, int object,
                                     const IlluminationMapOptions& options) {
    if (!(options.spacing > 0.0) || !std::isfinite(options.spacing))
        throw BadParameter("sample-spacing", "must give a spacing > 0");
    if (!scene.IsTranslucent(object))
        throw BadInput("illumination map: the object is not translucent");
    const double eta = scene.Scene().objects[static_cast<std::size_t>(object)].translucent->Eta();
    const scene::TriangleMesh& mesh = scene.Surfaces().Mesh(object);

    IlluminationMap map;
    std::vector<double> cumulative(mesh.triangles.size() + 1, 0.0);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        const Vec3 e1 = mesh.vertices[tri[1]] - mesh.vertices[tri[0]];
        const Vec3 e2 = mesh.vertices[tri[2]] - mesh.vertices[tri[0]];
        cumulative[t + 1] = cumulative[t] + 0.5 * Length(Cross(e1, e2));
    }
    map.total_area = cumulative.back();
    const double wanted = std::ceil(map.total_area / (options.spacing * options.spacing));
    if (!(wanted <= static_cast<double>(options.max_points)))
        throw BadParameter("sample-spacing", std::to_string(wanted) +
                                                 " points would exceed the limit of " +
                                                 std::to_string(options.max_points));
    const std::uint64_t n = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(wanted));
    const double a = map.total_area / static_cast<double>(n);

    // Positions and normals, serially (cheap); triangle order fixes the point order.
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto first = static_cast<std::uint64_t>(std::llround(cumulative[t] / a));
        const auto last = static_cast<std::uint64_t>(std::llround(cumulative[t + 1] / a));
        if (last <= first) continue;
        mc::PhotonRng rotation(options.seed, t, kPlacementBlock);
        const double r1 = rotation.Uniform(), r2 = rotation.Uniform();
        const auto& tri = mesh.triangles[t];
        const Vec3 &v0 = mesh.vertices[tri[0]], &v1 = mesh.vertices[tri[1]],
                   &v2 = mesh.vertices[tri[2]];
        const Vec3 normal = scene.Surfaces().Normal(object, static_cast<std::uint32_t>(t));
        for (std::uint64_t k = 0; k < last - first; ++k) {
            const double u1 = Fraction(r1 + kR2A * static_cast<double>(k + 1));
            const double u2 = Fraction(r2 + kR2B * static_cast<double>(k + 1));
            const double s = std::sqrt(u1);
            const double b0 = 1.0 - s, b1 = u2 * s;
            IlluminationPoint p;
            p.position = b0 * v0 + b1 * v1 + (1.0 - b0 - b1) * v2;
            p.normal = normal;
            p.area = a;
            p.front = scene.Camera().IsFront(p.position, normal);
            map.points.push_back(p);
        }
    }

    // Irradiance, in parallel: point i draws only from stream (seed, i).
    const unsigned workers = ParallelWorkers(options.threads, map.points.size());
    std::vector<std::uint64_t> rays(workers, 0);
    std::vector<scene::Rgb> incident_cos(map.points.size());
    ParallelItems(map.points.size(), workers, [&](unsigned id, std::size_t i) {
        IlluminationPoint& p = map.points[i];
        mc::PhotonRng rng(options.seed, i, 0);
        const SurfaceIrradiance e = IrradianceAt(scene, p.position, p.normal, eta,
                                                 options.irradiance_samples, rng, rays[id]);
        p.irradiance = e.transmitted;
        incident_cos[i] = e.incident_cos;
        for (int c = 0; c < 3; ++c) {
            const double length = Length(e.refracted[c]);
            p.direction[c] = length > 0.0 ? (1.0 / length) * e.refracted[c] : -p.normal;
        }
    });
    for (std::uint64_t r : rays) map.rays += r;
    // Serially, in point order: the sums are the same for any thread count.
    for (std::size_t i = 0; i < map.points.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            map.transmitted_power[c] += map.points[i].area * map.points[i].irradiance[c];
            map.incident_cos_power[c] += map.points[i].area * incident_cos[i][c];
        }
    return map;
}

std::optional<double> TypicalIncidenceDeg(const IlluminationMap& map, int c) {
    const double power = map.transmitted_power[static_cast<std::size_t>(c)];
    if (!(power > 0.0)) return std::nullopt;
    // K_c <= E_t,c at every point; the clamp only absorbs rounding.
    const double cos_theta =
        std::clamp(map.incident_cos_power[static_cast<std::size_t>(c)] / power, 0.0, 1.0);
    return std::acos(cos_theta) * (180.0 / std::numbers::pi);
}

}  // namespace sssval::render
