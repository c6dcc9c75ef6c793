// The oblique-incidence comparison (issue 26, section 1); see oblique.h.
#include "compare/oblique.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "compare/report.h"
#include "core/errors.h"
#include "core/format.h"
#include "mc/run/config.h"

namespace sssval {
namespace {

// 4-point Gauss-Legendre on [-1, 1].
constexpr std::array<double, 4> kNodes = {-0.8611363115940526, -0.3399810435848563,
                                          0.3399810435848563, 0.8611363115940526};
constexpr std::array<double, 4> kWeights = {0.3478548451374538, 0.6521451548625461,
                                            0.6521451548625461, 0.3478548451374538};

// Average of f over [x0, x1] x [y0, y1] by a 4x4 Gauss-Legendre rule on each of s x s
// sub-cells (s = 4 next to the entry point, where radial models peak or are singular, else 1).
// No node lies on the entry point itself: the nodes are interior.
template <typename F>
double CellAverage(const F& f, double x0, double x1, double y0, double y1, int s, unsigned& flags) {
    double sum = 0.0;
    const double hx = (x1 - x0) / s, hy = (y1 - y0) / s;
    for (int a = 0; a < s; ++a)
        for (int b = 0; b < s; ++b) {
            const double cx = x0 + (a + 0.5) * hx, cy = y0 + (b + 0.5) * hy;
            for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j) {
                    const Evaluation e = f(cx + 0.5 * hx * kNodes[i], cy + 0.5 * hy * kNodes[j]);
                    flags |= e.flags;
                    sum += kWeights[i] * kWeights[j] * e.value;
                }
        }
    return sum / (4.0 * s * s);
}

std::string Percent(double v) {
    if (!std::isfinite(v)) return "-";
    return (v > 0 ? "+" : "") + FormatSignificant(100.0 * v, 3) + "%";
}
std::string Unsigned(double v) {
    if (!std::isfinite(v)) return "-";
    return FormatSignificant(100.0 * v, 3) + "%";
}
std::string Share(double v) {
    if (!std::isfinite(v)) return "-";
    return FormatSignificant(v, 3);
}

void Provenance(std::ostringstream& out, const ObliqueComparison& c,
                const std::string& command_line) {
    out << "# command: " << command_line << "\n";
    out << "# medium: " << c.name << "\n";
    out << "# incidence_angle_deg: " << FormatSignificant(DegreesOf(c.theta_i), 17) << "\n";
    out << "# entry_transmittance: " << FormatSignificant(c.entry_transmittance, 17) << "\n";
    out << "# units: mm, Rd per incident photon in mm^-2; models times the entry transmittance; "
           "the beam travels towards +x\n";
}

}  // namespace

namespace {

// The cells of a map that count, by the distance of their centre from the entry point, and
// their band and side.
struct MapCells {
    int n = 0;
    double cell = 0.0, area = 0.0;
    std::vector<double> centre_r;  // mfp
    RadialRange range_mfp;

    MapCells(const McXyMap& map, RadialRange range, double mfp)
        : n(map.bins), cell(2.0 * map.half_width / map.bins), area(cell * cell), range_mfp(range) {
        centre_r.resize(static_cast<std::size_t>(n) * n);
        for (int iy = 0; iy < n; ++iy)
            for (int ix = 0; ix < n; ++ix)
                centre_r[iy * n + ix] = std::hypot(0.5 * (map.edges[ix] + map.edges[ix + 1]),
                                                   0.5 * (map.edges[iy] + map.edges[iy + 1])) /
                                        mfp;
    }
    bool InRange(std::size_t k) const {
        return centre_r[k] >= range_mfp.min && centre_r[k] <= range_mfp.max;
    }
    // Forward share: light at x > 0 over light at x != 0 (an odd count's middle column, which
    // straddles x = 0, counts for neither side).
    int Side(int ix) const { return ix >= n / 2 + (n % 2) ? 1 : (ix < n / 2 ? -1 : 0); }
    int Band(std::size_t k) const { return centre_r[k] < 1.0 ? 0 : (centre_r[k] < 5.0 ? 1 : 2); }
};

}  // namespace

