// Better dipole [dEon2012], docs/formulas.md#3-better-dipole.
#include "diffusion/better_dipole.h"

#include <cmath>

#include "diffusion/point_source.h"

namespace sssval {

double RdBetterDipole(double r, const GrosjeanCoeffs& c) {
    if (r == kInfinity) return 0.0;
    const double z_v = c.ZVirtual();
    // docs/formulas.md#3-better-dipole [dEon2012; Habel13cid eqs. 20-22]: phi_hat subtracts the
    // negative source at height z_v (the minus on its C_phi/D_G term); E_hat adds its flux,
    // -E(-z_v) = +z_v(...).
    const double phi_hat = PointSourceFluence(c.z_r, r, c.sigma_tr, c.d_g) -
                           PointSourceFluence(-z_v, r, c.sigma_tr, c.d_g);
    const double e_hat =
        PointSourceFlux(c.z_r, r, c.sigma_tr) - PointSourceFlux(-z_v, r, c.sigma_tr);
    const double alpha2 = c.alpha_prime * c.alpha_prime;
    return alpha2 * (c.c_phi_top * phi_hat + c.c_e_top * e_hat);
}

double RdBetterDipoleTotal(const GrosjeanCoeffs& c) {
    const double z_v = c.ZVirtual();
    // docs/formulas.md#3-better-dipole: plane integrals of E_hat and phi_hat
    // (diffusion/point_source.h); the phi difference is written with expm1 so sigma_a = 0 (sigma_tr
    // = 0) is exact.
    const double e_total =
        PointSourceFluxTotal(c.z_r, c.sigma_tr) - PointSourceFluxTotal(-z_v, c.sigma_tr);
    const double phi_total = FluenceDifferenceTotal(c.z_r, z_v, c.sigma_tr, c.d_g);
    const double alpha2 = c.alpha_prime * c.alpha_prime;
    return alpha2 * (c.c_phi_top * phi_total + c.c_e_top * e_total);
}

namespace {

class BetterDipoleProfile final : public Profile {
  public:
    BetterDipoleProfile(const OpticalParams& params, const ModelOptions& options)
        : coeffs_(DeriveGrosjean(SemiInfinite(params), options.moments)),
          flags_(BoundaryFlags(params.eta, options.moments) |
                 (params.IsSemiInfinite() ? kValid : kSemiInfiniteOnly)) {}

    Evaluation Reflectance(double r) const override {
        CheckRadius(r);
        return {RdBetterDipole(r, coeffs_), flags_};
    }
    Evaluation TotalReflectance() const override { return {RdBetterDipoleTotal(coeffs_), flags_}; }

  private:
    // The bottom face plays no part; do not let an eta_below the fits cannot handle reject it.
    static OpticalParams SemiInfinite(OpticalParams params) {
        params.thickness = kInfinity;
        return params;
    }

    GrosjeanCoeffs coeffs_;
    unsigned flags_;
};

}  // namespace

std::unique_ptr<Profile> MakeBetterDipoleProfile(const OpticalParams& params,
                                                 const ModelOptions& options) {
    return std::make_unique<BetterDipoleProfile>(params, options);
}

}  // namespace sssval
