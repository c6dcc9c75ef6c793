#pragma once
// The medium keywords of sssval.profile and sssval.total (mua, mus, sigma_s_prime, g, eta,
// thickness, eta_below, material), resolved by the resolver the CLI's medium options use
// (resolve/medium_request.h): the medium is bit for bit the CLI's, and every error the same
// BadParameter, named here by its keyword (python/module.cpp).

#include <array>
#include <optional>
#include <string>

#include "resolve/medium_request.h"

namespace sssval::python {

/// One medium's keyword values; nullopt = the keyword was not given.
struct MediumArgs {
    std::optional<double> mua, mus, sigma_s_prime, g, eta, thickness, eta_below;
    std::optional<std::string> material;

    bool operator==(const MediumArgs&) const = default;
};

/// A numeric medium keyword: its Python name and its member.
struct NumericMediumKeyword {
    const char* name;
    std::optional<double> MediumArgs::*member;
};

/// The numeric medium keywords in MediumArgs's order (and `material`, a string, besides).
inline constexpr std::array<NumericMediumKeyword, 7> kNumericMediumKeywords = {{
    {"mua", &MediumArgs::mua},
    {"mus", &MediumArgs::mus},
    {"sigma_s_prime", &MediumArgs::sigma_s_prime},
    {"g", &MediumArgs::g},
    {"eta", &MediumArgs::eta},
    {"thickness", &MediumArgs::thickness},
    {"eta_below", &MediumArgs::eta_below},
}};

/// \brief The one medium these values describe, as the CLI's `--mua X --mus Y ...` would.
/// \throws BadParameter (ValueError in Python)
NamedMedium ResolveMedium(const MediumArgs& args);

}  // namespace sssval::python
