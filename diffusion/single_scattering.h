#pragma once
// Single scattering: (1) the radial profile of light scattered exactly once under normal
// pencil incidence, as pbrt-v3 BeamDiffusionSS computes it (docs/formulas.md#81-single-scattering),
// with an exact adaptive-quadrature version; (2) the Jensen 2001 single-scattering BSSRDF term S(1)
// (docs/formulas.md#9-jensen-s1) for the renderer.
//
// (1) Profile. A beam entering at the origin scatters once at depth t (rate sigma_s e^{-sigma_t t},
// real sigma_s, sigma_t, Henyey-Greenstein p), then travels d = sqrt(r^2 + t^2) to the exit
// point at radius r and leaves through the Fresnel interface:
//   Rd_ss(r) = int_{t_c}^inf sigma_s e^{-sigma_t t} p(-t/d) e^{-sigma_t d} (1 - F_r(t/d; eta))
//   (t/d) / d^2 dt
// (mm^-2). For eta > 1 exit directions with t < t_c = r sqrt(eta^2 - 1) are totally internally
// reflected; for eta <= 1 there is no critical angle and t_c = 0 (pbrt-v3 takes sqrt(eta^2 - 1),
// NaN for eta < 1; Pixar's single_scattering_profile.m guards it the same way,
// docs/formulas.md#61-fresnel-fits). pbrt's estimator: t_i = t_c - ln(1 - (i + 1/2)/N) / sigma_t,
// Rd ~ (1/N) sum_i rho e^{-sigma_t (d_i + t_c)} p (1 - F_r) (t_i/d_i) / d_i^2. Both diverge like
// 1/r at r -> 0 (docs/formulas.md#64-photon-beam-diffusion), but
// 2 pi r Rd_ss is integrable; the total has the closed 1D form
//   Rss_tot = rho 2 pi int_0^1 p(-mu) (1 - F_r(mu; eta)) mu / (1 + mu) dmu,
// (sum over exit cosines mu of int_0^inf sigma_s e^{-sigma_t t (1 + 1/mu)} dt = rho mu/(1+mu)).
// The incident first-surface transmission is not included, as for the diffusion profiles.
//
// (2) S(1) [Jensen2001], docs/formulas.md#9-jensen-s1: see JensenSingleScattering below.
//
// References: [Jensen2001], [Habel13pbd], pbrt-v3 src/core/bssrdf.cpp @13d871fa (BeamDiffusionSS),
// [HanrahanKrueger1993] (the planar single-scattering BRDF S(1) reduces to).

#include <memory>

#include "core/optical_params.h"
#include "diffusion/profile.h"

