#include "diffusion/profile.h"

#include <cctype>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"

namespace sssval {

namespace {

constexpr std::pair<unsigned, const char*> kFlagNames[] = {
    {kNotDefined, "not-defined"},
    {kOutsideDomain, "outside-domain"},
    {kNotConverged, "not-converged"},
    {kNearFieldUnreliable, "near-field-unreliable"},
    {kSemiInfiniteOnly, "semi-infinite-only"},
    {kFitOutOfRange, "fit-out-of-range"},
    {kNoSolution, "no-solution"},
    {kOutsideTable, "outside-table"},
    {kTruncatedTotal, "truncated-total"},
};

}  // namespace

std::string DescribeFlags(unsigned flags) {
    if (flags == kValid) return "ok";
    std::string out;
    for (const auto& [bit, name] : kFlagNames) {
        if (!(flags & bit)) continue;
        if (!out.empty()) out += ',';
        out += name;
    }
    return out;
}

std::optional<unsigned> FlagsFromNames(std::string_view names, char separator) {
    if (names == "ok") return kValid;
    unsigned flags = kValid;
    while (true) {
        const size_t end = names.find(separator);
        const std::string_view name = names.substr(0, end);
        bool known = false;
        for (const auto& [bit, flag_name] : kFlagNames)
            if (name == flag_name) {
                flags |= bit;
                known = true;
            }
        if (!known) return std::nullopt;
        if (end == std::string_view::npos) return flags;
        names.remove_prefix(end + 1);
    }
}

const char* ToString(LightPart part) {
    switch (part) {
        case LightPart::kMultiple:
            return "multiple";
        case LightPart::kSingle:
            return "single";
        case LightPart::kTotal:
            return "total";
    }
    return "?";
}

Evaluation Profile::Transmittance(double) const {
    return {0.0, kNotDefined};
}

void CheckIncidence(double theta_i) {
    if (theta_i >= 0.0 && theta_i < 0.5 * std::numbers::pi) return;
    std::ostringstream out;
    out.precision(17);
    out << "theta_i = " << theta_i << ": must be in [0, pi/2) radians";
    throw BadInput(out.str());
}

Evaluation Profile::ReflectanceAt(double x, double y, double theta_i) const {
    CheckIncidence(theta_i);
    return Reflectance(std::hypot(x, y));
}
Evaluation Profile::TotalTransmittance() const {
    return {0.0, kNotDefined};
}

void Profile::Reflectances(std::span<const double> r, std::span<Evaluation> out) const {
    for (size_t i = 0; i < r.size(); ++i) out[i] = Reflectance(r[i]);
}
void Profile::Transmittances(std::span<const double> r, std::span<Evaluation> out) const {
    for (size_t i = 0; i < r.size(); ++i) out[i] = Transmittance(r[i]);
}

void CheckModelName(std::string_view name) {
    const std::string quoted = "model name '" + std::string(name) + "'";
    if (name.empty()) throw BadInput("empty model name");
    if (name.size() > 64) throw BadInput(quoted + ": longer than 64 characters");
    if (!std::isalpha(static_cast<unsigned char>(name[0])))
        throw BadInput(quoted + ": must start with a letter");
    for (char c : name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.')
            throw BadInput(quoted + ": only letters, digits, '_', '-' and '.'");
    if (name == "all" || name == "auto")
        throw BadInput(quoted + ": reserved (--model all, --model auto)");
}

const ModelInfo* FindModel(std::string_view name) {
    for (const ModelInfo& info : AllModels())
        if (info.name == name) return &info;
    return nullptr;
}

std::unique_ptr<Profile> MakeProfile(std::string_view name, const OpticalParams& params,
                                     const ModelOptions& options) {
    const ModelInfo* info = FindModel(name);
    if (!info) throw BadInput("unknown model '" + std::string(name) + "'");
    return MakeProfile(*info, params, options);
}

std::unique_ptr<Profile> MakeProfile(const ModelInfo& model, const OpticalParams& params,
                                     const ModelOptions& options) {
    params.Validate();
    return model.make(params, options);
}

}  // namespace sssval
