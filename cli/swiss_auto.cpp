#include "cli/swiss_auto.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

#include "core/errors.h"
#include "core/format.h"
#include "diffusion/profile.h"

namespace sssval::cli {
namespace {

constexpr const char* kMetric = "l1";
constexpr const char* kLight = "multiple";
constexpr const char* kChannels[3] = {"R", "G", "B"};

// One row over the three channels.
struct RowOverChannels {
    std::string row;
    bool validated = true;
    double worst = 0.0;  ///< worst over the channels (when validated)
    double cost = 0.0;   ///< largest ns per evaluation over the channels
    std::string note;    ///< why not validated
};

std::string Show(double x) {
    return FormatSignificant(x, 3);
}

// Whether a row of the table is one registry model a layer can render with.
bool Renderable(const std::string& row, bool slab) {
    const ModelInfo* info = FindModel(row);
    return info && info->part == LightPart::kMultiple && (!slab || info->handles_slab);
}

}  // namespace

bool HasAutoLayer(const scene::SwissSpec& spec) {
    for (const scene::SwissLayerSpec& l : spec.layers)
        if (l.weight != 0.0 && l.model == "auto") return true;
    return false;
}

double RoundIncidenceDeg(double degrees) {
    return std::round(degrees * 1e6) / 1e6;
}

namespace {

// "60 deg", or "R 50, G 51, B 52 deg" when the channels differ; "none" for an unlit channel.
std::string ShowAngles(const std::array<std::optional<double>, 3>& deg) {
    auto one = [](const std::optional<double>& d) { return d ? Show(*d) : std::string("none"); };
    if (deg[0] == deg[1] && deg[1] == deg[2]) return one(deg[0]) + (deg[0] ? " deg" : "");
    std::string out;
    for (int c = 0; c < 3; ++c)
        out +=
            std::string(c ? ", " : "") + kChannels[c] + " " + one(deg[static_cast<std::size_t>(c)]);
    return out + " deg";
}

// The renderable rows of one auto layer over its three channels, each channel's medium read from
// the table at angle[c]; `region` is set to the first channel's reason when a channel's medium
// is not inside the table's grid at its angle.
std::map<std::string, RowOverChannels> RowsAt(const scene::SwissLayerSpec& layer, double eta,
                                              const ErrorTable& table, const SelectionRequest& base,
                                              const std::array<double, 3>& angle, bool slab,
                                              std::string& region) {
    std::map<std::string, RowOverChannels> rows;
    const std::string where = layer.where + ": auto: ";
    for (int c = 0; c < 3; ++c) {
        OpticalParams p;
        p.sigma_a = layer.media[c].sigma_a;
        p.sigma_s = layer.media[c].sigma_s;
        p.g = layer.media[c].g;
        p.eta = eta;
        p.thickness = layer.thickness;
        SelectionRequest request = base;
        request.incidence_deg = angle[static_cast<std::size_t>(c)];
        Selection s;
        try {
            s = SelectModel(table, p, request);
        } catch (const BadInput& e) {
            throw BadInput(where + "channel " + kChannels[c] + ": " + e.what());
        }
        if (!s.validated_region && region.empty())
            region = std::string("channel ") + kChannels[c] + ": " + s.region_note;
        for (const SelectionCandidate& cand : s.candidates) {
            if (!Renderable(cand.row, slab)) continue;
            RowOverChannels& r = rows[cand.row];
            r.row = cand.row;
            r.cost = std::max(r.cost, cand.ns_per_eval);
            if (!cand.worst_error) {
                if (r.validated) r.note = std::string("channel ") + kChannels[c] + ": " + cand.note;
                r.validated = false;
            } else {
                r.worst = std::max(r.worst, *cand.worst_error);
            }
        }
    }
    return rows;
}

}  // namespace

std::vector<LayerModelChoice> ResolveAutoLayers(scene::SwissSpec& spec, double eta,
                                                const ErrorTable& table,
                                                const ChannelIncidence& incidence) {
    // The angles the table is read at: the typical incidence rounded; 0 for an unlit channel.
    ChannelIncidence typical;
    std::array<double, 3> oblique{};
    bool any_oblique = false;
    for (std::size_t c = 0; c < 3; ++c) {
        if (incidence[c]) typical[c] = RoundIncidenceDeg(*incidence[c]);
        oblique[c] = typical[c].value_or(0.0);
        any_oblique = any_oblique || oblique[c] != 0.0;
    }
    std::vector<LayerModelChoice> choices;
    for (int l = 0; l < 3; ++l) {
        scene::SwissLayerSpec& layer = spec.layers[static_cast<std::size_t>(l)];
        if (layer.weight == 0.0) continue;
        if (layer.model != "auto") {
            choices.push_back({l, layer.model, "scene file", std::nullopt, {}});
            continue;
        }
        const std::string where = layer.where + ": auto: ";
        if (!layer.max_error) throw BadInput(where + "no max_error");
        SelectionRequest request;
        request.max_error = *layer.max_error;
        request.metric = kMetric;
        request.light = kLight;
        // "thickness": "auto" renders slabs too: only slab models qualify.
        const bool slab = std::isfinite(layer.thickness) || layer.auto_thickness;
        // At the typical incidence when the table validates the layer there in every channel
        // (an angle of 90 deg, grazing to rounding, is outside every table); else at normal
        // incidence, saying why.
        std::array<double, 3> angle{};
        std::string incidence_note;
        std::map<std::string, RowOverChannels> rows;
        if (!typical[0] && !typical[1] && !typical[2]) {
            incidence_note = "no light enters the object: chosen at normal incidence";
        } else if (!any_oblique) {
            incidence_note = "typical incidence 0 deg (normal)";
        } else {
            std::string region;
            if (*std::max_element(oblique.begin(), oblique.end()) >= 90.0)
                region = "an angle of 90 deg is outside every table";
            else
                rows = RowsAt(layer, eta, table, request, oblique, slab, region);
            if (region.empty()) {
                angle = oblique;
                incidence_note = "typical incidence " + ShowAngles(typical) + ", chosen there";
            } else {
                rows.clear();
                incidence_note = "typical incidence " + ShowAngles(typical) +
                                 " is not validated by the table (" + region +
                                 "): chosen at normal incidence";
            }
        }
        if (angle == std::array<double, 3>{}) {
            std::string ignored;  // at normal incidence the choice reports its own notes
            rows = RowsAt(layer, eta, table, request, angle, slab, ignored);
        }
        std::vector<RowOverChannels> ordered;
        for (const auto& [name, r] : rows) ordered.push_back(r);
        // Validated rows first, cheapest first (ties by name: deterministic); a row without a
        // validated error has no measured cost either.
        std::stable_sort(ordered.begin(), ordered.end(),
                         [](const RowOverChannels& a, const RowOverChannels& b) {
                             if (a.validated != b.validated) return a.validated;
                             return a.cost < b.cost;
                         });
        const RowOverChannels* chosen = nullptr;
        const RowOverChannels* closest = nullptr;
        std::string rejected;
        for (const RowOverChannels& r : ordered) {
            const bool ok = r.validated && r.worst <= request.max_error;
            if (ok) {
                chosen = &r;
                break;
            }
            if (!r.validated) continue;
            if (!closest || r.worst < closest->worst) closest = &r;
            rejected += (rejected.empty() ? "" : ", ") + r.row + " " + Show(r.worst);
        }
        const std::string bound = std::string(kMetric) + " <= " + Show(request.max_error);
        if (!chosen) {
            std::string why = "no model has a validated " + bound + " in every channel";
            if (closest)
                why += " (closest: " + closest->row + ", worst " + kMetric + " " +
                       Show(closest->worst) + ")";
            else if (!ordered.empty())
                why += " (" + ordered.front().note + ")";
            else
                why += slab ? " (no slab model in " + table.source + ")"
                            : " (no model in " + table.source + ")";
            if (angle != std::array<double, 3>{})
                why += " at the typical incidence " + ShowAngles(typical);
            throw BadInput(where + why);
        }
        layer.model = chosen->row;
        std::string reason = "auto (max_error " + Show(request.max_error) + "): " + chosen->row +
                             ", worst " + kMetric + " " + Show(chosen->worst) +
                             " over R, G, B and the bracketing cases of " + table.source +
                             " (light " + kLight + "), the cheapest qualifying (" +
                             Show(chosen->cost) + " ns per evaluation)";
        if (!rejected.empty()) reason += "; cheaper, rejected: " + rejected;
        reason += "; incidence: " + incidence_note;
        choices.push_back({l, chosen->row, reason, typical, angle});
    }
    return choices;
}

}  // namespace sssval::cli
