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

std::vector<LayerModelChoice> ResolveAutoLayers(scene::SwissSpec& spec, double eta,
                                                const ErrorTable& table) {
    std::vector<LayerModelChoice> choices;
    for (int l = 0; l < 3; ++l) {
        scene::SwissLayerSpec& layer = spec.layers[static_cast<std::size_t>(l)];
        if (layer.weight == 0.0) continue;
        if (layer.model != "auto") {
            choices.push_back({l, layer.model, "scene file"});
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
        std::map<std::string, RowOverChannels> rows;
        for (int c = 0; c < 3; ++c) {
            OpticalParams p;
            p.sigma_a = layer.media[c].sigma_a;
            p.sigma_s = layer.media[c].sigma_s;
            p.g = layer.media[c].g;
            p.eta = eta;
            p.thickness = layer.thickness;
            Selection s;
            try {
                s = SelectModel(table, p, request);
            } catch (const BadInput& e) {
                throw BadInput(where + "channel " + kChannels[c] + ": " + e.what());
            }
            for (const SelectionCandidate& cand : s.candidates) {
                if (!Renderable(cand.row, slab)) continue;
                RowOverChannels& r = rows[cand.row];
                r.row = cand.row;
                r.cost = std::max(r.cost, cand.ns_per_eval);
                if (!cand.worst_error) {
                    if (r.validated)
                        r.note = std::string("channel ") + kChannels[c] + ": " + cand.note;
                    r.validated = false;
                } else {
                    r.worst = std::max(r.worst, *cand.worst_error);
                }
            }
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
            throw BadInput(where + why);
        }
        layer.model = chosen->row;
        std::string reason = "auto (max_error " + Show(request.max_error) + "): " + chosen->row +
                             ", worst " + kMetric + " " + Show(chosen->worst) +
                             " over R, G, B and the bracketing cases of " + table.source +
                             " (light " + kLight + "), the cheapest qualifying (" +
                             Show(chosen->cost) + " ns per evaluation)";
        if (!rejected.empty()) reason += "; cheaper, rejected: " + rejected;
        choices.push_back({l, chosen->row, reason});
    }
    return choices;
}

}  // namespace sssval::cli
