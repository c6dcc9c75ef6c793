// sssval.mc, sssval.load_mc and the McResult class (issue 12).
//
// sssval.mc builds an MC configuration in the schema of `sssval mc --config FILE`
// (mc/run/config.h) from its keywords, or a one-layer medium from the CLI's medium keywords
// (python/medium_keywords.h), and runs it with RunMc as `sssval mc` does: the same seed and photon
// count give bitwise the CLI's numbers, for any thread count. The result is read back through
// the texts of summary.json, rd.csv and tt.csv (ParseMcResult), exactly as `sssval compare`
// reads a result directory.
//
// Interrupts: the GIL is released during the run; every ~0.1 s the run's calling thread takes
// it back briefly to let Python handle signals (PyErr_CheckSignals). Ctrl-C stops the run at
// the next chunk boundary (McRunControl::stop_requested) and raises KeyboardInterrupt; the
// exception's `result` attribute holds the partial result (result.partial is True), or None
// when no chunk had finished.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/format.h"
#include "core/json_locate.h"
#include "core/output_directory.h"
#include "mc/run/config.h"
#include "mc/run/output.h"
#include "mc/run/run_loop.h"
#include "python/bindings.h"
#include "python/mc_result.h"
#include "python/medium_keywords.h"
#include "resolve/value_text.h"

namespace sssval::python {
namespace {

using namespace pybind11::literals;

py::tuple Pair(const mc::Estimate& e) {
    return py::make_tuple(e.mean, e.std_error);
}

py::array_t<double> Array(const std::vector<double>& v) {
    return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

// rd.csv's (or tt.csv's) columns as arrays, named as in the file.
py::dict BinsDict(const std::vector<McRadialBin>& bins, const std::string& q) {
    std::vector<double> columns[9];
    for (const McRadialBin& b : bins) {
        const double row[9] = {b.r_lo,
                               b.r_hi,
                               b.r,
                               b.total.mean,
                               b.total.std_error,
                               b.single.mean,
                               b.single.std_error,
                               b.multiple.mean,
                               b.multiple.std_error};
        for (int c = 0; c < 9; ++c) columns[c].push_back(row[c]);
    }
    const std::array<std::string, 9> names = McRadialColumns(q);
    py::dict d;
    for (int c = 0; c < 9; ++c) d[py::str(names[c])] = Array(columns[c]);
    return d;
}

// The means (stderr_part false) or standard errors of a tally, as an array of its shape.
py::object Estimates(const std::vector<std::vector<mc::Estimate>>& grid, bool stderr_part) {
    const size_t rows = grid.size(), cols = rows ? grid.front().size() : 0;
    py::array_t<double> a({static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)});
    auto view = a.mutable_unchecked<2>();
    for (size_t i = 0; i < rows; ++i)
        for (size_t j = 0; j < cols; ++j)
            view(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) =
                stderr_part ? grid[i][j].std_error : grid[i][j].mean;
    return a;
}

py::object Estimates(const std::vector<mc::Estimate>& v, bool stderr_part) {
    std::vector<double> x;
    for (const mc::Estimate& e : v) x.push_back(stderr_part ? e.std_error : e.mean);
    return Array(x);
}

// The run's texts read back as a result directory would be (no files involved).
McResultFile ReadBack(const McRunRecord& record) {
    McResultTexts texts;
    texts.summary_json = McSummaryJson(record).dump(2);
    texts.rd_csv = McRdCsv(record);
    if (!record.config.simulation.stack.IsSemiInfinite()) texts.tt_csv = McTtCsv(record);
    return ParseMcResult("<sssval.mc>", texts);
}

// Python's signal handlers, run from the MC's calling thread (the GIL taken for the call).
// Latches: once a handler raised, the run stops and the exception is kept for after it.
class PythonInterrupts {
  public:
    bool Poll() {
        if (error_) return true;
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) error_.emplace();  // fetches KeyboardInterrupt (or other)
        return error_.has_value();
    }
    std::optional<py::error_already_set>& error() { return error_; }

