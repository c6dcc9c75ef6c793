#pragma once
// Dielectric Fresnel reflectance, its hemispherical moments, and the diffusion boundary
// coefficients derived from them (docs/formulas.md sections 0, 1, 1.1, 1.2, 6.1).
//
// One convention only (docs/formulas.md#0-conventions): a Fresnel function takes n_ratio = n_i /
// n_t, the index on the side the light comes FROM over the index it goes INTO.
//   C_i(x) = integral_0^1 F_r(mu; x) mu^i dmu   with light incident from index x onto index 1.
//   C_i(eta) (eta = n_medium / n_outside) is the internal moment of the boundary condition;
//   C_i(1/eta) is the external moment that normalizes the BSSRDF.
//
// References: [Jensen2001], [dEonIrving2011] (polynomial fits), [dEon2012], [Habel13cid].

namespace sssval {

/// \brief Exact unpolarized reflectance of a smooth dielectric interface.
/// \param cos_i cosine of the incidence angle, in [0, 1] (values outside are clamped)
/// \param n_ratio n_i / n_t, > 0; 1 gives exactly 0
/// \return reflectance in [0, 1]; 1 beyond the critical angle (total internal reflection)
double FresnelReflectance(double cos_i, double n_ratio);

/// \brief Cosine of the refracted angle, or 0 for total internal reflection.
double RefractedCosine(double cos_i, double n_ratio);

/// How Fresnel moments are obtained: exact quadrature (validation default) or the
/// d'Eon-Irving polynomial fits (reproduces the papers and renderers).
enum class MomentMethod { Exact, Fit };

const char* ToString(MomentMethod method);

/// \brief First Fresnel moment C1(x) = int_0^1 F_r(mu; x) mu dmu.
double FresnelMoment1(double n_ratio, MomentMethod method = MomentMethod::Exact);
/// \brief Second Fresnel moment C2(x) = int_0^1 F_r(mu; x) mu^2 dmu.
double FresnelMoment2(double n_ratio, MomentMethod method = MomentMethod::Exact);

/// \brief Jensen 2001 3-digit Fdr fit; valid for eta > 1 only (docs/formulas.md#11-fdr-fits).
double FdrJensen(double eta);
/// \brief 4-digit two-branch Fdr fit (thesis eq. 4.2, pbrt-v2 Fdr()), valid for any eta > 0.
double FdrTwoBranch(double eta);

/// Boundary coefficients of the diffusion models at an interface with relative index eta.
struct BoundaryCoeffs {
    double eta;          ///< n_medium / n_outside
    double c1;           ///< C1(eta), internal first moment
    double c2;           ///< C2(eta), internal second moment
    double fdr;          ///< internal diffuse reflectance: 2 C1 (exact) or the 4-digit fit
    double a_classical;  ///< A = (1 + Fdr) / (1 - Fdr)  [Jensen2001]
    double a_grosjean;   ///< A_G = (1 + 3 C2) / (1 - 2 C1)  [dEon2012]
    double c_phi;        ///< C_phi = (1 - 2 C1) / 4
    double c_e;          ///< C_E = (1 - 3 C2) / 2
    double c1_external;  ///< C1(1/eta): 1 / (1 - 2 C1(1/eta)) normalizes the BSSRDF
};

/// \brief The boundary coefficients at relative index eta.
///
/// MomentMethod::Exact (the validation default) is exact everywhere, including eta = 1
/// (C1 = C2 = 0, A = A_G = 1) and eta < 1; fdr = 2 C1.
/// MomentMethod::Fit reproduces the papers and renderers as they are, fits' errors included:
/// at eta = 1 it gives 2C1 = 0.004333, 3C2 = -0.00684, A_G = 0.9975
/// (docs/formulas.md#61-fresnel-fits), and fdr
/// is the 4-digit FdrTwoBranch. Keep eta within about [0.5, 2] with the fits.
BoundaryCoeffs ComputeBoundary(double eta, MomentMethod method = MomentMethod::Exact);

}  // namespace sssval
