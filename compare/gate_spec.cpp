// Reading and validating a gate spec (format in gate_spec.h).
#include "compare/gate_spec.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "compare/mc_tallies.h"
#include "compare/pairing.h"
#include "core/errors.h"
#include "core/format.h"
#include "core/json_locate.h"
#include "core/materials.h"
#include "diffusion/external/plugin_model.h"
#include "diffusion/external/table_model.h"
#include "mc/simulation.h"

namespace sssval {
namespace {

// Keys shared by "defaults" and each case.
#define SSSVAL_GATE_MC_KEYS                                                                       \
    "photons", "target_rel_error", "target_range_mfp", "max_photons", "seed", "bins", "log_bins", \
        "r_min_mfp", "r_max_mfp", "max_mc_rel_stderr"

// A medium read from a file, for the case's label: "mua=0.01 mus=1 g=0.9 eta=1.4 d=2mm".
std::string FormatMedium(const OpticalParams& p) {
    std::string text = "mua=" + FormatSignificant(p.sigma_a, 6) +
                       " mus=" + FormatSignificant(p.sigma_s, 6) +
                       " g=" + FormatSignificant(p.g, 6) + " eta=" + FormatSignificant(p.eta, 6);
    if (!p.IsSemiInfinite()) text += " d=" + FormatSignificant(p.thickness, 6) + "mm";
    return text;
}

class SpecReader {
  public:
    SpecReader(const JsonDocument& doc, std::filesystem::path spec_dir)
        : doc_(doc), spec_dir_(std::move(spec_dir)) {}

    GateSpec Read(const std::string& name) {
        const JsonPointer root;
        doc_.CheckObject(root, {"name", "defaults", "profiles", "plugins", "cases", "checks"});
        // Models from outside the library first: the checks name them (issue 20).
        RegisterUserModels(root);
        GateSpec spec;
        spec.source = name;
        spec.name = doc_.Has(root / "name") ? doc_.String(root / "name") : name;
        McReferenceSettings defaults;
        if (doc_.Has(root / "defaults")) {
            doc_.CheckObject(root / "defaults", {SSSVAL_GATE_MC_KEYS});
            defaults = ReadMc(root / "defaults", defaults);
        }
        const std::size_t cases = doc_.ArraySize(root / "cases");
        for (std::size_t i = 0; i < cases; ++i)
            spec.cases.push_back(ReadCase(root / "cases" / i, defaults, spec.cases));
        const std::size_t checks = doc_.ArraySize(root / "checks");
        for (std::size_t i = 0; i < checks; ++i)
            spec.checks.push_back(ReadCheck(root / "checks" / i, spec.cases));
        return spec;
    }

  private:
    // "profiles": {"NAME": "FILE[#MODEL]"} and "plugins": ["LIB"], paths relative to the spec.
    void RegisterUserModels(const JsonPointer& root) const {
        auto resolve = [this](const std::string& file) {
            const std::filesystem::path path = file;
            return (path.is_absolute() ? path : spec_dir_ / path).lexically_normal().string();
        };
        if (doc_.Has(root / "plugins")) {
            const std::size_t n = doc_.ArraySize(root / "plugins");
            for (std::size_t i = 0; i < n; ++i) {
                const JsonPointer at = root / "plugins" / i;
                const std::string file = doc_.String(at);
                if (file.empty()) doc_.Fail(at, "must not be empty");
                try {
                    RegisterPluginModels(resolve(file));
                } catch (const BadInput& e) {
                    doc_.Fail(at, e.what());
                }
            }
        }
        if (!doc_.Has(root / "profiles")) return;
        const nlohmann::json& profiles = doc_.At(root / "profiles");
        if (!profiles.is_object() || profiles.empty())
            doc_.Fail(root / "profiles", "must be an object {\"NAME\": \"FILE\", ...}");
        for (const auto& [name, value] : profiles.items()) {
            const JsonPointer at = root / "profiles" / name;
            const std::string file = doc_.String(at);
            if (file.empty()) doc_.Fail(at, "must not be empty");
            try {
                RegisterTableModel(name + "=" + resolve(file));
            } catch (const BadInput& e) {
                doc_.Fail(at, e.what());
            }
        }
    }

    RadialRange ReadRange(const JsonPointer& at) const {
        const nlohmann::json& v = doc_.At(at);
        if (!v.is_array() || v.size() != 2) doc_.Fail(at, "must be an array [min, max]");
        const RadialRange range{doc_.Number(at / 0), doc_.Number(at / 1)};
        if (!(range.min >= 0 && range.max > range.min))
            doc_.Fail(at, "must satisfy 0 <= min < max, got [" + FormatSignificant(range.min, 6) +
                              ", " + FormatSignificant(range.max, 6) + "]");
        return range;
    }