  private:
    std::optional<py::error_already_set> error_;
};

// The tally keywords (the "tallies" object of the config schema) and the stop keywords.
constexpr const char* kTallyKeywords[] = {
    "r_max",       "bins",      "log_bins", "r_min",  "angle_bins", "xy_bins",   "xy_half_width",
    "xy_multiple", "path_bins", "path_max", "z_bins", "dz",         "alpha_bins"};
constexpr const char* kTopKeywords[] = {"layers",   "n_above",  "n_below",   "source",  "estimator",
                                        "boundary", "roulette", "max_steps", "photons", "seed"};
constexpr const char* kStopKeywords[][2] = {{"target_rel_error", "target_rel_error"},
                                            {"r_range", "r_range"},
                                            {"time_limit", "time_limit_seconds"}};

std::vector<std::string> KnownKeywords() {
    std::vector<std::string> known = {"config", "threads", "out", "progress"};
    for (const char* k : kTopKeywords) known.push_back(k);
    for (const char* k : kTallyKeywords) known.push_back(k);
    for (const auto& k : kStopKeywords) known.push_back(k[0]);
    for (const NumericMediumKeyword& k : kNumericMediumKeywords) known.push_back(k.name);
    known.push_back("material");
    return known;
}

// A misspelt keyword is an error (Python's TypeError for an unexpected keyword), with a hint.
void CheckKeywords(const py::kwargs& kwargs) {
    const std::vector<std::string> known = KnownKeywords();
    for (const auto& item : kwargs) {
        const std::string name = item.first.cast<std::string>();
        if (std::find(known.begin(), known.end(), name) != known.end()) continue;
        throw py::type_error("sssval.mc: unknown keyword '" + name + "' (did you mean '" +
                             NearestWord(name, known) + "'?)");
    }
}

McConfig BuildConfig(const py::kwargs& kwargs) {
    nlohmann::ordered_json json = nlohmann::ordered_json::object();
    if (kwargs.contains("config") && !kwargs["config"].is_none()) {
        json = ToJson(kwargs["config"], "config");
        if (!json.is_object()) throw BadInput("config: must be a dict (the --config schema)");
    }
    for (const char* k : kTopKeywords)
        if (kwargs.contains(k) && !kwargs[k].is_none()) json[k] = ToJson(kwargs[k], k);
    for (const char* k : kTallyKeywords)
        if (kwargs.contains(k) && !kwargs[k].is_none()) json["tallies"][k] = ToJson(kwargs[k], k);
    for (const auto& k : kStopKeywords)
        if (kwargs.contains(k[0]) && !kwargs[k[0]].is_none())
            json["stop"][k[1]] = ToJson(kwargs[k[0]], k[0]);

    MediumRequest medium;
    bool medium_given = false;
    for (const NumericMediumKeyword& k : kNumericMediumKeywords) {
        if (!kwargs.contains(k.name) || kwargs[k.name].is_none()) continue;
        medium.*k.member = kwargs[k.name].cast<double>();
        medium_given = true;
    }
    if (kwargs.contains("material") && !kwargs["material"].is_none()) {
        medium.material = kwargs["material"].cast<std::string>();
        medium_given = true;
    }
    if (medium_given && json.contains("layers"))
        throw BadInput(
            "layers: give either layers or the medium keywords (mua, mus, ..., material), not "
            "both");

    McConfig config;
    // Indented: each key on its own line, so a message's line number points at it.
    const JsonDocument doc =
        JsonDocument::Parse(json.dump(2), "sssval.mc", kMcConfigFileLimits.max_depth);
    ReadMcConfig(doc, JsonPointer(""), config);
    if (medium_given) {
        SetSingleMedium(ResolveSingleMedium(medium).params, config.simulation);
    } else if (config.simulation.stack.layers.empty()) {
        throw BadInput(
            "no medium: give mua with mus (or sigma_s_prime, or material='NAME:C'), or layers");
    }
    ValidateMcConfig(config);
    return config;
}

McResultObject RunMcFromPython(const py::kwargs& kwargs) {
    CheckKeywords(kwargs);
    const McConfig config = BuildConfig(kwargs);
    McRunControl control;
    const long long threads = kwargs.contains("threads") && !kwargs["threads"].is_none()
                                  ? kwargs["threads"].cast<long long>()
                                  : 0;
    if (threads < 0 || threads > 4096)
        throw BadParameter("threads",
                           QuoteValue(std::to_string(threads)) + "must be an integer in [0, 4096]");
    control.threads = static_cast<int>(threads);
    control.handle_signals = false;  // Python owns SIGINT; see PythonInterrupts
    control.progress = kwargs.contains("progress") && py::bool_(kwargs["progress"]);
    if (config.stop.target_rel_error && !McRangeHasBins(config))
        throw BadParameter("r-range", "no radial bin lies in the range");
    std::optional<std::string> out;
    if (kwargs.contains("out") && !kwargs["out"].is_none())
        out = py::str(kwargs["out"]).cast<std::string>();
    std::optional<OutputDirectory> out_dir;
    if (out) {
        out_dir.emplace("out", *out);
        control.checkpoint_path = *out + "/checkpoint.json";  // as `sssval mc --out DIR`
    }
    PythonInterrupts interrupts;
    control.stop_requested = [&interrupts] { return interrupts.Poll(); };

    McRunOutcome outcome;
    {
        py::gil_scoped_release release;
        outcome = RunMc(config, McRunState{}, control);
        if (out && outcome.state.tally.photons() > 0) {
            WriteMcOutputs(*out, outcome.record);
            out_dir->Keep();
        }
    }
    std::optional<McResultObject> result;
    if (outcome.state.tally.photons() > 0)
        result = McResultObject{ReadBack(outcome.record), outcome.record.results};
    if (interrupts.error()) {
        py::error_already_set& error = *interrupts.error();
        // Attach the partial result to the exception (KeyboardInterrupt has a __dict__).
        try {
            error.value().attr("result") = result ? py::cast(std::move(*result)) : py::none();
        } catch (const py::error_already_set&) {
        }
        error.restore();
        throw py::error_already_set();
    }
    return std::move(*result);  // photons > 0: nothing interrupted a run of >= 1 photon
}

void BindResultClass(py::module_& m) {
    py::class_<McResultObject> c(m, "McResult",
                                 "A Monte Carlo result (sssval.mc or sssval.load_mc). Totals are "
                                 "(mean, stderr) tuples, fractions of the incident power; Rd "
                                 "excludes the specular reflection (r_specular). Profiles are "
                                 "dicts of NumPy arrays named as the columns of rd.csv / tt.csv "
                                 "(r in mm, values in mm^-2).");
    auto total = [&c](const char* name, mc::Estimate McResultFile::*member, const char* doc) {
        c.def_property_readonly(
            name, [member](const McResultObject& r) { return Pair(r.file.*member); }, doc);
    };
    total("rd", &McResultFile::rd, "total diffuse reflectance (mean, stderr), specular excluded");
    total("rd_single", &McResultFile::rd_single, "reflectance after exactly one scattering");
    total("rd_multiple", &McResultFile::rd_multiple, "reflectance after two or more");
    total("rd_unscattered", &McResultFile::rd_unscattered, "reflected without scattering");
    total("rd_overflow", &McResultFile::rd_overflow, "reflected beyond r_max (in rd, not binned)");
    total("tt", &McResultFile::tt, "total transmittance");
    total("tt_single", &McResultFile::tt_single, "transmitted after exactly one scattering");
    total("tt_multiple", &McResultFile::tt_multiple, "transmitted after two or more");
    total("tt_unscattered", &McResultFile::tt_unscattered, "ballistic transmittance");
    total("tt_overflow", &McResultFile::tt_overflow, "transmitted beyond r_max");
    total("r_specular", &McResultFile::r_specular, "first-surface specular reflection");
    total("absorbed", &McResultFile::absorbed, "absorbed, all layers");
    c.def_property_readonly("absorbed_per_layer", [](const McResultObject& r) {
        py::list l;
        for (const mc::Estimate& e : r.file.absorbed_per_layer) l.append(Pair(e));
        return l;
    });
    c.def_property_readonly("photons", [](const McResultObject& r) { return r.file.photons; });
    c.def_property_readonly("seed", [](const McResultObject& r) { return r.file.seed; });
    c.def_property_readonly("events", [](const McResultObject& r) { return r.file.events; });
    c.def_property_readonly("wall_seconds",
                            [](const McResultObject& r) { return r.file.wall_seconds; });
    c.def_property_readonly(
        "partial", [](const McResultObject& r) { return r.file.partial; },
        "True for an interrupted run (the photons done are a complete run of that count)");
    c.def_property_readonly(
        "stop_reason", [](const McResultObject& r) { return r.file.stop_reason; },
        "photons, target_rel_error, time_limit or interrupted");
    c.def_property_readonly("is_slab", [](const McResultObject& r) { return r.file.IsSlab(); });
    c.def_property_readonly(
        "dir", [](const McResultObject& r) { return r.file.dir; },
        "the directory it was loaded from ('<sssval.mc>' for a run in this process)");
    c.def_property_readonly(
        "rd_profile", [](const McResultObject& r) { return BinsDict(r.file.rd_bins, "rd"); },
        "Rd(r): r_lo, r_hi, r, rd, rd_stderr, rd_single, rd_single_stderr, rd_multiple, "
        "rd_multiple_stderr");
    c.def_property_readonly(
        "tt_profile",
        [](const McResultObject& r) -> py::object {
            if (!r.file.IsSlab()) return py::none();
            return BinsDict(r.file.tt_bins, "tt");
        },
        "T(r) of a slab (the columns of tt.csv), None for a semi-infinite medium");
    c.def_property_readonly(
        "a_z",
        [](const McResultObject& r) -> py::object {
            if (!r.results || r.results->a_z.empty()) return py::none();
            return py::dict("edges"_a = Array(r.results->z_edges),
                            "a_z"_a = Estimates(r.results->a_z, false),
                            "a_z_stderr"_a = Estimates(r.results->a_z, true),
                            "overflow"_a = Pair(r.results->a_z_overflow));
        },
        "absorption A(z) per mm of depth (a_z.csv) of a run with z_bins and dz; overflow: the "
        "fraction absorbed below the last bin. None otherwise and for a loaded result");
    c.def_property_readonly(
        "a_rz",
        [](const McResultObject& r) -> py::object {
            if (!r.results || r.results->a_rz.empty()) return py::none();
            return py::dict("r_lo"_a = Array(r.results->r_lo), "r_hi"_a = Array(r.results->r_hi),
                            "z_edges"_a = Array(r.results->z_edges),
                            "a_rz"_a = Estimates(r.results->a_rz, false),
                            "a_rz_stderr"_a = Estimates(r.results->a_rz, true),
                            "r_overflow"_a = Estimates(r.results->a_rz_r_overflow, false),
                            "r_overflow_stderr"_a = Estimates(r.results->a_rz_r_overflow, true));
        },
        "absorption A(r, z) per mm^3 ([radial bin, z bin], a_rz.csv) of a run with z_bins; "
        "r_overflow: the fraction absorbed at r >= r_max per z bin. None otherwise and for a "
        "loaded result");
    // A binned Rd or Tt tally of mc::Results (None when off, and for a loaded result, which
    // has no mc::Results): its edges under their keys, then q (the CSV's value column, "rd"
    // or "tt") and q_stderr.
    struct EdgesKey {
        const char* key;
        std::vector<double> mc::Results::*member;
    };
    auto binned = [&c]<class Cells>(const char* name, const char* q, std::vector<EdgesKey> edges,
                                    Cells mc::Results::*member, const char* doc) {
        c.def_property_readonly(
            name,
            [member, q, edges](const McResultObject& r) -> py::object {
                // A semi-infinite run tallies no transmission (tt.csv and tt_*.csv are not
                // written either).
                const bool transmission = q[0] == 't';
                if (!r.results || (*r.results.*member).empty() ||
                    (transmission && !r.file.IsSlab()))
                    return py::none();
                const Cells& cells = *r.results.*member;
                py::dict d;
                for (const EdgesKey& e : edges) d[py::str(e.key)] = Array(*r.results.*e.member);
                d[py::str(q)] = Estimates(cells, false);
                d[py::str(std::string(q) + "_stderr")] = Estimates(cells, true);
                return d;
            },
            doc);
    };
    binned("rd_angle", "rd",
           {{"theta_lo", &mc::Results::theta_lo}, {"theta_hi", &mc::Results::theta_hi}},
           &mc::Results::rd_angle,
           "Rd(r, theta) (mm^-2 sr^-1, [radial bin, angle bin]) of a run with angle_bins; None "
           "otherwise and for a loaded result");
    binned("rd_xy", "rd", {{"edges", &mc::Results::xy_edges}}, &mc::Results::rd_xy,
           "Rd(x, y) (mm^-2, [iy, ix]) of a run with xy_bins; None otherwise and for a loaded "
           "result");
    binned("rd_xy_multiple", "rd", {{"edges", &mc::Results::xy_edges}},
           &mc::Results::rd_xy_multiple,
           "the multiply scattered part of Rd(x, y) (two or more scattering events; mm^-2, "
           "[iy, ix], the cells of rd_xy; rd_xy.csv's rd_multiple) of a run with xy_bins and "
           "xy_multiple=True; None otherwise and for a loaded result");
    binned("rd_path", "rd", {{"edges", &mc::Results::path_edges}}, &mc::Results::rd_path,
           "Rd by path length (per mm) of a run with path_bins; None otherwise and for a loaded "
           "result");
    // By exit angle: "edges" for the 1-d tallies, "alpha_edges" for the [radial bin, alpha
    // bin] grids.
    const std::vector<EdgesKey> alpha = {{"edges", &mc::Results::alpha_edges}};
    const std::vector<EdgesKey> r_alpha = {{"alpha_edges", &mc::Results::alpha_edges}};
    binned("rd_alpha", "rd", alpha, &mc::Results::rd_alpha,
           "Rd by exit angle alpha (per sr, all radii; rd_alpha.csv; edges in radians) of a run "
           "with alpha_bins. None otherwise and for a loaded result");
    binned("tt_alpha", "tt", alpha, &mc::Results::tt_alpha,
           "Tt by exit angle alpha (per sr; tt_alpha.csv) of a slab run with alpha_bins. None "
           "otherwise and for a loaded result");
    binned("rd_r_alpha", "rd", r_alpha, &mc::Results::rd_r_alpha,
           "Rd(r, alpha) per mm^2 per sr ([radial bin, alpha bin]; rd_r_alpha.csv) of a run "
           "with alpha_bins. None otherwise and for a loaded result");
    binned("tt_r_alpha", "tt", r_alpha, &mc::Results::tt_r_alpha,
           "Tt(r, alpha) per mm^2 per sr ([radial bin, alpha bin]; tt_r_alpha.csv) of a slab "
           "run with alpha_bins. None otherwise and for a loaded result");
    c.def_property_readonly(
        "config", [](const McResultObject& r) { return FromJson(McConfigToJson(r.file.config)); },
        "the resolved configuration, in the --config schema (re-runnable: sssval.mc(config=...))");
    c.def_property_readonly(
        "summary", [](const McResultObject& r) { return FromJson(r.file.summary); },
        "the whole summary.json as a dict");
    c.def("__repr__", [](const McResultObject& r) {
        return "<sssval.McResult " + std::to_string(r.file.photons) +
               " photons, Rd = " + FormatNumber(r.file.rd.mean) + " +- " +
               FormatNumber(r.file.rd.std_error) + (r.file.partial ? ", partial" : "") + ">";
    });
}

}  // namespace

