#pragma once
// Extended-source diffusion, the exact reference that quantized diffusion approximates and photon
// beam diffusion integrates (docs/formulas.md sections 4, 5.3, 5.4). Everything here is computed by
// adaptive Gauss-Kronrod quadrature over the depth z of the first-collision source
//   Q(z) = alpha' sigma_t' e^{-sigma_t' z}          (normally incident pencil beam,
//   docs/formulas.md#4-extended-source)
// of the better-dipole kernel (Grosjean D_G, A_G, C_phi, C_E) placed at depth z.
//
// Semi-infinite medium (docs/formulas.md#4-extended-source):
//   Rd_ext(r) = int_0^inf Q(z) alpha' [C_phi phi_hat(r; z) + C_E E_hat(r; z)] dz,
//   phi_hat, E_hat as the better dipole with z_r -> z and z_v -> z + 2 z_b.
//   Rd_ext,tot = (alpha'/2) (alpha' sigma_t'/(sigma_t' + s)) [C_E (1 + e^{-2 s z_b})
//                + (C_phi/(D_G s)) (1 - e^{-2 s z_b})]                  (closed form)
//   Near field: Rd_ext(r) ~ C_E alpha'^2 sigma_t' / (4 pi r) as r -> 0 (singular; r = 0 is
//   returned as 0 flagged kNotDefined). 2 pi r Rd_ext(r) stays finite.
//
// Slab of thickness d (the depth-integrated extended-source multipole, docs/formulas.md sections
// 5.3, 5.4): the source at depth z' in [0, d] has images at z' + m_r,j (positive) and -z' + m_v,j
// (negative),
//   m_r,j = 2jL,  m_v,j = 2jL - 2 z_b(top),  L = d + z_b(top) + z_b(bottom),
//   R(r) = int_0^d Q(z') alpha' sum_j [K_top(z' + m_r,j) - K_top(-z' + m_v,j)] dz'
//   T(r) = int_0^d Q(z') alpha' sum_j [K_bot(d - z' - m_r,j) - K_bot(d + z' - m_v,j)] dz'
//   K_face(u, r) = C_phi(face) phi(u, r) + C_E(face) E(u, r)   (diffusion/point_source.h, signed
//   depth u below the exit face). The totals integrate over z' the closed-form plane integrals of
//   the image column (sinh ratios of image_series.h, exact also at sigma_a = 0, where each
//   source at z' splits as (L - z' - z_b(top))/L up and (z' + z_b(top))/L down, so that
//   R_tot + T_tot = 1 - e^{-sigma_t' d}: the uncollided beam is not part of T).
//
// Image pairs: ExtendedSourceOptions::poles = n takes j = -n..n (docs/formulas.md#106-canonical-qd
// uses n = 10). With -1 (all images) the slab profile is evaluated in whichever of two equal forms
// converges faster (diffusion/slab_modes.h): near the source the image series, summed until the
// neglected tail is below 1e-12 relative, inside the depth quadrature; from r = 0.01 L on (1e-4 L
// at weak absorption) the strip's eigenfunction series, whose depth integral is closed-form. The
// two agree to ~1e-14 where both converge. Far out (r >> L) the images cancel to noise, so an
// explicit pole count is flagged there. Slab values are accurate to rel_tol unless the image
// sum's own rounding floor is higher; they are flagged kNotConverged when the accuracy is worse
// than 1e-8 (the image series capped at max_pairs near sigma_a = 0 for r < 1e-4 L, where the
// error is ~1e-10, or cancelled to noise).
//
// All functions take GrosjeanCoeffs from DeriveGrosjean (diffusion/grosjean.h); the R/T functions
// dispatch on coeffs.thickness (kInfinity = semi-infinite). Lengths mm, R and T in mm^-2.
//
// References: [dEonIrving2011], [Habel13pbd], [Habel13cid] (eq. 23), [DonnerJensen2005].

#include <memory>

#include "core/optical_params.h"
#include "diffusion/grosjean.h"
#include "diffusion/profile.h"

namespace sssval {

/// Numerical controls of the extended-source quadratures.
struct ExtendedSourceOptions {
    double rel_tol = 1e-10;  ///< relative tolerance of each adaptive depth quadrature
    int poles = -1;          ///< slab image pairs n >= 0, or -1 for the automatic 1e-12 tail
    int max_pairs = 2000;    ///< cap of the automatic rule (kNotConverged when reached)
};

/// \brief ExtendedSourceOptions from the shared model options (quadrature_rel_tol, poles).
ExtendedSourceOptions ExtendedOptionsFrom(const ModelOptions& options);

/// \brief The better-dipole kernel of a unit source at depth z in a semi-infinite medium,
///        alpha' [C_phi phi_hat(r; z) + C_E E_hat(r; z)] (mm^-2), top-face coefficients:
///        the integrand of Rd_ext without Q(z) (photon beam diffusion weights it by kappa).
/// \param r radial distance (mm) > 0 or z > 0; \param z source depth (mm) >= 0
double DipoleAtDepth(double r, double z, const GrosjeanCoeffs& c);

/// \brief Extended-source reflectance R(r) (mm^-2) at the top face: Rd_ext of
///        docs/formulas.md#4-extended-source for a semi-infinite medium, the depth-integrated
///        multipole of docs/formulas.md#54-r-and-t-weights for a slab.
/// \param r radial distance (mm) >= 0; r = 0 gives {0, kNotDefined} (the profile is ~ 1/r)
/// \return the value; kNotConverged if a quadrature or the image series missed its tolerance
Evaluation RdExtended(double r, const GrosjeanCoeffs& c, const ExtendedSourceOptions& options = {});

/// \brief Extended-source transmittance T(r) (mm^-2) at the bottom face of a slab (bottom-face
///        C_phi, C_E); ~ C_E alpha' Q(d) / (4 pi r) as r -> 0. Semi-infinite: {0, kNotDefined}.
Evaluation TtExtended(double r, const GrosjeanCoeffs& c, const ExtendedSourceOptions& options = {});

/// \brief Closed-form Rd_ext,tot of a semi-infinite medium (docs/formulas.md#4-extended-source),
///        dimensionless; ignores coeffs.thickness.
double RdExtendedSemiInfiniteTotal(const GrosjeanCoeffs& c);

/// \brief Total reflectance int R 2 pi r dr: the closed form for a semi-infinite medium, for a
///        slab a depth quadrature of the image column's closed-form totals.
Evaluation RdExtendedTotal(const GrosjeanCoeffs& c, const ExtendedSourceOptions& options = {});

/// \brief Total transmittance of a slab (as RdExtendedTotal); semi-infinite: {0, kNotDefined}.
Evaluation TtExtendedTotal(const GrosjeanCoeffs& c, const ExtendedSourceOptions& options = {});

/// \brief The "ext" profile: R, T (slabs) and totals with the flags above.
std::unique_ptr<Profile> MakeExtendedSourceProfile(const OpticalParams& params,
                                                   const ModelOptions& options);

}  // namespace sssval
