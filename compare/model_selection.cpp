// `--model auto`: the cheapest validated row for a medium (rules in model_selection.h).
#include "compare/model_selection.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "compare/pairing.h"
#include "core/errors.h"
#include "core/format.h"
#include "core/json_locate.h"
#include "diffusion/profile.h"

namespace sssval {
namespace {

const std::string kNotForSlab = "not for a slab: ";

const char* const kBaseMetrics[] = {"total_rel_error", "integral_rel_error", "l1", "l2",
                                    "max_rel_error"};

bool SameValue(double x, double v) {
    if (std::isinf(x) || std::isinf(v)) return x == v;
    return std::abs(x - v) <= 1e-9 * std::max(1.0, std::abs(v));
}

// The grid values that bracket x: {v} when x equals a grid value, {v_i, v_i+1} when it lies
// between two, nothing when it is outside (reason set).
std::vector<double> Bracket(double x, std::vector<double> grid, const char* name,
                            std::string& reason) {
    std::sort(grid.begin(), grid.end());
    grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
    for (double v : grid)
        if (SameValue(x, v)) return {v};
    for (std::size_t i = 0; i + 1 < grid.size(); ++i)
        if (grid[i] < x && x < grid[i + 1]) return {grid[i], grid[i + 1]};
    std::string values;
    for (double v : grid) values += (values.empty() ? "" : ", ") + FormatSignificant(v, 4);
    reason = std::string(name) + " = " + FormatSignificant(x, 4) + " is outside the sweep grid {" +
             values + "}";
    return {};
}

std::string CaseLabel(const ErrorTableCase& c) {
    return "albedo=" + FormatSignificant(c.albedo, 4) + " g=" + FormatSignificant(c.g, 4) +
           " eta=" + FormatSignificant(c.eta, 4) + " d=" + FormatSignificant(c.thickness_mfp, 4) +
           " mfp" +
           (c.incidence_deg != 0 ? " theta_i=" + FormatSignificant(c.incidence_deg, 4) + " deg"
                                 : std::string());
}

const Pairing* FindPairing(const std::vector<Pairing>& rows, const std::string& id) {
    for (const Pairing& p : rows)
        if (p.id == id) return &p;
    return nullptr;
}

}  // namespace

std::vector<std::string> ErrorTableMetricKeys() {
    std::vector<std::string> keys;
    for (const char* m : kBaseMetrics) {
        keys.emplace_back(m);
        if (std::string(m) == "total_rel_error") continue;
        for (const char* band : {"near_", "mid_", "far_"}) keys.push_back(band + std::string(m));
    }
    return keys;
}

namespace {

ErrorTable ReadErrorTable(const JsonDocument& doc) {
    const JsonPointer root;
    doc.CheckObject(root, {"range_mfp", "cases"});
    ErrorTable table;
    table.source = doc.Name();
    if (doc.Has(root / "_provenance")) table.provenance = doc.At(root / "_provenance");
    const JsonPointer range = root / "range_mfp";
    if (!doc.At(range).is_array() || doc.At(range).size() != 2)
        doc.Fail(range, "must be [min, max]");
    table.range_mfp = {doc.Number(range / 0), doc.Number(range / 1)};
    if (!(table.range_mfp.min >= 0 && table.range_mfp.max > table.range_mfp.min))
        doc.Fail(range, "must satisfy 0 <= min < max");

    const std::vector<Pairing> pairings = MakePairings(AllModelInfos());
    const std::vector<std::string> metric_keys = ErrorTableMetricKeys();
    const std::size_t n = doc.ArraySize(root / "cases");
    for (std::size_t i = 0; i < n; ++i) {
        const JsonPointer at = root / "cases" / i;
        doc.CheckObject(at, {"albedo", "g", "eta", "thickness_mfp", "incidence_deg", "photons",
                             "seed", "rows"});
        ErrorTableCase c;
        c.albedo = doc.Number(at / "albedo");
        if (!(c.albedo >= 0 && c.albedo <= 1)) doc.Fail(at / "albedo", "must be in [0, 1]");
        c.g = doc.Number(at / "g");
        if (!(std::abs(c.g) < 1)) doc.Fail(at / "g", "must satisfy |g| < 1");
        c.eta = doc.Number(at / "eta");
        if (!(c.eta > 0)) doc.Fail(at / "eta", "must be > 0");
        c.thickness_mfp = doc.NumberOrInfinity(at / "thickness_mfp");
        if (!(c.thickness_mfp > 0)) doc.Fail(at / "thickness_mfp", "must be > 0 or \"inf\"");
        if (doc.Has(at / "incidence_deg")) {
            c.incidence_deg = doc.Number(at / "incidence_deg");
            if (!(c.incidence_deg >= 0 && c.incidence_deg < 90))
                doc.Fail(at / "incidence_deg", "must be in [0, 90) degrees");
        }
        c.photons = doc.Unsigned(at / "photons");
        c.seed = doc.Unsigned(at / "seed");
        const JsonPointer rows = at / "rows";
        if (!doc.At(rows).is_object()) doc.Fail(rows, "must be an object");
        for (const auto& [id, value] : doc.At(rows).items()) {
            const JsonPointer r = rows / id;
            if (!id.empty() && id[0] == '_') continue;
            if (!FindPairing(pairings, id)) doc.Fail(r, "unknown model row \"" + id + "\"");
            doc.CheckObject(r, {"tally", "ns_per_eval", "precompute_us", "metrics"});
            RowErrors row;
            row.tally = doc.String(r / "tally");
            if (row.tally != ToString(FindPairing(pairings, id)->tally))
                doc.Fail(r / "tally", "row \"" + id + "\" is compared against the " +
                                          ToString(FindPairing(pairings, id)->tally) + " tally");
            row.ns_per_eval = doc.Number(r / "ns_per_eval");
            row.precompute_us = doc.Number(r / "precompute_us");
            if (row.ns_per_eval < 0) doc.Fail(r / "ns_per_eval", "must be >= 0");
            if (row.precompute_us < 0) doc.Fail(r / "precompute_us", "must be >= 0");
            const JsonPointer m = r / "metrics";
            if (!doc.At(m).is_object()) doc.Fail(m, "must be an object");
            for (const auto& [key, v] : doc.At(m).items()) {
                if (std::find(metric_keys.begin(), metric_keys.end(), key) == metric_keys.end())
                    doc.Fail(m / key, "unknown metric");
                const double x = doc.Number(m / key);
                if (x < 0) doc.Fail(m / key, "must be >= 0 (an absolute error)");
                row.metrics[key] = x;
            }
            c.rows.emplace(id, std::move(row));
        }
        table.cases.push_back(std::move(c));
    }
    return table;
}

}  // namespace

ErrorTable ParseErrorTable(std::string text, std::string name) {
    return ReadErrorTable(JsonDocument::Parse(std::move(text), std::move(name)));
}

ErrorTable LoadErrorTable(const std::string& path) {
    // The shipped table is 1.5 MB; 64 MiB allows any sweep (issue 14, point 2).
    return ReadErrorTable(JsonDocument::Load(path, {64 * kMiB, 64, "model error table"}));
}

nlohmann::json ErrorTableToJson(const ErrorTable& table) {
    nlohmann::json out = nlohmann::json::object();
    out["_provenance"] = table.provenance;
    out["range_mfp"] = {table.range_mfp.min, table.range_mfp.max};
    nlohmann::json cases = nlohmann::json::array();
    for (const ErrorTableCase& c : table.cases) {
        nlohmann::json j;
        j["albedo"] = c.albedo;
        j["g"] = c.g;
        j["eta"] = c.eta;
        j["thickness_mfp"] =
            std::isinf(c.thickness_mfp) ? nlohmann::json("inf") : nlohmann::json(c.thickness_mfp);
        // Written only when oblique: a normal-incidence case keeps the text it had before.
        if (c.incidence_deg != 0) j["incidence_deg"] = c.incidence_deg;
        j["photons"] = c.photons;
        j["seed"] = c.seed;
        nlohmann::json rows = nlohmann::json::object();
        for (const auto& [id, row] : c.rows) {
            nlohmann::json metrics = nlohmann::json::object();
            for (const auto& [key, v] : row.metrics) metrics[key] = v;
            rows[id] = {{"tally", row.tally},
                        {"ns_per_eval", row.ns_per_eval},
                        {"precompute_us", row.precompute_us},
                        {"metrics", metrics}};
        }
        j["rows"] = rows;
        cases.push_back(j);
    }
    out["cases"] = cases;
    return out;
}

std::vector<const ModelInfo*> Selection::ChosenModels() const {
    if (!chosen) return {};
    for (const Pairing& p : MakePairings(AllModelInfos()))
        if (p.id == chosen->row) return p.models;
    return {};
}

std::string Selection::Describe() const {
    std::ostringstream out;
    out << "model auto: " << request.metric << " <= " << FormatSignificant(request.max_error, 4)
        << " over [" << FormatSignificant(range_mfp.min, 4) << ", "
        << FormatSignificant(range_mfp.max, 4) << ") mfp, " << request.light << " light, for "
        << medium_coordinates << "\n";
    if (!validated_region) {
        out << "  not validated here: " << region_note << "\n";
    }
    if (chosen) {
        out << "  chosen: " << chosen->row << " (worst " << request.metric << " "
            << FormatSignificant(*chosen->worst_error, 4) << " over " << evidence.size()
            << " sweep case" << (evidence.size() == 1 ? "" : "s") << ", "
            << FormatSignificant(chosen->ns_per_eval, 4) << " ns/eval)\n";
    } else {
        out << "  no model qualifies";
        if (closest && closest->worst_error)
            out << "; closest: " << closest->row << " (worst " << request.metric << " "
                << FormatSignificant(*closest->worst_error, 4) << " > "
                << FormatSignificant(request.max_error, 4) << ", "
                << FormatSignificant(closest->ns_per_eval, 4) << " ns/eval)";
        out << "\n";
    }
    for (const SelectionCandidate& c : candidates) {
        if (chosen && c.row == chosen->row) break;  // only the cheaper ones were rejected
        out << "  rejected: " << c.row << " ("
            << (c.worst_error ? request.metric + " " + FormatSignificant(*c.worst_error, 4) +
                                    " > " + FormatSignificant(request.max_error, 4)
                              : c.note)
            << ", " << FormatSignificant(c.ns_per_eval, 4) << " ns/eval)\n";
    }
    // The rows a slab excludes, however cheap or accurate: one line, so a reader sees why the
    // half-space's choice is not taken.
    std::string semi_infinite;
    for (const SelectionCandidate& c : candidates)
        if (c.note.rfind(kNotForSlab, 0) == 0)
            semi_infinite += (semi_infinite.empty() ? "" : ", ") + c.row;
    if (!semi_infinite.empty())
        out << "  not for a slab (semi-infinite models): " << semi_infinite << "\n";
    for (const std::string& e : evidence) out << "  evidence: " << e << "\n";
    return out.str();
}

Selection SelectModel(const ErrorTable& table, const OpticalParams& medium,
                      const SelectionRequest& request) {
    const std::vector<std::string> keys = ErrorTableMetricKeys();
    if (std::find(keys.begin(), keys.end(), request.metric) == keys.end())
        throw BadInput("unknown error metric '" + request.metric + "'");
    if (request.light != "total" && request.light != "multiple")
        throw BadInput("light must be total or multiple, got '" + request.light + "'");
    if (!(request.max_error >= 0) || std::isinf(request.max_error))
        throw BadInput("max error must be finite and >= 0");
    if (!(request.incidence_deg >= 0 && request.incidence_deg < 90))
        throw BadParameter{"incidence-angle", "must be in [0, 90) degrees"};
    medium.Validate();

    Selection s;
    s.request = request;
    s.range_mfp = table.range_mfp;
    const double sigma_t = medium.SigmaT();
    const double x[4] = {medium.Albedo(), medium.g, medium.eta, medium.thickness * sigma_t};
    s.medium_coordinates =
        "albedo=" + FormatSignificant(x[0], 4) + " g=" + FormatSignificant(x[1], 4) +
        " eta=" + FormatSignificant(x[2], 4) + " d=" + FormatSignificant(x[3], 4) + " mfp" +
        (request.incidence_deg != 0
             ? " theta_i=" + FormatSignificant(request.incidence_deg, 4) + " deg"
             : std::string());

    // The incidence angle first, on every angle of the table; then, at each bracketing angle,
    // the other coordinates on the grid of that angle's cases, and their corner cases
    // (docs/formulas.md#20-oblique-incidence-in-the-error-table).
    std::vector<double> angles;
    for (const ErrorTableCase& c : table.cases) angles.push_back(c.incidence_deg);
    s.validated_region = true;
    const std::vector<double> angle_bracket =
        Bracket(request.incidence_deg, angles, "incidence angle (deg)", s.region_note);
    s.validated_region = !angle_bracket.empty();
    std::vector<const ErrorTableCase*> corners;
    static const char* const kNames[4] = {"albedo", "g", "eta", "thickness (mfp)"};
    for (double theta : angle_bracket) {
        if (!s.validated_region) break;
        std::vector<const ErrorTableCase*> at_angle;
        std::vector<double> grids[4];
        for (const ErrorTableCase& c : table.cases) {
            if (c.incidence_deg != theta) continue;
            at_angle.push_back(&c);
            grids[0].push_back(c.albedo);
            grids[1].push_back(c.g);
            grids[2].push_back(c.eta);
            grids[3].push_back(c.thickness_mfp);
        }
        std::vector<double> brackets[4];
        for (int k = 0; k < 4 && s.validated_region; ++k) {
            brackets[k] = Bracket(x[k], grids[k], kNames[k], s.region_note);
            s.validated_region = !brackets[k].empty();
            if (!s.validated_region && theta != 0)
                s.region_note +=
                    " of the cases at theta_i = " + FormatSignificant(theta, 4) + " deg";
        }
        if (!s.validated_region) break;
        for (double a : brackets[0])
            for (double g : brackets[1])
                for (double e : brackets[2])
                    for (double d : brackets[3]) {
                        const ErrorTableCase* found = nullptr;
                        for (const ErrorTableCase* c : at_angle)
                            if (c->albedo == a && c->g == g && c->eta == e && c->thickness_mfp == d)
                                found = c;
                        if (!found) {
                            ErrorTableCase missing;
                            missing.albedo = a;
                            missing.g = g;
                            missing.eta = e;
                            missing.thickness_mfp = d;
                            missing.incidence_deg = theta;
                            s.validated_region = false;
                            s.region_note = "no sweep case at " + CaseLabel(missing);
                        } else {
                            corners.push_back(found);
                        }
                    }
    }
    if (s.validated_region && medium.eta_below && !SameValue(*medium.eta_below, medium.eta)) {
        s.validated_region = false;
        s.region_note = "the sweep has eta_below = eta only";
    }
    if (!s.validated_region) corners.clear();
    for (const ErrorTableCase* c : corners)
        s.evidence.push_back(table.source + ": " + CaseLabel(*c) + " (" +
                             std::to_string(c->photons) + " photons, seed " +
                             std::to_string(c->seed) + ")");

    // A slab needs a row whose every model computes a finite thickness: a semi-infinite model
    // evaluated on a slab is flagged kSemiInfiniteOnly, and its measured error at one thickness
    // says nothing about its error at the next (it does not see the thickness at all).
    const bool slab = !std::isinf(x[3]);
    for (const Pairing& p : MakePairings(AllModelInfos())) {
        if (std::string(ToString(p.tally)) != request.light) continue;
        SelectionCandidate cand;
        cand.row = p.id;
        std::string semi_infinite;
        if (slab)
            for (const ModelInfo* m : p.models)
                if (!m->handles_slab) semi_infinite = m->name;
        if (!s.validated_region) {
            cand.note = "not validated: " + s.region_note;
        } else if (!semi_infinite.empty()) {
            cand.note = kNotForSlab + semi_infinite + " is semi-infinite only";
        } else {
            double worst = 0.0, cost = 0.0;
            for (const ErrorTableCase* c : corners) {
                const auto row = c->rows.find(p.id);
                if (row == c->rows.end()) {
                    cand.note = "not in the sweep at " + CaseLabel(*c);
                    break;
                }
                const auto m = row->second.metrics.find(request.metric);
                if (m == row->second.metrics.end()) {
                    cand.note = request.metric + " undefined at " + CaseLabel(*c);
                    break;
                }
                worst = std::max(worst, m->second);
                cost = std::max(cost, row->second.ns_per_eval);
            }
            if (cand.note.empty()) cand.worst_error = worst;
            cand.ns_per_eval = cost;
            cand.qualifies = cand.worst_error && *cand.worst_error <= request.max_error;
        }
        s.candidates.push_back(cand);
    }
    std::stable_sort(s.candidates.begin(), s.candidates.end(),
                     [](const SelectionCandidate& a, const SelectionCandidate& b) {
                         // Validated rows by cost; rows without evidence (cost unknown) last.
                         if (a.worst_error.has_value() != b.worst_error.has_value())
                             return a.worst_error.has_value();
                         return a.ns_per_eval < b.ns_per_eval;
                     });
    for (const SelectionCandidate& c : s.candidates) {
        if (c.qualifies && !s.chosen) s.chosen = c;
        if (c.worst_error && (!s.closest || *c.worst_error < *s.closest->worst_error))
            s.closest = c;
    }
    return s;
}

}  // namespace sssval