void BindMc(py::module_& m) {
    BindResultClass(m);
    m.def("mc", &RunMcFromPython,
          "Runs the Monte Carlo as `sssval mc` does and returns a McResult.\n"
          "Medium: layers=[{'mua':..,'mus':..,'g':..,'n':..,'thickness':..}, ...] with n_above, "
          "n_below (the --config schema), or the CLI's medium keywords mua, mus, sigma_s_prime, "
          "g, eta, thickness, eta_below, material='NAME:C'. config=dict: a whole --config "
          "object (the other keywords override it).\n"
          "Run: photons, seed, threads (0 = all cores; the result does not depend on it), "
          "target_rel_error, r_range=(a, b), time_limit (s), progress (stderr line), out=DIR "
          "(also write summary.json, rd.csv, ... and checkpoint.json there).\n"
          "Tallies: r_max, bins, log_bins, r_min, angle_bins, xy_bins, xy_half_width, "
          "xy_multiple (rd_xy_multiple), path_bins, path_max, z_bins, dz (A(z), A(r, z)), "
          "alpha_bins (by exit angle); "
          "source={...}, estimator, boundary, roulette, max_steps.\n"
          "The GIL is released during the run. Ctrl-C (SIGINT) stops it at the next chunk "
          "boundary and raises KeyboardInterrupt whose attribute `result` is the partial "
          "McResult (partial=True, stop_reason 'interrupted'), or None if no photon was done.");
    m.def(
        "load_mc",
        [](const std::string& dir) {
            return McResultObject{LoadMcResult(dir), {}};
        },
        "dir"_a, "Reads an `sssval mc` result directory (summary.json, rd.csv, tt.csv).");
}

}  // namespace sssval::python
