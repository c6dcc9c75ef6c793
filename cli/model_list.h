#pragma once
// The --model / --models value every subcommand (and the Python module) takes: "all", or
// names of diffusion/'s registry, comma-separated, each once.

#include <string>
#include <string_view>
#include <vector>

#include "diffusion/profile.h"

namespace sssval::cli {

/// \brief The models of an option's value, in the order given ("all": every registered model,
///        in report order).
/// \throws BadParameter naming the option and the value: an unknown name (with the known ones),
///         a name listed twice, an empty item
std::vector<const ModelInfo*> ParseModelList(std::string_view option, const std::string& text);

}  // namespace sssval::cli
