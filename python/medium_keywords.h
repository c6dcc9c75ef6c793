#pragma once
// The medium keywords of sssval.profile, sssval.total and sssval.mc (mua, mus, sigma_s_prime,
// g, eta, thickness, eta_below, material): each fills its field of the MediumRequest that the
// CLI's medium options fill too (resolve/medium_request.h), so the medium is bit for bit the
// CLI's, and every error the same BadParameter, named here by its keyword (python/module.cpp).

#include <array>
#include <optional>

#include "resolve/medium_request.h"

namespace sssval::python {

/// A numeric medium keyword: its Python name and the field of the request it sets.
struct NumericMediumKeyword {
    const char* name;
    std::optional<double> MediumRequest::*member;
};

/// The numeric medium keywords (and `material`, a string, besides).
inline constexpr std::array<NumericMediumKeyword, 7> kNumericMediumKeywords = {{
    {"mua", &MediumRequest::mua},
    {"mus", &MediumRequest::mus},
    {"sigma_s_prime", &MediumRequest::sigma_s_prime},
    {"g", &MediumRequest::g},
    {"eta", &MediumRequest::eta},
    {"thickness", &MediumRequest::thickness},
    {"eta_below", &MediumRequest::eta_below},
}};

}  // namespace sssval::python
