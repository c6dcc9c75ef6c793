#include "core/medium.h"

#include <cmath>

#include "core/format.h"

namespace sssval {

void Medium::ValidateCoefficients(const std::string& prefix) const {
    if (!std::isfinite(sigma_a) || sigma_a < 0)
        RejectValue(prefix + "sigma_a", sigma_a, "must be finite and >= 0");
    if (!std::isfinite(sigma_s) || sigma_s < 0)
        RejectValue(prefix + "sigma_s", sigma_s, "must be finite and >= 0");
    if (!std::isfinite(g) || std::abs(g) >= 1) RejectValue(prefix + "g", g, "must satisfy |g| < 1");
    if (SigmaT() > kMaxCoefficient)
        RejectValue(prefix + "sigma_a + " + prefix + "sigma_s", SigmaT(),
                    "must be <= " + FormatSignificant(kMaxCoefficient, 6) +
                        " mm^-1 (a mean free path of 1 nm; the documented range)");
}

void ValidateIndex(const std::string& name, double index) {
    if (!std::isfinite(index) || index <= 0) RejectValue(name, index, "must be finite and > 0");
    if (index < kMinIndex || index > kMaxIndex)
        RejectValue(name, index, "must lie in [1e-3, 1e3] (the documented range)");
}

void Medium::Validate(const std::string& prefix) const {
    ValidateCoefficients(prefix);
    ValidateIndex(prefix + "n", n);
}

}  // namespace sssval
