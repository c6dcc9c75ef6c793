#include "core/optical_params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/format.h"

namespace sssval {
void OpticalParams::Validate() const {
    // The coefficients' checks are Medium's (one set of messages); the index here is relative.
    Coefficients().ValidateCoefficients();
    ValidateIndex("eta", eta);
    if (std::isnan(thickness) || thickness <= 0)
        RejectValue("thickness", thickness, "must be > 0 (or inf for a semi-infinite medium)");
    if (eta_below) ValidateIndex("eta_below", *eta_below);
    if (!(SigmaTReduced() > 0))
        RejectValue("sigma_a + (1-g) sigma_s", SigmaTReduced(),
                    "must be > 0 (the medium must interact)");
}

OpticalParams ModelParams(const Medium& medium, double n_outside, double thickness,
                          std::optional<double> n_below) {
    OpticalParams p;
    p.sigma_a = medium.sigma_a;
    p.sigma_s = medium.sigma_s;
    p.g = medium.g;
    p.eta = medium.n / n_outside;
    p.thickness = thickness;
    if (n_below) p.eta_below = medium.n / *n_below;
    return p;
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
