// sssval.compare: a Monte Carlo result against the analytic models, as `sssval compare --mc DIR`
// (cli/compare.cpp): the same CompareMedium on the same tallies (McTalliesFromResult), returned
// as the console error table's rows: one dict per report row and quantity (R, and T for the
// rows of a slab that have it), with every metric of compare/metrics.h and the per-bin values
// as NumPy arrays. An absent metric (compare/report.h: "-" in the table) is None; an absent
// per-bin relative error or z-score is NaN in its array.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "compare/comparison.h"
#include "compare/mc_tallies.h"
#include "core/errors.h"
#include "python/bindings.h"
#include "python/mc_result.h"
#include "resolve/model_request.h"
#include "resolve/value_text.h"

namespace sssval::python {
namespace {

using namespace pybind11::literals;

py::object Optional(const std::optional<double>& x) {
    return x ? py::object(py::float_(*x)) : py::object(py::none());
}

// The metrics of one range; prefix "" for the declared range, "near_" etc. for the bands.
void AddRange(py::dict& d, const std::string& prefix, const RangeMetrics& m) {
    d[py::str(prefix + "l1")] = Optional(m.l1);
    d[py::str(prefix + "l2")] = Optional(m.l2);
    d[py::str(prefix + "max_abs_rel_error")] = Optional(m.max_abs_rel_error);
    d[py::str(prefix + "r_at_max")] = m.r_at_max;
    d[py::str(prefix + "integral_rel_error")] = Optional(m.integral_rel_error);
    d[py::str(prefix + "model_integral")] = m.model_integral;
    d[py::str(prefix + "mc_integral")] = m.mc_integral;
    d[py::str(prefix + "mc_integral_stderr")] = m.mc_integral_stderr;
    d[py::str(prefix + "mc_noise_l1")] = Optional(m.mc_noise_l1);
    d[py::str(prefix + "max_abs_z")] = Optional(m.max_abs_z);
    d[py::str(prefix + "fraction_within_2sigma")] = Optional(m.fraction_within_2sigma);
    d[py::str(prefix + "bins")] = m.bins;
    d[py::str(prefix + "resolved_bins")] = m.resolved_bins;
    d[py::str(prefix + "range")] = py::make_tuple(m.range.min, m.range.max);
    d[py::str(prefix + "flags")] = m.flags;
}

py::dict BinArrays(const std::vector<BinComparison>& bins) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto n = static_cast<py::ssize_t>(bins.size());
    py::array_t<double> r_lo(n), r_hi(n), model(n), model_at_mid(n), mc(n), mc_stderr(n),
        rel_error(n), z_score(n);
    py::array_t<std::uint32_t> flags(n);
    for (py::ssize_t i = 0; i < n; ++i) {
        const BinComparison& b = bins[static_cast<size_t>(i)];
        r_lo.mutable_at(i) = b.mc.r_lo;
        r_hi.mutable_at(i) = b.mc.r_hi;
        model.mutable_at(i) = b.model;
        model_at_mid.mutable_at(i) = b.model_at_mid;
        mc.mutable_at(i) = b.mc.mean;
        mc_stderr.mutable_at(i) = b.mc.std_error;
        rel_error.mutable_at(i) = b.rel_error.value_or(nan);
        z_score.mutable_at(i) = b.z_score.value_or(nan);
        flags.mutable_at(i) = b.flags;
    }
    return py::dict("r_lo"_a = r_lo, "r_hi"_a = r_hi, "model"_a = model,
                    "model_at_mid"_a = model_at_mid, "mc"_a = mc, "mc_stderr"_a = mc_stderr,
                    "rel_error"_a = rel_error, "z_score"_a = z_score, "flags"_a = flags);
}

py::dict Row(const MediumComparison& m, const RowComparison& row, bool transmittance) {
    py::dict d;
    d["medium"] = m.name;
    d["row"] = row.pairing.id;
    d["models"] = ModelNames(row.pairing.models);
    d["mc_tally"] = ToString(row.pairing.tally);
    d["quantity"] = transmittance ? "T" : "R";
    d["description"] = row.pairing.description;
    d["error"] = row.error.empty() ? py::object(py::none()) : py::object(py::str(row.error));
    if (!row.error.empty()) return d;
    const QuantityComparison& q = transmittance ? row.transmittance : row.reflectance;
    d["total_model"] = q.total.model;
    d["total_mc"] = q.total.mc;
    d["total_mc_stderr"] = q.total.mc_stderr;
    d["total_rel_error"] = Optional(q.total.rel_error);
    d["total_z_score"] = Optional(q.total.z_score);
    d["total_flags"] = q.total.flags;
    AddRange(d, "", q.metrics.all);
    AddRange(d, "near_", q.metrics.near);
    AddRange(d, "mid_", q.metrics.mid);
    AddRange(d, "far_", q.metrics.far);
    d["mfp"] = m.MeanFreePath();
    d["bins_detail"] = BinArrays(q.bins);
    return d;
}

// A string ("all" or a comma-separated list) or a list of names, checked as --models is.
std::vector<const ModelInfo*> ResolveModels(const py::object& models) {
    std::string text;
    if (py::isinstance<py::str>(models))
        text = models.cast<std::string>();
    else
        for (const std::string& name : models.cast<std::vector<std::string>>())
            text += (text.empty() ? "" : ",") + name;
    return ResolveModelList("models", text);
}

py::list Compare(const McResultObject& result, const py::object& models,
                 std::pair<double, double> r_range, double max_mc_rel_stderr,
                 const std::optional<std::string>& name) {
    CompareOptions options;
    options.models = ResolveModels(models);
    const std::string range_text = FormatNumber(r_range.first) + "," + FormatNumber(r_range.second);
    if (!(r_range.first >= 0) || !(r_range.second > r_range.first) ||
        !std::isfinite(r_range.second))
        throw BadParameter("r-range", QuoteValue(range_text) +
                                          "must be MIN,MAX in mean free paths, 0 <= MIN < MAX");
    options.range_mfp = {r_range.first, r_range.second};
    if (!(max_mc_rel_stderr > 0))
        throw BadParameter("max-mc-rel-stderr",
                           QuoteValue(FormatNumber(max_mc_rel_stderr)) + "must be > 0");
    options.max_mc_rel_stderr = max_mc_rel_stderr;
    const McResultFile& file = result.file;
    if (!file.medium)
        throw BadParameter(
            "result", QuoteValue(file.dir) + "a layer stack; compare needs one homogeneous layer");
    if (file.partial)
        throw BadParameter("result",
                           QuoteValue(file.dir) + "a partial (interrupted) run; resume it first");
    MediumComparison m;
    {
        py::gil_scoped_release release;
        m = CompareMedium(name.value_or("mc"), *file.medium, McTalliesFromResult(file, false),
                          options);
    }
    py::list rows;
    for (bool transmittance : {false, true})
        for (const RowComparison& row : m.rows)
            if (!transmittance || row.has_transmittance) rows.append(Row(m, row, transmittance));
    return rows;
}

}  // namespace

void BindCompare(py::module_& m) {
    m.def("compare", &Compare, "mc_result"_a, py::kw_only(), "models"_a = "all",
          "r_range"_a = std::pair<double, double>{0.1, 20.0}, "max_mc_rel_stderr"_a = 0.1,
          "name"_a = py::none(),
          "Compares a McResult of one homogeneous layer with the models, as `sssval compare "
          "--mc DIR`: models 'all', 'dipole,bd' or a list; r_range (MIN, MAX) in mean free paths; "
          "max_mc_rel_stderr: bins noisier than this are not 'resolved'. Returns the error "
          "table: one dict per report row and quantity ('R', and 'T' for slab rows that have "
          "it) with row, models, mc_tally, total_rel_error, l1, l2, max_abs_rel_error, the "
          "near_/mid_/far_ band metrics and more (None when absent), and bins_detail: per-bin "
          "arrays r_lo, r_hi, model (annulus average), model_at_mid, mc, mc_stderr, rel_error, "
          "z_score (NaN when absent), flags.");
}

}  // namespace sssval::python
