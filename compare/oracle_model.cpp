// The oracle profile (oracle_model.h).
#include "compare/oracle_model.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include "core/errors.h"
#include "core/format.h"
#include "diffusion/external/table_model.h"

namespace sssval {
namespace {

// One node of the oracle's table: consecutive bins merged into one annulus.
struct Node {
    double r_lo = 0.0, r_hi = 0.0;
    double mean = 0.0, std_error = 0.0;  // area-weighted over the merged bins
    double Rms() const { return std::sqrt(0.5 * (r_lo * r_lo + r_hi * r_hi)); }
};

// The bins from the first outward, consecutive bins merged until each node's relative
// standard error is <= kOracleMaxRelStdError (narrow bins near the source hold few photons);
// ends where the rest cannot reach it.
std::vector<Node> MergedNodes(const std::vector<McBin>& bins) {
    std::vector<Node> nodes;
    size_t i = 0;
    while (i < bins.size()) {
        double area = 0.0, sum = 0.0, variance = 0.0;
        Node node;
        node.r_lo = bins[i].r_lo;
        bool resolved = false;
        for (; i < bins.size() && !resolved; ++i) {
            const double a = bins[i].Area();
            area += a;
            sum += a * bins[i].mean;
            variance += a * a * bins[i].std_error * bins[i].std_error;
            node.r_hi = bins[i].r_hi;
            resolved = sum > 0.0 && std::sqrt(variance) <= kOracleMaxRelStdError * sum;
        }
        if (!resolved) break;
        node.mean = sum / area;
        node.std_error = std::sqrt(variance) / area;
        nodes.push_back(node);
    }
    return nodes;
}

}  // namespace

std::unique_ptr<Profile> MakeOracleProfile(const OpticalParams& medium, const McTallies& mc,
                                           const std::string& label) {
    // R and T share the table's radii: merge the bins by R's noise, then take T over the same
    // annuli (a slab's T is as smooth, and its bins are as wide).
    const std::vector<McBin>& rd = mc.Reflectance(McTally::kMultiple);
    const std::vector<McBin>& tt = mc.Transmittance(McTally::kMultiple);
    const bool slab = !medium.IsSemiInfinite() && !tt.empty();
    const std::vector<Node> nodes = MergedNodes(rd);
    if (nodes.size() < 2)
        throw BadInput(label + ": the Monte Carlo resolves " + std::to_string(nodes.size()) +
                       " radial annuli to " + FormatSignificant(kOracleMaxRelStdError, 2) +
                       " relative error; run more photons");
    // Per incident photon (the MC) to per entered photon (a model).
    const double entered = mc.entry_transmittance;
    auto table = std::make_shared<ProfileTable>();
    table->path = label;
    table->source = "Monte Carlo, multiply scattered light";
    table->part = LightPart::kMultiple;
    TableChannel channel;
    channel.medium = medium;
    size_t bin = 0;
    // R's annuli are narrow near the source, where a thick slab's T is spread thin: an annulus
    // without a transmitted photon joins the next ones until one has, and they all take the mean
    // T of their union (T is smooth there: the slab's thickness is its scale). What is left
    // without a photon at the end ends the table (ln T is undefined).
    std::size_t pending = 0;  // annuli waiting for T
    double pending_t = 0.0, pending_area = 0.0;
    for (const Node& node : nodes) {
        double t_sum = 0.0, area = 0.0;
        for (; slab && bin < tt.size() && tt[bin].r_hi <= node.r_hi; ++bin) {
            t_sum += tt[bin].Area() * tt[bin].mean;
            area += tt[bin].Area();
        }
        channel.r.push_back(node.Rms());
        channel.reflectance.push_back(node.mean / entered);
        if (!slab) continue;
        ++pending;
        pending_t += t_sum;
        pending_area += area;
        if (!(pending_t > 0.0)) continue;
        for (; pending > 0; --pending)
            channel.transmittance.push_back(pending_t / pending_area / entered);
        pending_t = pending_area = 0.0;
    }
    if (slab) {
        channel.r.resize(channel.transmittance.size());
        channel.reflectance.resize(channel.transmittance.size());
    }
    if (channel.r.size() < 2)
        throw BadInput(label +
                       ": the Monte Carlo's T(r) is 0 near the source; "
                       "run more photons");
    channel.total_reflectance = mc.ReflectanceTotal(McTally::kMultiple).mean / entered;
    if (slab)
        channel.total_transmittance = mc.TransmittanceTotal(McTally::kMultiple).mean / entered;
    table->channels.push_back(std::move(channel));
    table->medium_lines.push_back(0);
    return MakeTableProfile(std::move(table), medium);
}

ModelInfo OracleModelInfo(const std::string& name, McReferenceProvider provider,
                          const McReferenceSettings& settings) {
    ModelInfo info;
    info.name = name;
    info.title = "oracle: the Monte Carlo's own R(r) of the flat medium (" +
                 std::to_string(settings.photons) + " photons, seed " +
                 std::to_string(settings.seed) + ")";
    info.part = LightPart::kMultiple;
    info.handles_slab = true;
    info.origin = "oracle";
    // The MC's results are fixed by its configuration and sources (the latter are in every
    // render cache key already).
    info.content_key = "oracle photons=" + std::to_string(settings.photons) +
                       " seed=" + std::to_string(settings.seed) +
                       " bins=" + std::to_string(settings.bins) +
                       " log=" + std::to_string(settings.log_bins) +
                       " r=" + FormatSignificant(settings.r_min_mfp, 17) + "," +
                       FormatSignificant(settings.r_max_mfp, 17);
    info.make = [provider = std::move(provider), settings, name](const OpticalParams& medium,
                                                                 const ModelOptions&) {
        medium.Validate();
        const std::string label = name + " for " + medium.Describe();
        return MakeOracleProfile(medium, provider(medium, settings, label), label);
    };
    return info;
}

}  // namespace sssval
