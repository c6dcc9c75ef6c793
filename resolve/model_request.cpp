#include "resolve/model_request.h"

#include <cmath>

#include "core/errors.h"
#include "resolve/value_text.h"

namespace sssval {

std::vector<const ModelInfo*> ResolveModelList(const std::string& parameter,
                                               const std::string& text) {
    std::vector<const ModelInfo*> models;
    if (text == "all") {
        for (const ModelInfo& info : AllModels()) models.push_back(&info);
        return models;
    }
    std::string known;
    for (const ModelInfo& info : AllModels())
        known += (known.empty() ? "" : ", ") + std::string(info.name);
    for (const std::string& name : SplitValueList(parameter, text)) {
        const ModelInfo* info = FindModel(name);
        if (!info)
            throw BadParameter(parameter, QuoteValue(text) + "unknown model '" + name +
                                              "' (known: " + known + ", or all)");
        for (const ModelInfo* seen : models)
            if (seen == info)
                throw BadParameter(parameter, QuoteValue(text) + "'" + name + "' listed twice");
        models.push_back(info);
    }
    return models;
}

MomentMethod ResolveMomentMethod(const std::string& text) {
    if (text == "exact") return MomentMethod::Exact;
    if (text == "fit") return MomentMethod::Fit;
    throw BadParameter("moments", QuoteValue(text) + "must be exact or fit");
}

std::unique_ptr<Profile> PrepareProfile(const ModelInfo& model, const NamedMedium& medium,
                                        const ModelOptions& options) {
    try {
        return MakeProfile(model, medium.params, options);
    } catch (const BadParameter&) {
        throw;  // about an option of the model, not this medium
    } catch (const BadInput& e) {
        throw BadParameter("model",
                           "'" + model.name + "' for medium " + medium.label + ": " + e.what());
    }
}

void CheckProfileRadius(const std::string& parameter, double r, std::string_view text) {
    if (!std::isfinite(r))
        throw BadParameter(parameter, QuoteValue(text) + "must be a finite number");
    if (r < 0)
        throw BadParameter(parameter,
                           QuoteValue(text) + "radius " + FormatNumber(r) + " must be >= 0 (mm)");
}

void CheckTransmittanceMedium(const NamedMedium& medium) {
    if (medium.params.IsSemiInfinite())
        throw BadParameter("transmittance", "needs a slab; give a finite {thickness}");
}

}  // namespace sssval