    double Positive(const JsonPointer& at) const {
        const double x = doc_.Number(at);
        if (!(x > 0)) doc_.Fail(at, "must be > 0, got " + FormatSignificant(x, 6));
        return x;
    }

    McReferenceSettings ReadMc(const JsonPointer& at, McReferenceSettings mc) const {
        if (doc_.Has(at / "photons")) {
            mc.photons = doc_.Unsigned(at / "photons");
            // The MC's own range, checked here so that the message names FILE:LINE and key.
            if (mc.photons == 0 || mc.photons >= mc::kMaxPhotons)
                doc_.Fail(at / "photons", "must be in [1, 2^63)");
        }
        if (doc_.Has(at / "target_rel_error")) {
            const double e = Positive(at / "target_rel_error");
            if (e >= 1)
                doc_.Fail(at / "target_rel_error", "must be < 1, got " + FormatSignificant(e, 6));
            mc.target_rel_error = e;
        }
        if (doc_.Has(at / "target_range_mfp"))
            mc.target_range_mfp = ReadRange(at / "target_range_mfp");
        if (doc_.Has(at / "max_photons")) {
            mc.max_photons = doc_.Unsigned(at / "max_photons");
            if (mc.max_photons == 0 || mc.max_photons >= mc::kMaxPhotons)
                doc_.Fail(at / "max_photons", "must be in [1, 2^63)");
        }
        if (doc_.Has(at / "seed")) mc.seed = doc_.Unsigned(at / "seed");
        if (doc_.Has(at / "bins")) {
            const std::uint64_t bins = doc_.Unsigned(at / "bins");
            if (bins < 2 || bins > 100000) doc_.Fail(at / "bins", "must be in [2, 100000]");
            mc.bins = static_cast<int>(bins);
        }
        if (doc_.Has(at / "log_bins")) mc.log_bins = doc_.Bool(at / "log_bins");
        if (doc_.Has(at / "r_min_mfp")) mc.r_min_mfp = Positive(at / "r_min_mfp");
        if (doc_.Has(at / "r_max_mfp")) mc.r_max_mfp = Positive(at / "r_max_mfp");
        if (mc.log_bins && mc.r_min_mfp >= mc.r_max_mfp)
            doc_.Fail(doc_.Has(at / "r_min_mfp") ? at / "r_min_mfp" : at / "r_max_mfp",
                      "needs r_min_mfp < r_max_mfp, got " + FormatSignificant(mc.r_min_mfp, 6) +
                          " and " + FormatSignificant(mc.r_max_mfp, 6));
        if (doc_.Has(at / "max_mc_rel_stderr"))
            mc.max_mc_rel_stderr = Positive(at / "max_mc_rel_stderr");
        return mc;
    }

    OpticalParams ReadMedium(const JsonPointer& at, std::string& label) const {
        doc_.CheckObject(
            at, {"material", "mua", "mus", "sigma_s_prime", "g", "eta", "thickness", "eta_below"});
        OpticalParams p;
        std::ostringstream text;
        if (doc_.Has(at / "material")) {
            for (const char* key : {"mua", "mus", "sigma_s_prime", "g"})
                if (doc_.Has(at / key)) doc_.Fail(at / key, "cannot be combined with \"material\"");
            const std::string value = doc_.String(at / "material");
            const std::size_t colon = value.find(':');
            if (colon == std::string::npos)
                doc_.Fail(at / "material",
                          "must be NAME:CHANNEL, e.g. \"skin1:R\", got \"" + value + "\"");
            const std::string channel = value.substr(colon + 1);
            if (channel != "R" && channel != "G" && channel != "B")
                doc_.Fail(at / "material", "channel must be R, G or B, got \"" + channel + "\"");
            try {
                const MeasuredMaterial& m = FindMaterial(value.substr(0, colon));
                p = m.Params(channel == "R"   ? Channel::kRed
                             : channel == "G" ? Channel::kGreen
                                              : Channel::kBlue);
            } catch (const BadInput& e) {
                doc_.Fail(at / "material", e.what());
            }
            text << value;
        } else {
            p.sigma_a = doc_.Number(at / "mua");
            const bool reduced = doc_.Has(at / "sigma_s_prime");
            if (reduced == doc_.Has(at / "mus"))
                doc_.Fail(at / "mus", "give exactly one of \"mus\" and \"sigma_s_prime\"");
            if (reduced) {
                if (doc_.Has(at / "g") && doc_.Number(at / "g") != 0)
                    doc_.Fail(at / "g", "must be 0 (or absent) with \"sigma_s_prime\"");
                p.sigma_s = doc_.Number(at / "sigma_s_prime");
            } else {
                p.sigma_s = doc_.Number(at / "mus");
                p.g = doc_.Number(at / "g");
            }
            p.eta = doc_.Number(at / "eta");
            text << "mua=" << FormatSignificant(p.sigma_a, 6) << (reduced ? " musp=" : " mus=")
                 << FormatSignificant(p.sigma_s, 6) << " g=" << FormatSignificant(p.g, 6);
        }
        if (doc_.Has(at / "eta") && doc_.Has(at / "material")) p.eta = doc_.Number(at / "eta");
        text << " eta=" << FormatSignificant(p.eta, 6);
        if (doc_.Has(at / "thickness")) {
            p.thickness = doc_.NumberOrInfinity(at / "thickness");
            if (!p.IsSemiInfinite()) text << " d=" << FormatSignificant(p.thickness, 6) << "mm";
        }
        if (doc_.Has(at / "eta_below")) {
            p.eta_below = doc_.Number(at / "eta_below");
            text << " eta_below=" << FormatSignificant(*p.eta_below, 6);
        }
        try {
            p.Validate();
        } catch (const BadInput& e) {
            // The message starts with the parameter's name ("g = 1.5: ..."): point at its key
            // when the spec gave it, else at the medium.
            const std::string what = e.what();
            const std::string param = what.substr(0, what.find(" = "));
            const std::string key = param == "sigma_a" ? "mua"
                                    : param == "sigma_s"
                                        ? (doc_.Has(at / "sigma_s_prime") ? "sigma_s_prime" : "mus")
                                        : param;
            doc_.Fail(doc_.Has(at / key) ? at / key : at, "invalid medium: " + what);
        }
        label = text.str();
        return p;
    }

