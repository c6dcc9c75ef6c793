#include "cli/medium_options.h"

#include <cctype>
#include <cmath>
#include <stdexcept>

#include "cli/output.h"
#include "cli/parse.h"
#include "cli/subcommands.h"
#include "core/materials.h"

namespace sssval::cli {
namespace {

// A given value checked against a domain; the messages say what the quantity is and its unit
// so that one line is enough to fix the command.
double Parse(const std::string& option, const std::string& text, bool (*ok)(double),
             const char* requirement, Infinity infinity = Infinity::kRejected) {
    const double value = ParseNumber(option, text, infinity);
    if (!ok(value)) throw UsageError(DescribeBadValue(option, text, requirement));
    return value;
}

bool NonNegative(double v) {
    return v >= 0;
}
bool Positive(double v) {
    return v > 0;
}
bool AnisotropyOk(double v) {
    return std::abs(v) < 1;
}

std::string Lower(std::string_view text) {
    std::string out(text);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

}  // namespace

void MediumOptions::AddTo(CLI::App& command) {
    auto add = [&](const char* name, Value& value, const char* description,
                   const char* default_text, const char* type) {
        value.option = command.add_option(name, value.text, description)
                           ->type_name(type)
                           ->default_str(default_text)
                           ->group("Medium");
    };
    add("--mua", mua_,
        "absorption coefficient sigma_a (mm^-1, >= 0); no default: required unless --material", "",
        "NUM");
    add("--mus", mus_,
        "scattering coefficient sigma_s (mm^-1, >= 0); no default: this or --sigma-s-prime "
        "is required unless --material",
        "", "NUM");
    add("--sigma-s-prime", sigma_s_prime_,
        "reduced scattering coefficient sigma_s' (mm^-1, >= 0) instead of --mus, "
        "sigma_s = sigma_s' / (1 - g); no default",
        "", "NUM");
    add("--g", g_,
        "Henyey-Greenstein mean cosine, |g| < 1; with --sigma-s-prime or --material sigma_s' "
        "is kept and sigma_s = sigma_s' / (1 - g)",
        "0", "NUM");
    add("--eta", eta_, "relative index n_medium / n_outside at the top surface (> 0)",
        "1, or the material's", "NUM");
    add("--material", material_,
        ("Jensen et al. 2001 preset NAME[:R|G|B] instead of --mua/--mus (no channel: all "
         "three; a comma list for several; names any case; no default): " +
         MaterialNames())
            .c_str(),
        "", "NAME[:C]");
    add("--thickness", thickness_, "slab thickness (mm, > 0); inf: semi-infinite", "inf", "NUM");
    add("--eta-below", eta_below_,
        "relative index n_medium / n_below at the bottom face of a slab (> 0)", "--eta", "NUM");
}

bool MediumOptions::AnyGiven() const {
    for (const Value* v :
         {&mua_, &mus_, &sigma_s_prime_, &g_, &eta_, &material_, &thickness_, &eta_below_})
        if (v->Given()) return true;
    return false;
}

NamedMedium MediumOptions::Custom() const {
    if (!mua_.Given())
        throw UsageError("--mua: missing; give --mua with --mus or --sigma-s-prime, or --material");
    if (!mus_.Given() && !sigma_s_prime_.Given())
        throw UsageError("--mus: missing; give --mus or --sigma-s-prime with --mua");
    NamedMedium medium{"custom", "command line", {}};
    OpticalParams& p = medium.params;
    p.sigma_a = Parse("--mua", mua_.text, NonNegative, "must be >= 0 (sigma_a, mm^-1)");
    p.g = g_.Given() ? Parse("--g", g_.text, AnisotropyOk, "must satisfy |g| < 1") : 0.0;
    if (mus_.Given()) {
        p.sigma_s = Parse("--mus", mus_.text, NonNegative, "must be >= 0 (sigma_s, mm^-1)");
    } else {
        const double reduced = Parse("--sigma-s-prime", sigma_s_prime_.text, NonNegative,
                                     "must be >= 0 (sigma_s', mm^-1)");
        p.sigma_s = reduced / (1.0 - p.g);
        if (!std::isfinite(p.sigma_s))
            throw UsageError(DescribeBadValue("--sigma-s-prime", sigma_s_prime_.text,
                                              "sigma_s = sigma_s' / (1 - g) overflows"));
    }
    if (!(p.SigmaTReduced() > 0))
        throw UsageError(DescribeBadValue(
            "--mua", mua_.text, "the medium must interact: sigma_a + (1 - g) sigma_s must be > 0"));
    p.eta = 1.0;
    ApplyCommon(medium);
    return medium;
}

std::vector<NamedMedium> MediumOptions::Presets() const {
    std::vector<NamedMedium> media;
    for (const std::string& item : SplitList("--material", material_.text)) {
        const size_t colon = item.find(':');
        const std::string name = item.substr(0, colon);
        const MeasuredMaterial* material = nullptr;
        try {
            material = &FindMaterial(name);
        } catch (const std::invalid_argument&) {
            throw UsageError(DescribeBadValue(
                "--material", material_.text,
                "unknown material '" + name + "' (known: " + MaterialNames() + ")"));
        }
        std::vector<Channel> channels = {Channel::kRed, Channel::kGreen, Channel::kBlue};
        if (colon != std::string::npos) {
            const std::string channel = item.substr(colon + 1);
            if (channel == "R" || channel == "r")
                channels = {Channel::kRed};
            else if (channel == "G" || channel == "g")
                channels = {Channel::kGreen};
            else if (channel == "B" || channel == "b")
                channels = {Channel::kBlue};
            else
                throw UsageError(
                    DescribeBadValue("--material", material_.text,
                                     "unknown channel '" + channel + "' (use R, G or B)"));
        }
        for (Channel channel : channels) {
            NamedMedium medium{Lower(material->name) + ":" + ToString(channel),
                               "Jensen et al. 2001 measured table (docs/formulas.md section "
                               "10.3; pbrt-v3 values, eta per Mitsuba, sigma_s' with g = 0)",
                               material->Params(channel)};
            if (g_.Given()) {
                const double g = Parse("--g", g_.text, AnisotropyOk, "must satisfy |g| < 1");
                medium.params.sigma_s = medium.params.sigma_s / (1.0 - g);  // keeps sigma_s'
                medium.params.g = g;
                medium.source += "; g from --g, sigma_s = sigma_s' / (1 - g)";
            }
            if (eta_.Given()) medium.source += "; eta from --eta";
            ApplyCommon(medium);
            media.push_back(std::move(medium));
        }
    }
    return media;
}

void MediumOptions::ApplyCommon(NamedMedium& medium) const {
    OpticalParams& p = medium.params;
    if (eta_.Given())
        p.eta = Parse("--eta", eta_.text, Positive, "must be > 0 (n_medium / n_outside)");
    p.thickness = kInfinity;
    if (thickness_.Given())
        p.thickness =
            Parse("--thickness", thickness_.text, Positive,
                  "must be > 0 mm (or inf for a semi-infinite medium)", Infinity::kAllowed);
    if (eta_below_.Given()) {
        if (p.IsSemiInfinite())
            throw UsageError(DescribeBadValue("--eta-below", eta_below_.text,
                                              "needs a finite --thickness (a slab)"));
        p.eta_below =
            Parse("--eta-below", eta_below_.text, Positive, "must be > 0 (n_medium / n_below)");
    }
    // Every option was checked above; Validate() is the backstop that ties the message to the
    // medium should OpticalParams ever grow a rule the options do not know.
    try {
        p.Validate();
    } catch (const std::invalid_argument& e) {
        throw UsageError("medium " + medium.label + ": " + e.what());
    }
}

std::vector<NamedMedium> MediumOptions::Resolve() const {
    if (mus_.Given() && sigma_s_prime_.Given())
        throw UsageError(DescribeBadValue("--sigma-s-prime", sigma_s_prime_.text,
                                          "cannot be combined with --mus (give one of them)"));
    if (material_.Given()) {
        for (const auto& [name, value] :
             {std::pair{"--mua", &mua_}, {"--mus", &mus_}, {"--sigma-s-prime", &sigma_s_prime_}})
            if (value->Given())
                throw UsageError(DescribeBadValue("--material", material_.text,
                                                  std::string("cannot be combined with ") + name +
                                                      " (the preset sets the coefficients)"));
        return Presets();
    }
    return {Custom()};
}

NamedMedium MediumOptions::ResolveSingle() const {
    std::vector<NamedMedium> media = Resolve();
    if (media.size() != 1)
        throw UsageError(DescribeBadValue("--material", material_.text,
                                          "describes " + std::to_string(media.size()) +
                                              " media; give one channel, e.g. skin1:R"));
    return std::move(media.front());
}

void WriteMediaProvenance(std::ostream& out, std::span<const NamedMedium> media) {
    WriteProvenanceLine(out, "media", std::to_string(media.size()));
    for (size_t i = 0; i < media.size(); ++i) {
        const NamedMedium& m = media[i];
        const OpticalParams& p = m.params;
        const std::string key = "medium[" + std::to_string(i) + "]";
        WriteProvenanceLine(out, key, m.label);
        WriteProvenanceLine(out, key + ".source", m.source);
        std::string params = "sigma_a=" + FormatNumber(p.sigma_a) +
                             " sigma_s=" + FormatNumber(p.sigma_s) + " g=" + FormatNumber(p.g) +
                             " eta=" + FormatNumber(p.eta) +
                             " thickness=" + FormatNumber(p.thickness);
        if (!p.IsSemiInfinite()) params += " eta_below=" + FormatNumber(p.EtaBelow());
        WriteProvenanceLine(out, key + ".params", params + " (mm^-1, mm)");
        WriteProvenanceLine(out, key + ".derived",
                            "sigma_s_prime=" + FormatNumber(p.SigmaSReduced()) +
                                " albedo_reduced=" + FormatNumber(p.AlbedoReduced()) +
                                " mean_free_path=" + FormatNumber(p.MeanFreePath()) +
                                " (1/sigma_t', mm)");
    }
}

nlohmann::json MediumToJson(const NamedMedium& medium) {
    const OpticalParams& p = medium.params;
    nlohmann::json j;
    j["label"] = medium.label;
    j["source"] = medium.source;
    j["sigma_a_per_mm"] = p.sigma_a;
    j["sigma_s_per_mm"] = p.sigma_s;
    j["g"] = p.g;
    j["eta"] = p.eta;
    // JSON has no infinity: a semi-infinite medium has thickness null.
    j["thickness_mm"] = p.IsSemiInfinite() ? nlohmann::json(nullptr) : nlohmann::json(p.thickness);
    j["eta_below"] = p.IsSemiInfinite() ? nlohmann::json(nullptr) : nlohmann::json(p.EtaBelow());
    j["sigma_s_prime_per_mm"] = p.SigmaSReduced();
    j["albedo_reduced"] = p.AlbedoReduced();
    j["mean_free_path_mm"] = p.MeanFreePath();
    return j;
}

nlohmann::json MediaToJson(std::span<const NamedMedium> media) {
    nlohmann::json array = nlohmann::json::array();
    for (const NamedMedium& medium : media) array.push_back(MediumToJson(medium));
    return array;
}

}  // namespace sssval::cli
