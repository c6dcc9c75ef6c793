#include "cli/model_list.h"

#include "cli/parse.h"
#include "resolve/model_request.h"

namespace sssval::cli {

std::vector<const ModelInfo*> ParseModelList(std::string_view option, const std::string& text) {
    return ResolveModelList(std::string(WithoutDashes(option)), text);
}

}  // namespace sssval::cli