    GateCase ReadCase(const JsonPointer& at, const McReferenceSettings& defaults,
                      const std::vector<GateCase>& earlier) const {
        doc_.CheckObject(at, {"id", "medium", "mco", SSSVAL_GATE_MC_KEYS});
        GateCase c;
        c.line = doc_.Line(at);
        c.id = doc_.String(at / "id");
        if (c.id.empty()) doc_.Fail(at / "id", "must not be empty");
        for (const GateCase& other : earlier)
            if (other.id == c.id)
                doc_.Fail(at / "id", "duplicate case id \"" + c.id + "\" (first on line " +
                                         std::to_string(other.line) + ")");
        if (doc_.Has(at / "mco")) {
            // An MCML run as the reference: its medium is the .mco's (one layer).
            if (doc_.Has(at / "medium"))
                doc_.Fail(at / "medium", "cannot be combined with \"mco\" (the .mco gives it)");
            const std::filesystem::path file = doc_.String(at / "mco");
            if (file.empty()) doc_.Fail(at / "mco", "must not be empty");
            c.mco = (file.is_absolute() ? file : spec_dir_ / file).lexically_normal().string();
            try {
                McoReference ref = McoReferenceFromFile(c.mco);
                c.medium = ref.medium;
                c.mco_tallies = std::make_shared<const McTallies>(std::move(ref.tallies));
            } catch (const BadInput& e) {
                doc_.Fail(at / "mco", e.what());
            }
            c.medium_label = "MCML " + file.filename().string() + ": " + FormatMedium(c.medium);
        } else {
            c.medium = ReadMedium(at / "medium", c.medium_label);
        }
        c.mc = ReadMc(at, defaults);
        if (c.mc.target_rel_error && c.mc.max_photons < 1000)
            doc_.Fail(at / "max_photons", "must be >= 1000 for a target-error run");
        return c;
    }

    template <typename Enum, std::size_t N>
    Enum ReadEnum(const JsonPointer& at, const std::pair<const char*, Enum> (&names)[N]) const {
        const std::string value = doc_.String(at);
        std::string list;
        for (const auto& [name, e] : names) {
            if (value == name) return e;
            list += (list.empty() ? "" : ", ") + std::string(name);
        }
        doc_.Fail(at, "unknown value \"" + value + "\" (expected one of: " + list + ")");
    }

