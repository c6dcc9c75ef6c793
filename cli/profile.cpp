// `sssval profile`: evaluates diffusion models at given radii and writes CSV
// (docs/design.md#the-command-line, issue 2 section 3).
//
// Models: a list, all, or auto (issue 4 section 3, cli/model_auto.h): with
// `--model auto --max-error E` each medium gets the cheapest report row whose validated error
// (from the sweep error table, default data/model_errors.json) is <= E; the choice and its
// evidence go to stderr and into the provenance block, and the columns are the union of the
// chosen rows' models (a row "bd+ss" is the sum of the bd and ss-exact columns). When no row
// qualifies for a medium, nothing is written and the exit status is 1, naming the closest row.
//
// Output: a provenance block of "# key: value" lines (program, version, git revision, every
// resolved option, every medium with exact numbers), then the header row
//   r[,medium],<model>...[,t_<model>...],<model>_flags...[,t_<model>_flags...]
// and one row per medium and radius; with --total, rows whose r cell is "total" hold the
// totals. A value the model does not define (kNotDefined, e.g. T of a semi-infinite-only
// model) is an empty cell; the flags cells say "ok" or list the reasons, '|'-separated.
// Everything is computed before anything is written, so bad input leaves no output behind.
#include "diffusion/profile.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "cli/medium_options.h"
#include "cli/model_auto.h"
#include "cli/model_list.h"
#include "cli/output.h"
#include "cli/parse.h"
#include "cli/subcommands.h"
#include "cli/user_models.h"
#include "core/errors.h"
#include "mc/run/config.h"
#include "resolve/model_request.h"

