// Classical dipole [Jensen2001], docs/formulas.md#2-classical-dipole.
#include "diffusion/dipole.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/errors.h"
#include "diffusion/grosjean.h"
#include "diffusion/point_source.h"

namespace sssval {

DipoleCoeffs DeriveClassical(const OpticalParams& params, MomentMethod moments) {
    params.Validate();
    const BoundaryCoeffs boundary = ComputeBoundary(params.eta, moments);
    if (!(boundary.fdr < 1.0) || !(boundary.a_classical > 0.0)) {
        std::ostringstream out;
        out.precision(17);
        out << "eta = " << params.eta << ": Fdr (" << ToString(moments) << ") = " << boundary.fdr
            << " gives no physical classical boundary A = (1 + Fdr) / (1 - Fdr)";
        throw BadInput(out.str());
    }
    DipoleCoeffs c;
    c.sigma_t_prime = params.SigmaTReduced();
    c.alpha_prime = params.SigmaSReduced() / c.sigma_t_prime;
    c.diffusion = 1.0 / (3.0 * c.sigma_t_prime);  // D = 1/(3 sigma_t'), docs/formulas.md §1
    c.sigma_tr = std::sqrt(params.sigma_a / c.diffusion);  // sqrt(3 sigma_a sigma_t')
    c.a = boundary.a_classical;                            // A = (1+Fdr)/(1-Fdr)
    c.z_r = 1.0 / c.sigma_t_prime;
    c.z_b = 2.0 * c.a * c.diffusion;
    c.z_v = c.z_r + 2.0 * c.z_b;  // = z_r (1 + 4A/3)
    return c;
}

double RdClassicalDipole(double r, const DipoleCoeffs& c) {
    if (r == kInfinity) return 0.0;
    // docs/formulas.md#2-classical-dipole [Jensen2001, DonnerJensen2005]: the real source at depth
    // z_r plus the negative source at height z_v; its flux enters with -E(-z_v) = +z_v(...)/d_v^3.
    return c.alpha_prime *
           (PointSourceFlux(c.z_r, r, c.sigma_tr) - PointSourceFlux(-c.z_v, r, c.sigma_tr));
}

double RdClassicalDipoleTotal(const DipoleCoeffs& c) {
    // docs/formulas.md#2-classical-dipole: int 2 pi r z (1 + s d) e^{-s d} / (4 pi d^3) dr = e^{-s
    // z} / 2 per source.
    return 0.5 * c.alpha_prime * (std::exp(-c.sigma_tr * c.z_r) + std::exp(-c.sigma_tr * c.z_v));
}

namespace {

class DipoleProfile final : public Profile {
  public:
    DipoleProfile(const OpticalParams& params, const ModelOptions& options)
        : coeffs_(DeriveClassical(params, options.moments)),
          flags_(BoundaryFlags(params.eta, options.moments) |
                 (params.IsSemiInfinite() ? kValid : kSemiInfiniteOnly)) {}

    Evaluation Reflectance(double r) const override {
        CheckRadius(r);
        return {RdClassicalDipole(r, coeffs_), flags_};
    }
    Evaluation TotalReflectance() const override {
        return {RdClassicalDipoleTotal(coeffs_), flags_};
    }

  private:
    DipoleCoeffs coeffs_;
    unsigned flags_;
};

}  // namespace

std::unique_ptr<Profile> MakeDipoleProfile(const OpticalParams& params,
                                           const ModelOptions& options) {
    return std::make_unique<DipoleProfile>(params, options);
}

}  // namespace sssval