    GateCheck ReadCheck(const JsonPointer& at, const std::vector<GateCase>& cases) const {
        doc_.CheckObject(at,
                         {"case", "model", "metric", "band", "quantity", "r_range_mfp", "bound"});
        GateCheck check;
        check.line = doc_.Line(at);
        const std::string case_id = doc_.String(at / "case");
        const auto found = std::find_if(cases.begin(), cases.end(),
                                        [&](const GateCase& c) { return c.id == case_id; });
        if (found == cases.end()) doc_.Fail(at / "case", "no case has id \"" + case_id + "\"");
        check.case_index = static_cast<std::size_t>(found - cases.begin());

        check.model = doc_.String(at / "model");
        std::string known;
        bool valid_model = false;
        for (const Pairing& row : MakePairings(AllModelInfos())) {
            valid_model = valid_model || row.id == check.model;
            known += (known.empty() ? "" : ", ") + row.id;
        }
        if (!valid_model)
            doc_.Fail(at / "model", "unknown model \"" + check.model + "\" (known: " + known + ")");

        static constexpr std::pair<const char*, GateMetric> kMetrics[] = {
            {"total_rel_error", GateMetric::kTotalRelError},
            {"integral_rel_error", GateMetric::kIntegralRelError},
            {"l1", GateMetric::kL1},
            {"l2", GateMetric::kL2},
            {"max_rel_error", GateMetric::kMaxRelError},
            {"max_abs_z", GateMetric::kMaxAbsZ},
        };
        check.metric = ReadEnum(at / "metric", kMetrics);
        static constexpr std::pair<const char*, GateBand> kBands[] = {
            {"all", GateBand::kAll},
            {"near", GateBand::kNear},
            {"mid", GateBand::kMid},
            {"far", GateBand::kFar},
        };
        if (doc_.Has(at / "band")) check.band = ReadEnum(at / "band", kBands);
        static constexpr std::pair<const char*, GateQuantity> kQuantities[] = {
            {"R", GateQuantity::kReflectance},
            {"T", GateQuantity::kTransmittance},
        };
        if (doc_.Has(at / "quantity")) check.quantity = ReadEnum(at / "quantity", kQuantities);
        if (check.quantity == GateQuantity::kTransmittance) {
            if (found->medium.IsSemiInfinite())
                doc_.Fail(at / "quantity",
                          "T needs a slab, but case \"" + case_id + "\" is semi-infinite");
            bool slab_model = false;
            for (const Pairing& row : MakePairings(AllModelInfos()))
                if (row.id == check.model)
                    for (const ModelInfo* m : row.models)
                        slab_model = slab_model || m->handles_slab;
            if (!slab_model)
                doc_.Fail(at / "quantity",
                          "model \"" + check.model + "\" does not model slab transmittance");
        }
        if (doc_.Has(at / "r_range_mfp")) check.r_range_mfp = ReadRange(at / "r_range_mfp");
        if (check.r_range_mfp.min >= found->mc.r_max_mfp)
            doc_.Fail(at / "r_range_mfp", "starts beyond the case's r_max_mfp = " +
                                              FormatSignificant(found->mc.r_max_mfp, 6));

        check.bound = doc_.Number(at / "bound");
        if (check.bound < 0)
            doc_.Fail(at / "bound", "must be >= 0, got " + FormatSignificant(check.bound, 6));
        return check;
    }

    const JsonDocument& doc_;
    std::filesystem::path spec_dir_;  ///< relative .mco paths start here
};

#undef SSSVAL_GATE_MC_KEYS

}  // namespace

const char* ToString(GateMetric metric) {
    switch (metric) {
        case GateMetric::kTotalRelError:
            return "total_rel_error";
        case GateMetric::kIntegralRelError:
            return "integral_rel_error";
        case GateMetric::kL1:
            return "l1";
        case GateMetric::kL2:
            return "l2";
        case GateMetric::kMaxRelError:
            return "max_rel_error";
        case GateMetric::kMaxAbsZ:
            return "max_abs_z";
    }
    return "?";
}

const char* ToString(GateBand band) {
    switch (band) {
        case GateBand::kAll:
            return "all";
        case GateBand::kNear:
            return "near";
        case GateBand::kMid:
            return "mid";
        case GateBand::kFar:
            return "far";
    }
    return "?";
}

const char* ToString(GateQuantity quantity) {
    return quantity == GateQuantity::kReflectance ? "R" : "T";
}

std::string GateCheck::Title() const {
    std::string title = model + " " + ToString(quantity) + " " + ToString(metric);
    if (metric != GateMetric::kTotalRelError)
        title += std::string(" ") + ToString(band) + " [" + FormatSignificant(r_range_mfp.min, 6) +
                 "," + FormatSignificant(r_range_mfp.max, 6) + ") mfp";
    return title;
}

GateSpec LoadGateSpec(const std::string& path) {
    const JsonDocument doc = JsonDocument::Load(path, kGateSpecLimits);
    return SpecReader(doc, std::filesystem::path(path).parent_path()).Read(path);
}

GateSpec ParseGateSpec(std::string text, std::string name) {
    const JsonDocument doc = JsonDocument::Parse(std::move(text), name);
    return SpecReader(doc, std::filesystem::path(name).parent_path()).Read(name);
}

}  // namespace sssval
