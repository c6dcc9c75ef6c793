// Report rows: which MC tally each model is compared against (rules in pairing.h).
#include "compare/pairing.h"

#include <stdexcept>

#include "core/errors.h"

namespace sssval {

const char* ToString(McTally tally) {
    switch (tally) {
        case McTally::kTotal:
            return "total";
        case McTally::kMultiple:
            return "multiple";
        case McTally::kSingle:
            return "single";
    }
    return "?";
}

std::vector<const ModelInfo*> AllModelInfos() {
    std::vector<const ModelInfo*> models;
    for (const ModelInfo& info : AllModels()) models.push_back(&info);
    return models;
}

std::vector<std::string> AllModelNames() {
    return ModelNames(AllModelInfos());
}

std::vector<std::string> ModelNames(std::span<const ModelInfo* const> models) {
    std::vector<std::string> names;
    for (const ModelInfo* info : models) names.emplace_back(info->name);
    return names;
}

std::string JoinModelNames(std::span<const ModelInfo* const> models) {
    std::string out;
    for (const ModelInfo* info : models) out += (out.empty() ? "" : "+") + info->name;
    return out;
}

std::vector<Pairing> MakePairings(std::span<const ModelInfo* const> models) {
    const ModelInfo* single = FindModel(kSingleScatteringModel);
    if (!single) throw std::logic_error("the single-scattering model is not registered");
    std::vector<Pairing> rows;
    for (const ModelInfo* info : models) {
        const std::string& name = info->name;
        switch (info->part) {
            case LightPart::kMultiple:
                rows.push_back({name,
                                {info},
                                McTally::kMultiple,
                                "multiple-scattering model vs MC multiply-scattered light"});
                rows.push_back({name + kSingleScatteringSuffix,
                                {info, single},
                                McTally::kTotal,
                                "model + exact single-scattering term (ss-exact) vs MC total"});
                rows.push_back({name + "@total",
                                {info},
                                McTally::kTotal,
                                name == "dipole"
                                    ? "classical dipole alone vs MC total, as the thesis used it"
                                    : "model alone vs MC total (as the thesis used the dipole)"});
                break;
            case LightPart::kSingle:
                rows.push_back({name,
                                {info},
                                McTally::kSingle,
                                "single-scattering term vs MC singly-scattered light"});
                break;
            case LightPart::kTotal:
                rows.push_back({name, {info}, McTally::kTotal, "total-light model vs MC total"});
                break;
        }
    }
    return rows;
}

CombinedProfile::CombinedProfile(const Pairing& pairing, const OpticalParams& params,
                                 const ModelOptions& options) {
    for (const ModelInfo* info : pairing.models) {
        profiles_.push_back(MakeProfile(*info, params, options));
        extra_flags_.push_back(!params.IsSemiInfinite() && !info->handles_slab ? kSemiInfiniteOnly
                                                                               : kValid);
    }
}

template <typename Get>
Evaluation CombinedProfile::Sum(const Get& get) const {
    Evaluation sum{0.0, kValid};
    bool defined = false;
    for (size_t i = 0; i < profiles_.size(); ++i) {
        const Evaluation e = get(*profiles_[i]);
        if (e.flags & kNotDefined) continue;
        defined = true;
        sum.value += e.value;
        sum.flags |= e.flags | extra_flags_[i];
    }
    if (!defined) return {0.0, kNotDefined};
    return sum;
}

Evaluation CombinedProfile::Reflectance(double r) const {
    return Sum([r](const Profile& p) { return p.Reflectance(r); });
}
Evaluation CombinedProfile::Transmittance(double r) const {
    return Sum([r](const Profile& p) { return p.Transmittance(r); });
}
Evaluation CombinedProfile::TotalReflectance() const {
    return Sum([](const Profile& p) { return p.TotalReflectance(); });
}
Evaluation CombinedProfile::TotalTransmittance() const {
    return Sum([](const Profile& p) { return p.TotalTransmittance(); });
}

}  // namespace sssval