ObliqueCells ObliqueModelCells(const Profile& profile, const McXyMap& map, double theta_i,
                               double entry_transmittance, RadialRange range_mfp, double mfp) {
    const MapCells geometry(map, range_mfp, mfp);
    const int n = geometry.n;
    ObliqueCells out;
    out.directional = profile.DependsOnIncidence();
    out.cells.resize(static_cast<std::size_t>(n) * n);
    auto f = [&](double x, double y) { return profile.ReflectanceAt(x, y, theta_i); };
    for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) {
            const std::size_t k = static_cast<std::size_t>(iy) * n + ix;
            const double x0 = map.edges[ix], x1 = map.edges[ix + 1];
            const double y0 = map.edges[iy], y1 = map.edges[iy + 1];
            // Cells within one cell of the entry point get the finer rule.
            const double nearest = std::hypot(std::max({x0, -x1, 0.0}), std::max({y0, -y1, 0.0}));
            unsigned flags = kValid;
            out.cells[k] = entry_transmittance *
                           CellAverage(f, x0, x1, y0, y1, nearest < geometry.cell ? 4 : 1, flags);
            if (geometry.InRange(k)) out.flags |= flags;
        }
    return out;
}

ObliqueMetrics ObliqueMetricsAgainst(const std::vector<double>& model_cells,
                                     const std::vector<mc::Estimate>& mc_cells, const McXyMap& map,
                                     RadialRange range_mfp, double mfp) {
    const MapCells geometry(map, range_mfp, mfp);
    const std::size_t cells = static_cast<std::size_t>(geometry.n) * geometry.n;
    if (model_cells.size() != cells || mc_cells.size() != cells)
        throw std::logic_error("ObliqueMetricsAgainst: cell counts differ from the map's");
    double mc_sum = 0.0, model_sum = 0.0, abs_sum = 0.0, noise = 0.0;
    double mc_side[2] = {0, 0}, model_side[2] = {0, 0};
    double band_abs[3] = {0, 0, 0}, band_mc[3] = {0, 0, 0};
    for (std::size_t k = 0; k < cells; ++k) {
        if (!geometry.InRange(k)) continue;
        const double mc = mc_cells[k].mean * geometry.area;
        const double model = model_cells[k] * geometry.area;
        mc_sum += mc;
        model_sum += model;
        abs_sum += std::abs(model - mc);
        noise += std::sqrt(2.0 / std::numbers::pi) * mc_cells[k].std_error * geometry.area;
        const int side = geometry.Side(static_cast<int>(k % geometry.n));
        if (side != 0) {
            mc_side[side > 0] += mc;
            model_side[side > 0] += model;
        }
        band_abs[geometry.Band(k)] += std::abs(model - mc);
        band_mc[geometry.Band(k)] += mc;
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    auto ratio = [nan](double a, double b) { return b > 0 ? a / b : nan; };
    ObliqueMetrics m;
    m.mc_in_range = mc_sum;
    m.mc_forward_share = ratio(mc_side[1], mc_side[0] + mc_side[1]);
    m.noise_floor_l1 = ratio(noise, mc_sum);
    m.total_error = ratio(model_sum - mc_sum, mc_sum);
    m.l1 = ratio(abs_sum, mc_sum);
    m.forward_share = ratio(model_side[1], model_side[0] + model_side[1]);
    m.near_l1 = ratio(band_abs[0], band_mc[0]);
    m.mid_l1 = ratio(band_abs[1], band_mc[1]);
    m.far_l1 = ratio(band_abs[2], band_mc[2]);
    return m;
}

std::vector<Pairing> ObliquePairings(std::span<const ModelInfo* const> models) {
    std::vector<Pairing> rows;
    for (Pairing& p : MakePairings(models))
        if (p.models.size() == 1 && p.models[0]->part != LightPart::kSingle &&
            p.tally != McTally::kSingle)
            rows.push_back(std::move(p));
    return rows;
}

std::vector<ObliqueRow> CompareObliqueRows(const OpticalParams& params, const McXyMap& map,
                                           double theta_i, double entry_transmittance,
                                           std::span<const ModelInfo* const> models,
                                           RadialRange range_mfp, const ModelOptions& model_options,
                                           bool keep_cells) {
    const double mfp = params.MeanFreePath();
    std::vector<ObliqueRow> rows;
    // Each model's cells once, shared by its rows ("bd" and "bd@total").
    std::map<const ModelInfo*, ObliqueCells> cells;
    std::map<const ModelInfo*, std::string> errors;
    for (const Pairing& p : ObliquePairings(models)) {
        const ModelInfo* info = p.models[0];
        ObliqueRow row;
        row.pairing = p;
        if (!cells.count(info) && !errors.count(info)) {
            try {
                const std::unique_ptr<Profile> profile = info->make(params, model_options);
                cells[info] =
                    ObliqueModelCells(*profile, map, theta_i, entry_transmittance, range_mfp, mfp);
            } catch (const BadInput& e) {
                errors[info] = std::string("rejected the medium: ") + e.what();
            }
        }
        const bool multiple = p.tally == McTally::kMultiple;
        if (errors.count(info)) {
            row.error = errors[info];
        } else if (multiple && map.multiple.empty()) {
            row.error =
                "not compared: the MC run has no multiply scattered map (tallies.xy_multiple)";
        }
        if (!row.error.empty()) {
            rows.push_back(std::move(row));
            continue;
        }
        const ObliqueCells& m = cells[info];
        row.directional = m.directional;
        row.flags = m.flags;
        row.metrics = ObliqueMetricsAgainst(m.cells, multiple ? map.multiple : map.cells, map,
                                            range_mfp, mfp);
        if (keep_cells) row.cells = m.cells;
        rows.push_back(std::move(row));
    }
    return rows;
}

ObliqueComparison CompareOblique(std::string name, const OpticalParams& params, double theta_i,
                                 double entry_transmittance, McXyMap map,
                                 const std::vector<const ModelInfo*>& models, RadialRange range_mfp,
                                 double rd_total, double rd_single_total,
                                 const ModelOptions& model_options) {
    CheckIncidence(theta_i);
    ObliqueComparison c;
    c.name = std::move(name);
    c.params = params;
    c.theta_i = theta_i;
    c.entry_transmittance = entry_transmittance;
    c.map = std::move(map);
    c.range_mfp = range_mfp;
    c.mc_single_share = rd_total > 0 ? rd_single_total / rd_total : 0.0;
    const double mfp = params.MeanFreePath();
    {
        // The MC's own numbers: the metrics of an all-zero model carry them.
        const ObliqueMetrics mc = ObliqueMetricsAgainst(
            std::vector<double>(c.map.cells.size(), 0.0), c.map.cells, c.map, range_mfp, mfp);
        c.mc_in_range = mc.mc_in_range;
        c.mc_forward_share = std::isfinite(mc.mc_forward_share) ? mc.mc_forward_share : 0.0;
        c.noise_floor_l1 = std::isfinite(mc.noise_floor_l1) ? mc.noise_floor_l1 : 0.0;
    }

    c.rows = CompareObliqueRows(params, c.map, theta_i, entry_transmittance, models, range_mfp,
                                model_options, true);
    return c;
}

std::string FormatObliqueTable(const ObliqueComparison& c) {
    std::ostringstream out;
    out << c.name << " at theta_i = " << FormatSignificant(c.theta_i * 180.0 / std::numbers::pi, 4)
        << " deg: Rd(x, y) on " << c.map.bins << "x" << c.map.bins << " cells of "
        << FormatSignificant(2.0 * c.map.half_width / c.map.bins, 4) << " mm, cells with centre "
        << FormatSignificant(c.range_mfp.min, 3) << "-" << FormatSignificant(c.range_mfp.max, 3)
        << " mfp; MC forward share " << Share(c.mc_forward_share) << ", single-scattered share "
        << Share(c.mc_single_share) << ", noise-floor L1 " << Unsigned(c.noise_floor_l1) << "\n";
    char line[256];
    std::snprintf(line, sizeof line, "  %-13s %-9s %-4s %10s %9s %9s %9s %9s %9s\n", "row",
                  "MC light", "dir", "total err", "L1", "near L1", "mid L1", "far L1", "forward");
    out << line;
    for (const ObliqueRow& r : c.rows) {
        if (!r.error.empty()) {
            out << "  " << r.pairing.id << ": " << r.error << "\n";
            continue;
        }
        std::snprintf(line, sizeof line, "  %-13s %-9s %-4s %10s %9s %9s %9s %9s %9s\n",
                      r.pairing.id.c_str(), ToString(r.pairing.tally), r.directional ? "yes" : "no",
                      Percent(r.metrics.total_error).c_str(), Unsigned(r.metrics.l1).c_str(),
                      Unsigned(r.metrics.near_l1).c_str(), Unsigned(r.metrics.mid_l1).c_str(),
                      Unsigned(r.metrics.far_l1).c_str(), Share(r.metrics.forward_share).c_str());
        out << line;
    }
    return out.str();
}

std::string FormatObliqueMarkdown(const std::vector<ObliqueComparison>& comparisons,
                                  const std::string& command_line) {
    std::ostringstream out;
    out << "# Oblique incidence: models against the MC's Rd(x, y)\n\n";
    out << "Command: `" << command_line << "`\n\n";
    out << "Each row against the MC's map of the light it describes, for a pencil beam at "
           "incidence theta_i travelling towards +x (like for like, as the radial report pairs "
           "them): a multiple-scattering model M (row `M`, MC light `multiple`) against the map "
           "of the light that scattered two or more times, the same model as `M@total` and a "
           "total-light model (burley, dirpole) against the map of all reflected light (MC light "
           "`total`). A directional model (dir = yes) is evaluated as Rd(x, y; theta_i); the "
           "others at the distance from the entry point, as renderers use a radial profile. "
           "Model values are 4x4 Gauss-Legendre cell averages (16x16 next to the entry point) "
           "times the entry transmittance 1 - F_r(theta_i). Metrics over the cells whose centre "
           "lies in the declared range: total err = (model - MC) / MC of the summed cell power; "
           "L1 = sum |model - MC| / sum MC; near / mid / far: L1 over < 1, 1-5, > 5 mfp; forward "
           "= the share of the light at x > 0 among the light at x != 0. The noise floor is the "
           "L1 MC noise alone gives on the whole map. An `M@total` row misses the MC's singly "
           "scattered share.\n\n";
    for (const ObliqueComparison& c : comparisons) {
        out << "## " << c.name
            << ", theta_i = " << FormatSignificant(c.theta_i * 180.0 / std::numbers::pi, 4)
            << " deg\n\n";
        out << "Entry transmittance " << FormatSignificant(c.entry_transmittance, 6) << "; map "
            << c.map.bins << "x" << c.map.bins << " cells over +-"
            << FormatSignificant(c.map.half_width, 4) << " mm; MC forward share "
            << Share(c.mc_forward_share) << "; MC single-scattered share "
            << Share(c.mc_single_share) << "; noise-floor L1 " << Unsigned(c.noise_floor_l1)
            << ".\n\n";
        out << "| row | MC light | dir | total err | L1 | near L1 | mid L1 | far L1 | forward | "
               "flags |\n|---|---|---|---|---|---|---|---|---|---|\n";
        for (const ObliqueRow& r : c.rows) {
            if (!r.error.empty()) {
                out << "| " << r.pairing.id << " | " << r.error << " | | | | | | | | |\n";
                continue;
            }
            const ObliqueMetrics& m = r.metrics;
            out << "| " << r.pairing.id << " | " << ToString(r.pairing.tally) << " | "
                << (r.directional ? "yes" : "no") << " | " << Percent(m.total_error) << " | "
                << Unsigned(m.l1) << " | " << Unsigned(m.near_l1) << " | " << Unsigned(m.mid_l1)
                << " | " << Unsigned(m.far_l1) << " | " << Share(m.forward_share) << " | "
                << DescribeFlags(r.flags) << " |\n";
        }
        out << "\nFiles: `oblique_map_" << Slug(c.name) << ".csv`, `oblique_cut_" << Slug(c.name)
            << ".csv`.\n\n";
    }
    return out.str();
}

namespace {

// The CSVs' model columns: each compared model once (its first row; "bd" and "bd@total" share
// their cells), in row order.
std::vector<const ObliqueRow*> ModelColumns(const ObliqueComparison& c) {
    std::vector<const ObliqueRow*> columns;
    for (const ObliqueRow& r : c.rows) {
        if (!r.error.empty()) continue;
        bool seen = false;
        for (const ObliqueRow* k : columns) seen = seen || k->ModelName() == r.ModelName();
        if (!seen) columns.push_back(&r);
    }
    return columns;
}

}  // namespace

std::string FormatObliqueMapCsv(const ObliqueComparison& c, const std::string& command_line) {
    std::ostringstream out;
    out.precision(17);
    Provenance(out, c, command_line);
    const bool multiple = !c.map.multiple.empty();
    const std::vector<const ObliqueRow*> columns = ModelColumns(c);
    out << "x_lo,x_hi,y_lo,y_hi,mc,mc_stderr"
        << (multiple ? ",mc_multiple,mc_multiple_stderr" : "");
    for (const ObliqueRow* r : columns) out << "," << r->ModelName();
    out << "\n";
    const int n = c.map.bins;
    for (int iy = 0; iy < n; ++iy)
        for (int ix = 0; ix < n; ++ix) {
            const std::size_t k = static_cast<std::size_t>(iy) * n + ix;
            out << c.map.edges[ix] << "," << c.map.edges[ix + 1] << "," << c.map.edges[iy] << ","
                << c.map.edges[iy + 1] << "," << c.map.cells[k].mean << ","
                << c.map.cells[k].std_error;
            if (multiple)
                out << "," << c.map.multiple[k].mean << "," << c.map.multiple[k].std_error;
            for (const ObliqueRow* r : columns) out << "," << r->cells[k];
            out << "\n";
        }
    return out.str();
}

std::string FormatObliqueCutCsv(const ObliqueComparison& c, const std::string& command_line) {
    std::ostringstream out;
    out.precision(17);
    Provenance(out, c, command_line);
    const int n = c.map.bins;
    const bool multiple = !c.map.multiple.empty();
    const std::vector<const ObliqueRow*> columns = ModelColumns(c);
    // The row(s) next to y = 0: the middle row for an odd count, the two rows beside the
    // axis for an even one (averaged; their MC errors are independent).
    std::vector<int> rows = n % 2 ? std::vector<int>{n / 2} : std::vector<int>{n / 2 - 1, n / 2};
    out << "# cut: mean of the cell rows iy =";
    for (int iy : rows) out << " " << iy;
    out << " (|y| <= " << FormatSignificant(c.map.edges[rows.back() + 1], 6) << " mm)\n";
    out << "x_lo,x_hi,x_mid,mc,mc_stderr" << (multiple ? ",mc_multiple,mc_multiple_stderr" : "");
    for (const ObliqueRow* r : columns) out << "," << r->ModelName();
    out << "\n";
    const double m = static_cast<double>(rows.size());
    // The mean over the cut's rows of one map, and its standard error.
    auto cut = [&](const std::vector<mc::Estimate>& cells, int ix, double& mean, double& se) {
        double var = 0.0;
        mean = 0.0;
        for (int iy : rows) {
            const mc::Estimate& e = cells[static_cast<std::size_t>(iy) * n + ix];
            mean += e.mean / m;
            var += e.std_error * e.std_error / (m * m);
        }
        se = std::sqrt(var);
    };
    for (int ix = 0; ix < n; ++ix) {
        double mc = 0.0, se = 0.0;
        cut(c.map.cells, ix, mc, se);
        out << c.map.edges[ix] << "," << c.map.edges[ix + 1] << ","
            << 0.5 * (c.map.edges[ix] + c.map.edges[ix + 1]) << "," << mc << "," << se;
        if (multiple) {
            cut(c.map.multiple, ix, mc, se);
            out << "," << mc << "," << se;
        }
        for (const ObliqueRow* r : columns) {
            double v = 0.0;
            for (int iy : rows) v += r->cells[static_cast<std::size_t>(iy) * n + ix] / m;
            out << "," << v;
        }
        out << "\n";
    }
    return out.str();
}

}  // namespace sssval
