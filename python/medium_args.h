#pragma once
// The medium keywords of sssval.profile and sssval.total (mua, mus, sigma_s_prime, g, eta,
// thickness, eta_below, material), resolved exactly as the CLI's medium options
// (cli/medium_options.h): the numbers are handed to MediumOptions in their shortest
// round-trip text, so the medium is bit for bit the CLI's and every error is the CLI's line.

#include <array>
#include <optional>
#include <string>

#include "cli/medium_options.h"

namespace sssval::python {

/// One medium's keyword values; nullopt = the keyword was not given.
struct MediumArgs {
    std::optional<double> mua, mus, sigma_s_prime, g, eta, thickness, eta_below;
    std::optional<std::string> material;

    bool operator==(const MediumArgs&) const = default;
};

/// A numeric medium keyword: its Python name, the CLI option it stands for, its member.
struct NumericMediumKeyword {
    const char* name;
    const char* option;
    std::optional<double> MediumArgs::*member;
};

/// The numeric medium keywords in MediumArgs's order (and `material`, a string, besides).
inline constexpr std::array<NumericMediumKeyword, 7> kNumericMediumKeywords = {{
    {"mua", "--mua", &MediumArgs::mua},
    {"mus", "--mus", &MediumArgs::mus},
    {"sigma_s_prime", "--sigma-s-prime", &MediumArgs::sigma_s_prime},
    {"g", "--g", &MediumArgs::g},
    {"eta", "--eta", &MediumArgs::eta},
    {"thickness", "--thickness", &MediumArgs::thickness},
    {"eta_below", "--eta-below", &MediumArgs::eta_below},
}};

/// \brief The medium the CLI would build from `--mua X --mus Y ...` with these values.
/// \throws cli::UsageError with the CLI's message (ValueError in Python)
cli::NamedMedium ResolveMedium(const MediumArgs& args);

}  // namespace sssval::python