namespace sssval {

/// \brief Henyey-Greenstein phase function (sr^-1) at scattering cosine cos_theta (the cosine
///        between the propagation directions before and after scattering), |g| < 1.
double HenyeyGreenstein(double cos_theta, double g);

/// \brief pbrt-v3 BeamDiffusionSS (docs/formulas.md#81-single-scattering): single-scattering
///        Rd_ss(r) (mm^-2) with N deterministic exponential quantile samples of the depth.
/// \param params real sigma_s, sigma_a, g and the top-face eta (slabs: treated as half-space)
/// \param r radial distance (mm) > 0; r = 0 returns the finite estimator value at t_c = 0
/// \param samples N >= 1 (pbrt: 100)
double RdSingleScatteringSampled(const OpticalParams& params, double r, int samples = 100);

/// \brief The same integral by adaptive quadrature (the exact single-scattering profile).
/// \param r radial distance (mm) > 0; r = 0 returns {0, kNotDefined} (the profile is ~ 1/r)
/// \param rel_tol relative tolerance; kNotConverged if missed
Evaluation RdSingleScatteringExact(const OpticalParams& params, double r, double rel_tol = 1e-10);

/// \brief Exact total single-scattering reflectance Rss_tot (dimensionless) from the 1D integral
///        over exit cosines above, by adaptive quadrature.
double RdSingleScatteringTotal(const OpticalParams& params);

/// \brief Factory for the registry ("ss", LightPart::kSingle): the pbrt estimator with
///        options.pbd_samples samples; the total is int Rd_ss 2 pi r dr of that estimator by
///        adaptive quadrature, computed once. Slabs are treated as a half-space and flagged
///        kSemiInfiniteOnly.
std::unique_ptr<Profile> MakeSingleScatteringProfile(const OpticalParams& params,
                                                     const ModelOptions& options);

/// \brief Factory for the registry ("ss-exact", LightPart::kSingle): the exact first-order
///        profile RdSingleScatteringExact (the quadrature the MC's single-scattering tally is
///        tested against, tests/mc) at relative tolerance options.quadrature_rel_tol, and the
///        exact total RdSingleScatteringTotal. r = 0 is {0, kNotDefined} (~ 1/r). Slabs are
///        treated as a half-space and flagged kSemiInfiniteOnly.
std::unique_ptr<Profile> MakeExactSingleScatteringProfile(const OpticalParams& params,
                                                          const ModelOptions& options);

/// A plain 3-vector (directions and normals; need not be normalized, the functions normalize).
struct Vector3 {
    double x = 0.0, y = 0.0, z = 0.0;
};

/// Geometry of one single-scattering path x_i -> x_s -> x_o for JensenSingleScattering.
/// Directions point AWAY from the surface on the outside (toward the light, toward the viewer);
/// normals point out of the medium.
struct SingleScatteringPath {
    Vector3 omega_i;             ///< toward the light at the entry point x_i
    Vector3 normal_i;            ///< outward normal at x_i
    Vector3 omega_o;             ///< toward the viewer at the exit point x_o
    Vector3 normal_o;            ///< outward normal at x_o
    double s_i_refracted = 0.0;  ///< s_i': refracted path length x_i -> x_s (mm), e.g.
                                 ///< RefractedPathEstimate()
    double s_o = 0.0;            ///< distance from x_o along the refracted outgoing ray to x_s (mm)
};

/// \brief Jensen 2001 estimate of the refracted path length (docs/formulas.md#9-jensen-s1):
///        s_i' = s_i |omega_i . n_i| / sqrt(1 - (1/eta)^2 (1 - |omega_i . n_i|^2)).
/// \param s_i distance (mm) from the scattering point to the surface along -omega_i (toward
///        the light, unrefracted)
/// \param cos_i |omega_i . n_i|; \param eta n_medium / n_outside
/// \return the path length s_i' along the refracted ray (exact for a plane surface); kInfinity
///         when no light refracts in (grazing, or total reflection for eta < 1), so that
///         e^{-sigma_t s_i'} = 0
double RefractedPathEstimate(double s_i, double cos_i, double eta);

/// \brief Combined extinction of the S(1) estimator (docs/formulas.md#9-jensen-s1): sigma_tc =
///        sigma_t (1 + G), G = |n_i . omega_o'| / |n_i . omega_i'| (omega' refracted), homogeneous
///        medium (mm^-1); 0 where JensenSingleScattering is identically 0 (a direction at or below
///        the horizon, or no refracted entry path).
double JensenSigmaTc(const OpticalParams& params, const SingleScatteringPath& path);

/// \brief The S(1) integrand of [Jensen2001] (docs/formulas.md#9-jensen-s1), per unit incident
///        radiance (mm^-1): sigma_s F_t(eta, omega_o) F_t(eta, omega_i) p(omega_i' . omega_o')
///        e^{-sigma_t s_i'} e^{-sigma_t s_o}, with p the HG phase at the cosine between the
///        refracted propagation directions. The single-scattered radiance is
///        L_o = int_{2pi} int_0^inf (this) L_i(omega_i) ds_o domega_i; the usual estimator samples
///        s_o with pdf sigma_tc e^{-sigma_tc s_o}. Zero when either direction is at or below
///        the horizon (F_t = 0 at grazing). Unchanged when the path is reversed (omega_i, n_i,
///        s_i') <-> (omega_o, n_o, s_o): p depends only on the angle between the propagation
///        directions, which reversal keeps.
double JensenSingleScattering(const OpticalParams& params, const SingleScatteringPath& path);

}  // namespace sssval
