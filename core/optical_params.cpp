#include "core/optical_params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/format.h"

namespace sssval {
void OpticalParams::Validate() const {
    if (!std::isfinite(sigma_a) || sigma_a < 0)
        RejectValue("sigma_a", sigma_a, "must be finite and >= 0");
    if (!std::isfinite(sigma_s) || sigma_s < 0)
        RejectValue("sigma_s", sigma_s, "must be finite and >= 0");
    if (!std::isfinite(g) || std::abs(g) >= 1) RejectValue("g", g, "must satisfy |g| < 1");
    if (!std::isfinite(eta) || eta <= 0) RejectValue("eta", eta, "must be finite and > 0");
    if (std::isnan(thickness) || thickness <= 0)
        RejectValue("thickness", thickness, "must be > 0 (or inf for a semi-infinite medium)");
    if (eta_below && (!std::isfinite(*eta_below) || *eta_below <= 0))
        RejectValue("eta_below", *eta_below, "must be finite and > 0");
    if (sigma_a + sigma_s > kMaxCoefficient)
        RejectValue("sigma_a + sigma_s", sigma_a + sigma_s,
                    "must be <= " + FormatSignificant(kMaxCoefficient, 6) +
                        " mm^-1 (a mean free path of 1 nm; the documented range)");
    if (eta < kMinIndex || eta > kMaxIndex)
        RejectValue("eta", eta, "must lie in [1e-3, 1e3] (the documented range)");
    if (eta_below && (*eta_below < kMinIndex || *eta_below > kMaxIndex))
        RejectValue("eta_below", *eta_below, "must lie in [1e-3, 1e3] (the documented range)");
    if (!(SigmaTReduced() > 0))
        RejectValue("sigma_a + (1-g) sigma_s", SigmaTReduced(),
                    "must be > 0 (the medium must interact)");
}

std::string OpticalParams::Describe() const {
    std::ostringstream out;
    out.precision(6);
    out << "sigma_a=" << sigma_a << "/mm sigma_s=" << sigma_s << "/mm g=" << g << " eta=" << eta;
    if (!IsSemiInfinite()) out << " d=" << thickness << "mm eta_below=" << EtaBelow();
    return out.str();
}

OpticalParams FromReduced(double sigma_a, double sigma_s_prime, double eta) {
    OpticalParams p;
    p.sigma_a = sigma_a;
    p.sigma_s = sigma_s_prime;
    p.g = 0.0;
    p.eta = eta;
    p.Validate();
    return p;
}

}  // namespace sssval
