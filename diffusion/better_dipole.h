#pragma once
// Better dipole [dEon2012] (docs/formulas.md#3-better-dipole): the point-source dipole with the
// Grosjean diffusion coefficient D_G, the boundary A_G = (1 + 3C2)/(1 - 2C1) and the exitance
// C_phi phi + C_E E of the improved boundary condition.
//
//   Rd(r) = alpha'^2/(4 pi) [ (C_E z_r (1+s d_r)/d_r^2 + C_phi/D_G) e^{-s d_r}/d_r
//                           + (C_E z_v (1+s d_v)/d_v^2 - C_phi/D_G) e^{-s d_v}/d_v ]
//         = C_phi alpha'^2 phi_hat + C_E alpha'^2 E_hat
//   Rd_tot = alpha'^2 e^{-s z_r} [ C_E (1 + e^{-2 s z_b}) / 2 + C_phi (1 - e^{-2 s z_b}) / (2 D_G
//   s) ]
// Note the MINUS on the virtual C_phi/D_G term and the alpha'^2 prefactor
// (docs/formulas.md#11-thesis-errata, eq. 4.12).
// The BSSRDF is Sd = F_t Rd F_t / (pi (1 - 2 C1(1/eta))); the normalization factor is
// BssrdfNormalization(coeffs.top) in diffusion/grosjean.h.
//
// References: [dEon2012], [Habel13cid] (eqs. 20-22), [dEonIrving2011].

#include <memory>

#include "core/optical_params.h"
#include "diffusion/grosjean.h"
#include "diffusion/profile.h"

namespace sssval {

/// \brief Better-dipole diffuse reflectance Rd(r) (mm^-2), docs/formulas.md#3-better-dipole;
///        top-face coefficients.
/// \param r radial distance (mm), >= 0; finite at r = 0
/// \param c Grosjean coefficients from DeriveGrosjean (thickness ignored)
double RdBetterDipole(double r, const GrosjeanCoeffs& c);

/// \brief Closed-form total int Rd 2 pi r dr (dimensionless), docs/formulas.md#3-better-dipole;
///        exact at sigma_a = 0, where it equals alpha'^2 (C_E + 2 A_G C_phi) = alpha'^2 = 1 (4 A_G
///        C_phi + 2 C_E = 2).
double RdBetterDipoleTotal(const GrosjeanCoeffs& c);

/// \brief The "bd" profile. A finite slab is evaluated as the semi-infinite medium and flagged
///        kSemiInfiniteOnly; T is kNotDefined.
std::unique_ptr<Profile> MakeBetterDipoleProfile(const OpticalParams& params,
                                                 const ModelOptions& options);

}  // namespace sssval
