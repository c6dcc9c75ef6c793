#pragma once
// The models a user names (a --model/--models value, a Python model argument): "all", or
// names of diffusion/'s registry, comma-separated, each once, resolved once into ModelInfo
// pointers (issue 27, part 3) for every front end.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "diffusion/profile.h"
#include "resolve/medium_request.h"

namespace sssval {

/// \brief The models of a value, in the order given ("all": every registered model, in report
///        order).
/// \param parameter what the CLI calls the option without its dashes ("model", "models")
/// \throws BadParameter naming the parameter and the value: an unknown name (with the known
///         ones), a name listed twice, an empty item
std::vector<const ModelInfo*> ResolveModelList(const std::string& parameter,
                                               const std::string& text);

/// \brief "exact" or "fit" (the dipole family's boundary moments).
/// \throws BadParameter("moments", ...) for anything else
MomentMethod ResolveMomentMethod(const std::string& text);

/// \brief The model prepared for the medium.
/// \throws BadParameter("model", "'NAME' for medium LABEL: why") when the model rejects it
std::unique_ptr<Profile> PrepareProfile(const ModelInfo& model, const NamedMedium& medium,
                                        const ModelOptions& options);

/// \brief A radius to evaluate a profile at: finite and >= 0 (mm).
/// \param text the value as given (the whole list's text for a list), quoted in the message
/// \throws BadParameter(parameter, "'TEXT': must be a finite number") or
///         BadParameter(parameter, "'TEXT': radius R must be >= 0 (mm)")
void CheckProfileRadius(const std::string& parameter, double r, std::string_view text);

/// \brief A transmittance needs a slab.
/// \throws BadParameter("transmittance", ...) for a semi-infinite medium
void CheckTransmittanceMedium(const NamedMedium& medium);

}  // namespace sssval
