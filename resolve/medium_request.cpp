#include "resolve/medium_request.h"

#include <cctype>
#include <cmath>

#include "core/errors.h"
#include "core/format.h"
#include "core/materials.h"
#include "resolve/value_text.h"

namespace sssval {
namespace {

// A given value checked against a domain; the messages say what the quantity is and its unit
// so that one line is enough to fix the command.
double Checked(const char* parameter, double value, bool ok, const char* requirement) {
    if (!ok) throw BadParameter(parameter, QuoteValue(FormatNumber(value)) + requirement);
    return value;
}

std::string Lower(std::string_view text) {
    std::string out(text);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

double CheckedG(double g) {
    return Checked("g", g, std::abs(g) < 1, "must satisfy |g| < 1");
}

// eta, thickness and eta_below, which presets and custom media share, then the backstop.
void ApplyCommon(const MediumRequest& r, NamedMedium& medium) {
    OpticalParams& p = medium.params;
    if (r.eta) p.eta = Checked("eta", *r.eta, *r.eta > 0, "must be > 0 (n_medium / n_outside)");
    p.thickness = kInfinity;
    if (r.thickness)
        p.thickness = Checked("thickness", *r.thickness, *r.thickness > 0,
                              "must be > 0 mm (or inf for a semi-infinite medium)");
    if (r.eta_below) {
        if (p.IsSemiInfinite())
            throw BadParameter("eta-below", QuoteValue(FormatNumber(*r.eta_below)) +
                                                "needs a finite {thickness} (a slab)");
        p.eta_below = Checked("eta-below", *r.eta_below, *r.eta_below > 0,
                              "must be > 0 (n_medium / n_below)");
    }
    // Every parameter was checked above; Validate() is the backstop that ties the message to
    // the medium should OpticalParams ever grow a rule the checks here do not know.
    try {
        p.Validate();
    } catch (const BadInput& e) {
        throw BadInput("medium " + medium.label + ": " + e.what());
    }
}

NamedMedium Custom(const MediumRequest& r) {
    if (!r.mua)
        throw BadParameter("mua",
                           "missing; give {mua} with {mus} or {sigma-s-prime}, or {material}");
    if (!r.mus && !r.sigma_s_prime)
        throw BadParameter("mus", "missing; give {mus} or {sigma-s-prime} with {mua}");
    NamedMedium medium{"custom", r.custom_source, {}};
    OpticalParams& p = medium.params;
    p.sigma_a = Checked("mua", *r.mua, *r.mua >= 0, "must be >= 0 (sigma_a, mm^-1)");
    p.g = r.g ? CheckedG(*r.g) : 0.0;
    if (r.mus) {
        p.sigma_s = Checked("mus", *r.mus, *r.mus >= 0, "must be >= 0 (sigma_s, mm^-1)");
    } else {
        const double reduced = Checked("sigma-s-prime", *r.sigma_s_prime, *r.sigma_s_prime >= 0,
                                       "must be >= 0 (sigma_s', mm^-1)");
        p.sigma_s = reduced / (1.0 - p.g);
        if (!std::isfinite(p.sigma_s))
            throw BadParameter("sigma-s-prime", QuoteValue(FormatNumber(reduced)) +
                                                    "sigma_s = sigma_s' / (1 - g) overflows");
    }
    if (!(p.SigmaTReduced() > 0))
        throw BadParameter("mua", QuoteValue(FormatNumber(p.sigma_a)) +
                                      "the medium must interact: sigma_a + (1 - g) sigma_s "
                                      "must be > 0");
    p.eta = 1.0;
    ApplyCommon(r, medium);
    return medium;
}

std::vector<NamedMedium> Presets(const MediumRequest& r) {
    const std::string& text = *r.material;
    const std::string quoted = QuoteValue(text);
    std::vector<NamedMedium> media;
    for (const std::string& item : SplitValueList("material", text)) {
        const size_t colon = item.find(':');
        const std::string name = item.substr(0, colon);
        const MeasuredMaterial* material = nullptr;
        try {
            material = &FindMaterial(name);
        } catch (const BadInput&) {
            throw BadParameter("material", quoted + "unknown material '" + name +
                                               "' (known: " + MaterialNames() + ")");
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
                throw BadParameter("material",
                                   quoted + "unknown channel '" + channel + "' (use R, G or B)");
        }
        for (Channel channel : channels) {
            NamedMedium medium{Lower(material->name) + ":" + ToString(channel),
                               "Jensen et al. 2001 measured table (docs/formulas.md section "
                               "10.3; pbrt-v3 values, eta per Mitsuba, sigma_s' with g = 0)",
                               material->Params(channel)};
            if (r.g) {
                const double g = CheckedG(*r.g);
                medium.params.sigma_s = medium.params.sigma_s / (1.0 - g);  // keeps sigma_s'
                medium.params.g = g;
                medium.source += "; g from --g, sigma_s = sigma_s' / (1 - g)";
            }
            if (r.eta) medium.source += "; eta from --eta";
            ApplyCommon(r, medium);
            media.push_back(std::move(medium));
        }
    }
    return media;
}

}  // namespace

std::vector<NamedMedium> ResolveMedia(const MediumRequest& r) {
    if (r.mus && r.sigma_s_prime)
        throw BadParameter("sigma-s-prime", QuoteValue(FormatNumber(*r.sigma_s_prime)) +
                                                "cannot be combined with {mus} (give one of them)");
    if (r.material) {
        for (const auto& [name, value] :
             {std::pair{"mua", &r.mua}, {"mus", &r.mus}, {"sigma-s-prime", &r.sigma_s_prime}})
            if (*value)
                throw BadParameter("material", QuoteValue(*r.material) +
                                                   "cannot be combined with {" + name +
                                                   "} (the preset sets the coefficients)");
        return Presets(r);
    }
    return {Custom(r)};
}

NamedMedium ResolveSingleMedium(const MediumRequest& r) {
    std::vector<NamedMedium> media = ResolveMedia(r);
    if (media.size() != 1)
        throw BadParameter("material", QuoteValue(r.material.value_or("")) + "describes " +
                                           std::to_string(media.size()) +
                                           " media; give one channel, e.g. skin1:R");
    return std::move(media.front());
}

}  // namespace sssval
