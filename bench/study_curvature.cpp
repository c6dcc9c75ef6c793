// Curvature study (issue 8, section 3): Rd of a sphere of radius R = 2, 5, 20 mfp against the
// flat half-space, same medium (albedo 0.99, g = 0, eta = 1.3, mu_t = 1 / mm: 1 mfp = 1 mm),
// a pencil beam at normal incidence entering at the top of the sphere; the distance is the
// Euclidean (chord) distance s from the entry point. Not a benchmark: prints a table.
//
// From the kernel's radial tally to chord distance: an exit on the upper hemisphere (the top
// port of MeshGeometry with up = -z) at projected radius rho lies at height
// z = R - sqrt(R^2 - rho^2), chord s = sqrt(rho^2 + z^2) = sqrt(2 R z), monotone in rho; and the
// sphere's area between two chords s1 < s2 is 2 pi R (z2 - z1) = pi (s2^2 - s1^2) (Archimedes'
// cap area), the same as a flat annulus, so Rd per unit surface area at chord s compares
// directly with the flat Rd(r) at r = s. Each ratio sums the 0.01 mm bins of a +-10 % chord
// window; its error treats the two runs as independent (they share the seed, so the true error
// of the ratio is smaller). The default icosphere (9,680 triangles) is fine enough here: its
// facets (0.1, 0.25, 1 mm for R = 2, 5, 20) are below the mfp, and at R = 20 a 81,920-triangle
// sphere and a rotated one gave the same ratios within the noise. (A far larger sphere of the
// same tessellation is not a sphere for the light: at R = 1000 its facets are 50 mm wide, and a
// beam at a vertex sees a cone of 1.8 degree slope, +1.8 % in total Rd.)
//
// Run: build-dir/bench/study_curvature [photons per case, default 400000]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "mc/layer_geometry.h"
#include "mc/photon_record.h"
#include "mc/results.h"
#include "mc/simulation.h"
#include "mc/transport.h"
#include "scene/mesh_geometry.h"
#include "scene/procedural.h"

using namespace sssval;
using namespace sssval::mc;

namespace {

// Photons [0, count) on two threads, each tallying its half (exact merge).
template <class G>
Tally Run(const G& geometry, const SimulationConfig& config, std::uint64_t count) {
    const PreparedSource source(config.source);
    const TallyLayout layout = LayoutFor(config.tallies, geometry.Regions());
    const TransportControls controls{config.roulette.threshold, config.roulette.survival,
                                     config.max_steps};
    std::vector<Tally> parts(2, Tally(layout));
    auto work = [&](int part) {
        PhotonRecord record(layout, config.tallies);
        for (std::uint64_t p = static_cast<std::uint64_t>(part); p < count; p += 2) {
            PhotonRng source_rng(config.seed, p, kSourceStreamBlock);
            const Entry entry = SampleSourceEntry(source, source_rng);
            EventRng rng(config.seed, p);
            record.Finish(parts[static_cast<std::size_t>(part)],
                          TracePhoton<true, true>(geometry, controls, entry, rng, record));
        }
    };
    std::thread other(work, 1);
    work(0);
    other.join();
    parts[0].Merge(parts[1]);
    return parts[0];
}

}  // namespace

int main(int argc, char** argv) {
    const std::uint64_t photons = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 400000;
    SimulationConfig config;
    config.stack.layers = {Layer{0.01, 0.99, 0.0, 1.3, kInfinity}};
    config.tallies.radial = {30.0, 3000};  // 0.01 mm bins in rho
    config.Validate();
    const Results flat = Summarize(Run(LayerGeometry(config.stack), config, photons), config);
    const std::vector<double> chords = {0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0};
    const double pi = 3.14159265358979323846;
    std::printf("photons per case: %llu; flat half-space Rd = %.4f +- %.4f\n",
                static_cast<unsigned long long>(photons), flat.rd_total.mean,
                flat.rd_total.std_error);
    for (const double radius : {2.0, 5.0, 20.0}) {
        scene::Shape s;
        s.kind = scene::Shape::Kind::kSphere;
        s.radius = radius;
        scene::Transform t;
        t.translate = {0.0, 0.0, radius};
        Medium m;
        m.sigma_a = 0.01;
        m.sigma_s = 0.99;
        m.n = 1.3;
        const scene::MeshGeometry sphere(scene::BuildShape(s, t), m, {0.0, 0.0, -1.0});
        const Results r = Summarize(Run(sphere, config, photons), config);
        std::printf(
            "R = %4.0f mfp: Rd (upper hemisphere) = %.4f +- %.4f, Tt (lower) = %.4f +- "
            "%.4f, absorbed = %.4f\n",
            radius, r.rd_total.mean, r.rd_total.std_error, r.tt_total.mean, r.tt_total.std_error,
            r.absorbed.mean);
        for (const double chord : chords) {
            if (chord > std::sqrt(2.0) * radius * 0.95) continue;
            // The chord window [s lo, s hi] = chord * (1 -+ 10 %), mapped to rho and summed
            // over the rho bins inside it (weight per bin = Rd(rho) x annulus area).
            const double s_lo = 0.9 * chord, s_hi = 1.1 * chord;
            auto rho_of = [&](double chord_s) {  // z = s^2 / (2R), rho^2 = s^2 - z^2
                const double z = chord_s * chord_s / (2.0 * radius);
                return std::sqrt(chord_s * chord_s - z * z);
            };
            const double rho_lo = rho_of(s_lo), rho_hi = rho_of(s_hi);
            double w_sphere = 0.0, var_sphere = 0.0, w_flat = 0.0, var_flat = 0.0;
            for (std::size_t i = 0; i < r.rd.size(); ++i) {
                const double mid = 0.5 * (r.r_lo[i] + r.r_hi[i]);
                const double area = pi * (r.r_hi[i] * r.r_hi[i] - r.r_lo[i] * r.r_lo[i]);
                if (mid >= rho_lo && mid < rho_hi) {
                    w_sphere += r.rd[i].mean * area;
                    var_sphere += std::pow(r.rd[i].std_error * area, 2);  // bins ~independent
                }
                if (mid >= s_lo && mid < s_hi) {
                    w_flat += flat.rd[i].mean * area;
                    var_flat += std::pow(flat.rd[i].std_error * area, 2);
                }
            }
            const double ratio = w_sphere / w_flat;
            const double ratio_error = ratio * std::sqrt(var_sphere / (w_sphere * w_sphere) +
                                                         var_flat / (w_flat * w_flat));
            std::printf(
                "   s = %4.2f mfp: Rd_sphere / Rd_flat = %.3f +- %.3f (Rd_flat = %.4g mm^-2)\n",
                chord, ratio, ratio_error, w_flat / (pi * (s_hi * s_hi - s_lo * s_lo)));
        }
    }
    return 0;
}
