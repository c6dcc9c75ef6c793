#pragma once
// The medium a user asks for, resolved once for every front end (issue 27, part 3): the CLI's
// medium options (cli/medium_options.h) and the Python module's keywords (python/) both fill a
// MediumRequest and call ResolveMedia, so a medium is bit for bit the same and every error the
// same BadParameter (core/errors.h), named by the CLI as its option ("--mua") and by Python as
// its keyword ("mua"). docs/design.md#common-medium-options lists the parameters.

#include <optional>
#include <string>
#include <vector>

#include "core/optical_params.h"

namespace sssval {

/// One resolved medium: what to call it in outputs, where its numbers came from, and them.
struct NamedMedium {
    std::string label;     ///< "custom", or the preset and channel, e.g. "skin1:R"
    std::string source;    ///< provenance of the numbers, e.g. the table they came from
    OpticalParams params;  ///< validated
};

/// What was given; nullopt = not given. Parameter names (in messages) are the CLI's option
/// names without dashes: mua, mus, sigma-s-prime, g, eta, material, thickness, eta-below.
struct MediumRequest {
    std::optional<double> mua;            ///< sigma_a (mm^-1)
    std::optional<double> mus;            ///< sigma_s (mm^-1)
    std::optional<double> sigma_s_prime;  ///< sigma_s' (mm^-1), instead of mus
    std::optional<double> g;              ///< HG mean cosine (default 0)
    std::optional<double> eta;            ///< n_medium / n_outside (default 1, or the preset's)
    std::optional<std::string> material;  ///< "NAME[:C]", a comma list of presets
    std::optional<double> thickness;      ///< mm; infinity: semi-infinite (the default)
    std::optional<double> eta_below;      ///< n_medium / n_below (a slab only)
    std::string custom_source = "command line";  ///< NamedMedium::source of a custom medium

    bool operator==(const MediumRequest&) const = default;
};

/// \brief The media of a request: one for a custom medium or a preset with a channel, three
///        for a preset without one (R, G, B).
/// \throws BadParameter naming the parameter and its value: out-of-range numbers, an unknown
///         material or channel, a missing or conflicting parameter
std::vector<NamedMedium> ResolveMedia(const MediumRequest& request);

/// \brief ResolveMedia for a use that needs exactly one medium.
/// \throws BadParameter ("material") when the request describes several
NamedMedium ResolveSingleMedium(const MediumRequest& request);

}  // namespace sssval
