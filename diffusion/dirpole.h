#pragma once
// Directional dipole [Frisvad2014] (docs/formulas.md#19-directional-dipole): a BSSRDF from
// ray-source diffusion. The refracted incident ray is the source, so the profile depends on
// the incident direction and on the direction from the entry to the exit point; a mirrored
// (negative) ray source above a tangent plane modified per point pair gives the boundary.
//
//   D = 1/(3 sigma_t'),  sigma_tr = sqrt(sigma_a / D),  d_e = 2.131 D / sqrt(alpha'),
//   C_phi = (1 - 2 C1(eta)) / 4,  C_E = (1 - 3 C2(eta)) / 2,  A = (1 - C_E) / (2 C_phi)
//   S'_d(x, w, r) = 1 / (4 C_phi(1/eta) 4 pi^2) e^{-sigma_tr r} / r^3 [ C_phi (r^2/D + 3(1 + s r)
//   x.w)
//                   - C_E (3D (1 + s r) w.n_o - ((1 + s r) + 3D (3(1 + s r) + (s r)^2)/r^2 x.w)
//                   x.n_o) ]
//   S_d = S'_d(x_o - x_i, w_12, d_r) - S'_d(x_o - x_v, w_v, d_v),   clamped at 0 (the authors')
//   S(x_i, w_i; x_o, w_o) = T(eta, w_i) S_d T(eta, w_o)
// with s = sigma_tr, the modified normal n_i* = (x_o - x_i)/|.| x (n_i x (x_o - x_i))/|.|, the
// virtual source x_v = x_i + 2 A d_e n_i*, w_v = w_12 - 2 (w_12.n_i*) n_i*, and the near-field
// distance d_r^2 = r^2 + D mu_0 (D mu_0 - 2 d_e cos beta) (mu_0 = -n_o.w_12 > 0) or
// r^2 + 1/(3 sigma_t)^2 (mu_0 <= 0), cos beta = -sqrt((r^2 - (x.w_12)^2) / (r^2 + d_e^2)).
//
// The reductions the comparisons use, on the plane z = 0 (medium below, n = +z, the beam in
// the x-z plane travelling towards +x): Rd(x, y; theta_i) = pi (1 - 2 C1(1/eta)) S_d, the
// exitance per unit power that entered (the outgoing Fresnel factor integrates against
// cos theta_o to pi (1 - 2 C1(1/eta))), and Rd(r) = Rd(r, 0; 0) at normal incidence.
//
// References: [Frisvad2014]; the authors' published sample code (smallpt-based, also in
// Mitsuba's dirpole plugin) fixes D = 1/(3 sigma_t') and sigma_t (not sigma_t') in the
// back-lit near-field term, which the paper's text leaves open; sssval follows it. Its
// normalisation is checked against a hand-derived plane integral, and its excess over the MC
// traced to the real source's near field, in
// docs/formulas.md#191-normalisation-check-and-where-the-excess-comes-from.

#include <memory>

#include "core/fresnel.h"
#include "core/optical_params.h"
#include "core/quadrature.h"
#include "diffusion/profile.h"

