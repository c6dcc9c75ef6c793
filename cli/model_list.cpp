#include "cli/model_list.h"

#include "cli/parse.h"

namespace sssval::cli {

std::vector<const ModelInfo*> ParseModelList(std::string_view option, const std::string& text) {
    std::vector<const ModelInfo*> models;
    if (text == "all") {
        for (const ModelInfo& info : AllModels()) models.push_back(&info);
        return models;
    }
    std::string known;
    for (const ModelInfo& info : AllModels())
        known += (known.empty() ? "" : ", ") + std::string(info.name);
    for (const std::string& name : SplitList(option, text)) {
        const ModelInfo* info = FindModel(name);
        if (!info)
            throw UsageError(DescribeBadValue(
                option, text, "unknown model '" + name + "' (known: " + known + ", or all)"));
        for (const ModelInfo* seen : models)
            if (seen == info)
                throw UsageError(DescribeBadValue(option, text, "'" + name + "' listed twice"));
        models.push_back(info);
    }
    return models;
}

std::vector<std::string> ParseModelNames(std::string_view option, const std::string& text) {
    std::vector<std::string> names;
    for (const ModelInfo* info : ParseModelList(option, text)) names.emplace_back(info->name);
    return names;
}

}  // namespace sssval::cli
