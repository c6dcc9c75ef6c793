// The tallies a comparison needs, from an MC result read back; see mc_tallies.h.
#include "compare/mc_tallies.h"

#include <cmath>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/fresnel.h"

namespace sssval {
namespace {

McTotal Total(const mc::Estimate& e) {
    return {e.mean, e.std_error};
}

// The total of the light that scattered at least once: no model describes the unscattered
// part (for a slab, the ballistic beam reflected at the bottom or transmitted, at r = 0),
// just as none describes the specular reflection. The standard errors are combined as if the
// two were independent (an approximation: their per-photon covariance is not recorded).
McTotal Scattered(const mc::Estimate& all, const mc::Estimate& unscattered) {
    return {all.mean - unscattered.mean, std::hypot(all.std_error, unscattered.std_error)};
}

// 1 - F_r at the first surface for the source's incidence angle: exact, where the MC's
// R_specular is an estimate in the random-boundary mode.
double EntryTransmittance(const mc::SimulationConfig& simulation) {
    const double n_ratio = simulation.stack.n_above / simulation.stack.layers.front().n;
    return 1.0 - FresnelReflectance(std::cos(simulation.source.polar_angle), n_ratio);
}

}  // namespace

McTallies McTalliesFromResult(const McResultFile& result, bool from_cache) {
    McTallies t;
    auto bins = [](const std::vector<McRadialBin>& in, std::vector<McBin>& total,
                   std::vector<McBin>& single, std::vector<McBin>& multiple) {
        for (const McRadialBin& b : in) {
            total.push_back({b.r_lo, b.r_hi, b.total.mean, b.total.std_error});
            single.push_back({b.r_lo, b.r_hi, b.single.mean, b.single.std_error});
            multiple.push_back({b.r_lo, b.r_hi, b.multiple.mean, b.multiple.std_error});
        }
    };
    bins(result.rd_bins, t.rd, t.rd_single, t.rd_multiple);
    bins(result.tt_bins, t.tt, t.tt_single, t.tt_multiple);
    t.rd_total = Scattered(result.rd, result.rd_unscattered);
    t.rd_single_total = Total(result.rd_single);
    t.rd_multiple_total = Total(result.rd_multiple);
    t.tt_total = Scattered(result.tt, result.tt_unscattered);
    t.tt_single_total = Total(result.tt_single);
    t.tt_multiple_total = Total(result.tt_multiple);
    t.entry_transmittance = EntryTransmittance(result.config.simulation);
    t.theta_i = result.config.simulation.source.polar_angle;
    if (result.config.simulation.tallies.xy_bins > 0 && !result.dir.empty())
        t.xy = LoadMcXyMap(result);
    t.photons = result.photons;
    t.seed = result.seed;
    t.wall_seconds = result.wall_seconds;
    t.config = nlohmann::json::parse(McConfigToJson(result.config).dump());
    const nlohmann::json& s = result.summary;
    t.version = (s.contains("version") && s["version"].is_string() ? s["version"].get<std::string>()
                                                                   : std::string("?")) +
                " (git " +
                (s.contains("git") && s["git"].is_string() ? s["git"].get<std::string>()
                                                           : std::string("?")) +
                ")";
    t.source = result.dir;
    t.from_cache = from_cache;
    return t;
}

McoReference McoReferenceFromFile(const std::string& path) {
    const McoData d = LoadMco(path);
    const MciRun& in = d.input;
    // Layers of identical optics are one homogeneous layer (their interfaces are index
    // matched and reflect nothing). Layers that differ have no model to compare with: every
    // model (diffusion/) is of one homogeneous half-space or slab, and a layer stack changes
    // the profile at every depth (e.g. a clear glass layer moves the source and adds its own
    // internal reflections), so such a comparison would measure the stack, not a model.
    MciLayer l = in.layers.at(0);
    for (std::size_t i = 1; i < in.layers.size(); ++i) {
        const MciLayer& next = in.layers[i];
        if (next.n != l.n || next.mua != l.mua || next.mus != l.mus || next.g != l.g)
            throw BadInput(
                path + ": layer " + std::to_string(i + 1) + " of " +
                std::to_string(in.layers.size()) +
                " differs from layer 1 (n, mua, mus or g): a layered medium is not supported "
                "as a reference, since every model is of one homogeneous layer");
        l.d += next.d;
    }
    McoReference ref;
    OpticalParams& p = ref.medium;
    p.sigma_a = l.mua / 10.0;  // cm^-1 -> mm^-1
    p.sigma_s = l.mus / 10.0;
    p.g = l.g;
    p.eta = l.n / in.n_above;
    const double transport_depth = l.d * (l.mua + l.mus * (1.0 - l.g));
    if (transport_depth > 1000.0) {
        p.thickness = kInfinity;
    } else {
        p.thickness = l.d * 10.0;
        p.eta_below = l.n / in.n_below;
    }
    try {
        p.Validate();
    } catch (const BadInput& e) {
        throw BadInput(path + ": the medium of InParm: " + e.what());
    }
    McTallies& t = ref.tallies;
    const double dr = in.dr_cm * 10.0;  // mm
    for (int ir = 0; ir + 1 < in.nr; ++ir) {
        t.rd.push_back({ir * dr, (ir + 1) * dr, d.rd_r[ir] / 100.0, 0.0});  // cm^-2 -> mm^-2
        if (!p.IsSemiInfinite()) t.tt.push_back({ir * dr, (ir + 1) * dr, d.tt_r[ir] / 100.0, 0.0});
    }
    t.rd_total = {d.rd, 0.0};
    if (!p.IsSemiInfinite()) t.tt_total = {d.tt, 0.0};
    // MCML's launch: normal incidence, Rsp = the Fresnel reflection of the first surface.
    t.entry_transmittance = 1.0 - FresnelReflectance(1.0, in.n_above / l.n);
    t.photons = in.photons;
    t.config = {{"mco", path},
                {"photons", in.photons},
                {"dr_cm", in.dr_cm},
                {"nr", in.nr},
                {"layer_cm", {{"n", l.n}, {"mua", l.mua}, {"mus", l.mus}, {"g", l.g}, {"d", l.d}}},
                {"n_above", in.n_above},
                {"n_below", in.n_below}};
    t.version = "MCML output " + d.version;
    t.source = path;
    return ref;
}

}  // namespace sssval