namespace sssval::cli {
namespace {

constexpr long long kMaxRadii = 1000000;  // a bound on output size, not on physics

struct ProfileSettings {
    std::string models = "all";
    std::string r_list;
    std::string r_min = "0", r_max = "10", bins = "101";
    bool log_spacing = false;
    CLI::Option* r_list_option = nullptr;
    std::vector<CLI::Option*> range_options;
    MediumOptions medium;
    bool transmittance = false, total = false;
    std::string moments = "exact";
    std::string qd_ratio = FormatNumber(ModelOptions{}.qd_ratio);
    std::string qd_schedule = "complete";
    std::string qd_nu_min = FormatNumber(ModelOptions{}.qd_nu_min);
    std::string poles = std::to_string(ModelOptions{}.poles);
    std::string pbd_samples = std::to_string(ModelOptions{}.pbd_samples);
    bool no_pbd_kappa = false;
    std::string quadrature_tol = FormatNumber(ModelOptions{}.quadrature_rel_tol);
    std::string out;
    CLI::Option* out_option = nullptr;
    std::string incidence_angle;  // degrees; empty = normal incidence
    ModelAutoOptions model_auto;
};

// --incidence-angle in degrees, [0, 90); 0 when not given.
double ResolveIncidence(const ProfileSettings& s) {
    if (s.incidence_angle.empty()) return 0.0;
    const double deg = ParseNumber("--incidence-angle", s.incidence_angle);
    if (!(deg >= 0 && deg < 90))
        throw UsageError(
            DescribeBadValue("--incidence-angle", s.incidence_angle, "must be in [0, 90) degrees"));
    // The oblique values are Rd(x, y; theta_i) alone: no model has an oblique T or total.
    if (deg != 0 && s.transmittance)
        throw UsageError(DescribeBadValue("--incidence-angle", s.incidence_angle,
                                          "cannot be combined with --transmittance (T is of "
                                          "normal incidence only)"));
    if (deg != 0 && s.total)
        throw UsageError(DescribeBadValue("--incidence-angle", s.incidence_angle,
                                          "cannot be combined with --total (totals are of "
                                          "normal incidence only)"));
    return deg;
}

// Radii in mm: an explicit list, or bins points from r_min to r_max inclusive (evenly or
// geometrically spaced); with neither, the docs/formulas.md#104-dipole-profiles radii, or none when
// only totals are asked for.
std::vector<double> ResolveRadii(const ProfileSettings& s) {
    bool range = false;
    for (const CLI::Option* option : s.range_options) range = range || option->count() > 0;
    if (s.r_list_option->count() > 0) {
        if (range)
            throw UsageError(DescribeBadValue("--r", s.r_list,
                                              "cannot be combined with --r-min, --r-max, --bins "
                                              "or --log (give a list or a range)"));
        std::vector<double> radii = ParseNumberList("--r", s.r_list);
        for (double r : radii) CheckProfileRadius("r", r, s.r_list);
        return radii;
    }
    if (!range) return s.total ? std::vector<double>{} : std::vector<double>{0.01, 0.1, 1.0, 10.0};

    const double r_min = ParseNumber("--r-min", s.r_min);
    if (r_min < 0) throw UsageError(DescribeBadValue("--r-min", s.r_min, "must be >= 0 (mm)"));
    const double r_max = ParseNumber("--r-max", s.r_max);
    if (r_max < r_min)
        throw UsageError(
            DescribeBadValue("--r-max", s.r_max, "must be >= --r-min (" + s.r_min + ")"));
    const long long bins = ParseInteger("--bins", s.bins, 1, kMaxRadii);
    // The empty range is the fault of --r-max (its default is 10 mm), not of --bins.
    if (bins > 1 && r_max == r_min)
        throw UsageError(DescribeBadValue(
            "--r-max", s.r_max,
            "must be > --r-min (" + s.r_min + ") for --bins " + s.bins + " radii"));
    if (s.log_spacing && r_min <= 0)
        throw UsageError(DescribeBadValue("--r-min", s.r_min, "must be > 0 with --log"));
    std::vector<double> radii(static_cast<size_t>(bins));
    for (long long i = 0; i < bins; ++i) {
        const double t = bins == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(bins - 1);
        radii[static_cast<size_t>(i)] =
            s.log_spacing
                // In logs: r_max / r_min may overflow (1e-300 to 1e300).
                ? std::exp(std::log(r_min) + (std::log(r_max) - std::log(r_min)) * t)
                : r_min + (r_max - r_min) * t;
    }
    radii.back() = r_max;  // exact end point, whatever the rounding of the last step
    return radii;
}

ModelOptions ResolveModelOptions(const ProfileSettings& s) {
    ModelOptions options;
    options.moments = ResolveMomentMethod(s.moments);
    options.qd_ratio = ParseNumber("--qd-ratio", s.qd_ratio);
    if (!(options.qd_ratio > 1))
        throw UsageError(DescribeBadValue("--qd-ratio", s.qd_ratio, "must be > 1"));
    if (s.qd_schedule == "complete")
        options.qd_schedule = QdSchedule::kComplete;
    else if (s.qd_schedule == "thesis")
        options.qd_schedule = QdSchedule::kThesisPeak;
    else
        throw UsageError(
            DescribeBadValue("--qd-schedule", s.qd_schedule, "must be complete or thesis"));
    options.qd_nu_min = ParseNumber("--qd-nu-min", s.qd_nu_min);
    if (options.qd_nu_min < 0)
        throw UsageError(
            DescribeBadValue("--qd-nu-min", s.qd_nu_min, "must be >= 0 (mm^2; 0 = automatic)"));
    options.poles = static_cast<int>(ParseInteger("--poles", s.poles, -1, 100000));
    options.pbd_samples =
        static_cast<int>(ParseInteger("--pbd-samples", s.pbd_samples, 1, 1000000));
    options.pbd_kappa = !s.no_pbd_kappa;
    options.quadrature_rel_tol = ParseNumber("--quad-tol", s.quadrature_tol);
    if (!(options.quadrature_rel_tol > 0 && options.quadrature_rel_tol < 1))
        throw UsageError(DescribeBadValue("--quad-tol", s.quadrature_tol, "must be in (0, 1)"));
    return options;
}

std::string FlagsCell(unsigned flags) {
    std::string text = DescribeFlags(flags);
    for (char& c : text)
        if (c == ',') c = '|';
    return text;
}

// The cell of one evaluation; a model that returns NaN or Inf is a bug, reported as such
// (exit status 1) rather than written into a file that claims to be a reference.
std::string ValueCell(const Evaluation& e, const ModelInfo& model, const NamedMedium& medium,
                      const std::string& where) {
    // Beyond a table's radii the value is not defined either (never extrapolated).
    if (e.flags & (kNotDefined | kOutsideTable)) return "";
    if (!std::isfinite(e.value))
        throw std::runtime_error("model " + std::string(model.name) + " returned " +
                                 FormatNumber(e.value) + " for " + medium.label + " at " + where +
                                 " (a bug in the model; nothing was written)");
    return FormatNumber(e.value);
}

void WriteProvenance(std::ostream& out, const ProfileSettings& s,
                     const std::vector<const ModelInfo*>& models, const std::vector<double>& radii,
                     const ModelOptions& options, const std::vector<NamedMedium>& media,
                     double incidence_deg) {
    WriteProgramProvenance(out, "profile");
    WriteProvenanceLine(out, "units",
                        "r in mm; Rd and T in mm^-2 (exitance per unit incident "
                        "power); totals dimensionless");
    WriteProvenanceLine(
        out, "incidence",
        incidence_deg == 0
            ? std::string("normally incident pencil beam")
            : "pencil beam at " + FormatNumber(incidence_deg) +
                  " deg in the medium above, travelling towards +x; Rd at (x, y) = (r, 0), "
                  "downstream in the plane of incidence, per unit power that entered (a "
                  "model without a direction dependence: its R(r), at the distance)");
    WriteProvenanceLine(out, "specular",
                        "excluded: Rd and T are diffuse; the first-surface "
                        "specular reflection is reported per medium below");
    std::string names;
    for (const ModelInfo* m : models) names += (names.empty() ? "" : ",") + std::string(m->name);
    WriteProvenanceLine(out, "models", names);
    if (s.models == "auto") {
        // Which row each medium got, and why; the row's profile is the sum of its columns.
        const std::vector<std::string>& lines = s.model_auto.ProvenanceLines();
        for (size_t i = 0; i < lines.size(); ++i)
            WriteProvenanceLine(out, "model_auto[" + std::to_string(i) + "]", lines[i]);
        WriteProvenanceLine(
            out, "model_auto.use",
            "a chosen row M+ss is the sum of the M and ss-exact columns; M@total and "
            "burley are one column");
    }
    for (const ModelInfo* m : models)
        WriteProvenanceLine(out, "model[" + std::string(m->name) + "]",
                            std::string(m->title) + "; light: " + ToString(m->part) + "; slabs: " +
                                (m->handles_slab ? "yes" : "no (semi-infinite-only)"));
    WriteProvenanceLine(out, "moments", ToString(options.moments));
    WriteProvenanceLine(out, "qd_ratio", FormatNumber(options.qd_ratio));
    WriteProvenanceLine(out, "qd_schedule", s.qd_schedule);
    WriteProvenanceLine(out, "qd_nu_min",
                        FormatNumber(options.qd_nu_min) + " mm^2 (0 = 1e-4/sigma_t'^2)");
    WriteProvenanceLine(out, "poles", std::to_string(options.poles) + " (-1 = automatic)");
    WriteProvenanceLine(out, "pbd_samples", std::to_string(options.pbd_samples));
    WriteProvenanceLine(out, "pbd_kappa", options.pbd_kappa ? "on" : "off");
    WriteProvenanceLine(out, "quadrature_rel_tol", FormatNumber(options.quadrature_rel_tol));
    WriteProvenanceLine(out, "radii",
                        std::to_string(radii.size()) + (s.r_list_option->count() > 0 ? " (--r list)"
                                                        : radii.empty() ? " (totals only)"
                                                        : s.log_spacing ? " (geometric)"
                                                                        : " (even)"));
    WriteProvenanceLine(out, "transmittance", s.transmittance ? "yes" : "no");
    WriteProvenanceLine(out, "total", s.total ? "yes (rows with r = total)" : "no");
    WriteMediaProvenance(out, media);
    for (size_t i = 0; i < media.size(); ++i)
        WriteProvenanceLine(out, "medium[" + std::to_string(i) + "].r_specular",
                            FormatNumber(FresnelReflectance(1.0, 1.0 / media[i].params.eta)) +
                                " (normal incidence, not in Rd)");
    WriteProvenanceLine(out, "flags",
                        "<model>_flags: ok, or the reasons '|'-separated; an "
                        "empty value cell is a quantity the model does not define");
}

int RunProfile(ProfileSettings& s) {
    const bool automatic = s.models == "auto";
    std::vector<const ModelInfo*> models;
    if (!automatic) {
        s.model_auto.RejectUnused();
        models = ParseModelList("--model", s.models);
    }
    const std::vector<NamedMedium> media = s.medium.Resolve();
    const std::vector<double> radii = ResolveRadii(s);
    const ModelOptions options = ResolveModelOptions(s);
    const double incidence_deg = ResolveIncidence(s);
    const double theta_i = RadiansOf(incidence_deg);  // as the MC's source takes it
    if (s.out_option->count() > 0 && s.out.empty())
        throw UsageError(DescribeBadValue("--out", s.out, "empty file name"));
    if (s.transmittance)
        for (const NamedMedium& m : media) CheckTransmittanceMedium(m);
    // Last of the checks: it prints each medium's choice, so bad input must be found first.
    if (automatic) models = s.model_auto.Resolve(media, incidence_deg);

    std::ostringstream csv;
    WriteProvenance(csv, s, models, radii, options, media, incidence_deg);
    const bool several = media.size() > 1;
    csv << "r" << (several ? ",medium" : "");
    for (const ModelInfo* m : models) csv << ',' << m->name;
    if (s.transmittance)
        for (const ModelInfo* m : models) csv << ",t_" << m->name;
    for (const ModelInfo* m : models) csv << ',' << m->name << "_flags";
    if (s.transmittance)
        for (const ModelInfo* m : models) csv << ",t_" << m->name << "_flags";
    csv << '\n';

    for (const NamedMedium& medium : media) {
        std::vector<std::unique_ptr<Profile>> profiles;
        for (const ModelInfo* m : models) {
            profiles.push_back(PrepareProfile(*m, medium, options));
        }
        // Models that do not treat slabs still answer for one, as a semi-infinite medium.
        const unsigned slab_flag = medium.params.IsSemiInfinite() ? 0u : kSemiInfiniteOnly;
        auto write_row = [&](const std::string& r_text, auto&& reflect, auto&& transmit) {
            std::vector<Evaluation> rs, ts;
            for (size_t k = 0; k < models.size(); ++k) {
                rs.push_back(reflect(*profiles[k]));
                if (!models[k]->handles_slab) rs.back().flags |= slab_flag;
                if (s.transmittance) {
                    ts.push_back(transmit(*profiles[k]));
                    if (!models[k]->handles_slab) ts.back().flags |= slab_flag;
                }
            }
            csv << r_text << (several ? "," + medium.label : "");
            const std::string where = "r = " + r_text;
            for (size_t k = 0; k < models.size(); ++k)
                csv << ',' << ValueCell(rs[k], *models[k], medium, where);
            for (size_t k = 0; k < ts.size(); ++k)
                csv << ',' << ValueCell(ts[k], *models[k], medium, "T " + where);
            for (const Evaluation& e : rs) csv << ',' << FlagsCell(e.flags);
            for (const Evaluation& e : ts) csv << ',' << FlagsCell(e.flags);
            csv << '\n';
        };
        for (double r : radii)
            write_row(
                FormatNumber(r),
                [r, theta_i, incidence_deg](const Profile& p) {
                    return incidence_deg == 0 ? p.Reflectance(r) : p.ReflectanceAt(r, 0.0, theta_i);
                },
                [r](const Profile& p) { return p.Transmittance(r); });
        if (s.total)
            write_row(
                "total", [](const Profile& p) { return p.TotalReflectance(); },
                [](const Profile& p) { return p.TotalTransmittance(); });
    }

    if (s.out_option->count() > 0) {
        WriteFileAtomically("--out", s.out, csv.str());
    } else {
        const std::string text = csv.str();
        std::fwrite(text.data(), 1, text.size(), stdout);
        if (std::fflush(stdout) != 0) throw std::runtime_error("cannot write to standard output");
    }
    return 0;
}

}  // namespace

Action AddProfileCommand(CLI::App& app) {
    CLI::App* sub = app.add_subcommand(
        "profile",
        "Evaluate diffusion models at given radii; CSV to stdout or --out FILE.\n"
        "Example: sssval profile --model dipole,bd,qd --material skin1:R --r 0.1,1,3 --total\n"
        "         sssval profile --model auto --max-error 0.15 --material skin1 --r 0.1,1,3");
    auto s = std::make_shared<ProfileSettings>();
    std::string known;
    for (const ModelInfo& info : AllModels())
        known += (known.empty() ? "" : ", ") + std::string(info.name);
    sub->add_option("--model", s->models,
                    "models, comma-separated, or all: " + known +
                        "; or auto: per medium the cheapest validated model (needs --max-error)")
        ->capture_default_str()
        ->type_name("LIST");
    s->r_list_option = sub->add_option("--r", s->r_list,
                                       "radii (mm, >= 0), comma-separated; default 0.01,0.1,1,10 "
                                       "unless a range or only --total is given")
                           ->default_str("0.01,0.1,1,10")
                           ->type_name("LIST")
                           ->group("Radii");
    s->range_options = {
        sub->add_option("--r-min", s->r_min, "smallest radius of a range (mm)")
            ->capture_default_str()
            ->type_name("NUM")
            ->group("Radii"),
        sub->add_option("--r-max", s->r_max, "largest radius of a range (mm), included")
            ->capture_default_str()
            ->type_name("NUM")
            ->group("Radii"),
        sub->add_option("--bins", s->bins, "number of radii in the range, end points included")
            ->capture_default_str()
            ->type_name("INT")
            ->group("Radii"),
        sub->add_flag("--log", s->log_spacing, "geometric spacing of the range (default: even)")
            ->group("Radii"),
    };
    sub->add_option("--incidence-angle", s->incidence_angle,
                    "a pencil beam at this polar angle (degrees in [0, 90), in the medium above, "
                    "travelling towards +x): Rd at (x, y) = (r, 0) downstream, as "
                    "Rd(x, y; theta_i) for a directional model (dirpole) and R(r) for the "
                    "others; with --model auto the choice is made at this angle [default: 0, "
                    "normal incidence]")
        ->type_name("DEG");
    s->model_auto.AddTo(*sub);
    s->medium.AddTo(*sub);
    sub->add_flag("--transmittance", s->transmittance,
                  "add t_<model> columns: T(r) at the bottom of a slab (default: off)");
    sub->add_flag("--total", s->total,
                  "add rows with r = total: total R (and T) per model (default: off)");
    sub->add_option("--moments", s->moments,
                    "Fresnel moments: exact (quadrature) or fit (d'Eon-Irving)")
        ->capture_default_str()
        ->type_name("exact|fit")
        ->group("Model options");
    sub->add_option("--qd-ratio", s->qd_ratio, "QD geometric time ratio s > 1 (golden ratio)")
        ->capture_default_str()
        ->type_name("NUM")
        ->group("Model options");
    sub->add_option("--qd-schedule", s->qd_schedule,
                    "QD time schedule: complete, or thesis (nu_peak as the largest variance)")
        ->capture_default_str()
        ->type_name("complete|thesis")
        ->group("Model options");
    sub->add_option("--qd-nu-min", s->qd_nu_min, "QD smallest variance (mm^2); 0 = 1e-4/sigma_t'^2")
        ->capture_default_str()
        ->type_name("NUM")
        ->group("Model options");
    sub->add_option("--poles", s->poles,
                    "image pairs for slabs (QD, multipole, ext); -1 = automatic")
        ->capture_default_str()
        ->type_name("INT")
        ->group("Model options");
    sub->add_option("--pbd-samples", s->pbd_samples, "PBD deterministic depth samples")
        ->capture_default_str()
        ->type_name("INT")
        ->group("Model options");
    sub->add_flag("--no-pbd-kappa", s->no_pbd_kappa,
                  "PBD without the kappa correction (default: kappa on)")
        ->group("Model options");
    sub->add_option("--quad-tol", s->quadrature_tol,
                    "relative tolerance of exact quadratures (ext)")
        ->capture_default_str()
        ->type_name("NUM")
        ->group("Model options");
    s->out_option =
        sub->add_option("--out", s->out, "write the CSV to FILE (atomically) instead of stdout")
            ->default_str("stdout")
            ->type_name("FILE");
    return WithUserModels(*sub, [s] { return RunProfile(*s); });
}

}  // namespace sssval::cli