namespace sssval {

/// A 3-vector in mm (positions) or unit directions; the model's own small type (diffusion/
/// does not see mc/).
struct DirpoleVec {
    double x = 0.0, y = 0.0, z = 0.0;
};

/// Derived coefficients of the directional dipole (lengths mm, coefficients mm^-1).
struct DirpoleCoeffs {
    double eta = 1.0;            ///< n_medium / n_outside
    double sigma_t = 0.0;        ///< extinction sigma_a + sigma_s (the back-lit near field)
    double sigma_t_prime = 0.0;  ///< reduced extinction
    double alpha_prime = 0.0;    ///< reduced albedo
    double diffusion = 0.0;      ///< D = 1 / (3 sigma_t') (mm)
    double sigma_tr = 0.0;       ///< sqrt(sigma_a / D) (mm^-1)
    double d_e = 0.0;            ///< extrapolation distance 2.131 D / sqrt(alpha') (mm)
    double c_phi = 0.0;          ///< C_phi(eta) = (1 - 2 C1(eta)) / 4
    double c_e = 0.0;            ///< C_E(eta) = (1 - 3 C2(eta)) / 2
    double a = 1.0;              ///< A = (1 - C_E) / (2 C_phi)
    double exit_norm = 1.0;      ///< 1 - 2 C1(1/eta) = 4 C_phi(1/eta)
};

/// \brief Coefficients of a medium (its top face; a thickness is ignored).
/// \throws BadInput for invalid parameters, alpha' = 0 (d_e infinite) or a
///         boundary with C_phi <= 0 or 1 - 2 C1(1/eta) <= 0
DirpoleCoeffs DeriveDirpole(const OpticalParams& params, MomentMethod moments);

/// \brief The refracted direction w_12 of a ray travelling along w_i (unit, w_i.n < 0) into
///        the medium through a face with outward normal n (docs/formulas.md#19-directional-dipole).
DirpoleVec DirpoleRefract(const DirpoleVec& w_i, const DirpoleVec& n, double eta);

/// \brief One ray source's term S'_d(x, w, r) (mm^-2 sr^-1), docs/formulas.md#19-directional-dipole
///        eq. (19.2).
/// \param x exit point minus source origin (mm); w the source ray's direction (unit);
/// \param r the distance to use (mm), > 0 (d_r or d_v); n_o the outward normal at the exit
double DirpoleRaySource(const DirpoleVec& x, const DirpoleVec& w, double r, const DirpoleVec& n_o,
                        const DirpoleCoeffs& c);

/// S_d and whether the authors' clamp at 0 acted.
struct DirpoleValue {
    double value = 0.0;    ///< mm^-2 sr^-1, >= 0
    bool clamped = false;  ///< the dipole difference was negative and set to 0
};

/// \brief The diffuse term S_d(x_i, w_12; x_o) (mm^-2 sr^-1), eqs. (19.3)-(19.6): the real ray
///        source at x_i along w_12 (already refracted) minus its mirror image about the
///        modified tangent plane, with the near-field distance d_r. Finite for x_o = x_i.
DirpoleValue DirpoleDiffuse(const DirpoleVec& x_i, const DirpoleVec& n_i, const DirpoleVec& w_12,
                            const DirpoleVec& x_o, const DirpoleVec& n_o, const DirpoleCoeffs& c);

/// \brief The full BSSRDF S(x_i, w_i; x_o, w_o) = T(eta, w_i) S_d T(eta, w_o) (mm^-2 sr^-1),
///        eq. (19.7), per unit incident flux.
/// \param w_i the incident ray's direction of travel (unit, w_i.n_i < 0)
/// \param w_o the outgoing direction (unit, w_o.n_o > 0)
DirpoleValue DirpoleBssrdf(const DirpoleVec& x_i, const DirpoleVec& n_i, const DirpoleVec& w_i,
                           const DirpoleVec& x_o, const DirpoleVec& n_o, const DirpoleVec& w_o,
                           const DirpoleCoeffs& c);

/// \brief Rd(x, y; theta_i) (mm^-2) per unit power that entered, for a beam at incidence
///        theta_i (radians, [0, pi/2)) hitting the origin of the plane z = 0 and travelling
///        towards +x: pi (1 - 2 C1(1/eta)) S_d, eq. (19.8).
DirpoleValue RdDirpolePlane(double x, double y, double theta_i, const DirpoleCoeffs& c);

/// \brief Rd(r) (mm^-2) at normal incidence, eq. (19.9); finite at r = 0.
double RdDirpole(double r, const DirpoleCoeffs& c);

/// \brief int_0^inf Rd(r) 2 pi r dr at normal incidence by adaptive quadrature (no closed
///        form); `converged` false when rel_tol was not reached.
QuadratureResult RdDirpoleTotal(const DirpoleCoeffs& c, double rel_tol);

/// \brief The "dirpole" profile: Reflectance(r) at normal incidence, ReflectanceAt(x, y,
///        theta_i) for oblique beams. A finite slab is evaluated as the half-space and
///        flagged kSemiInfiniteOnly; a clamped value is flagged kOutsideDomain.
std::unique_ptr<Profile> MakeDirpoleProfile(const OpticalParams& params,
                                            const ModelOptions& options);

}  // namespace sssval
