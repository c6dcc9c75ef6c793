#pragma once
// Optical parameters of a homogeneous medium as the models see it: one channel's Medium
// (core/medium.h) behind one interface, with a relative index, and the slab around it.
//
// Conventions (docs/design.md#conventions, docs/formulas.md#0-conventions):
//   - lengths in mm, coefficients in mm^-1;
//   - eta = n_medium / n_outside (relative index of refraction, inside over outside);
//   - eta_below is the relative index at the bottom face of a slab (n_medium / n_below);
//     when absent, the medium below is the same as the medium above.

#include <optional>
#include <string>

#include "core/errors.h"
#include "core/medium.h"

namespace sssval {

struct OpticalParams {
    double sigma_a = 0.0;             ///< absorption coefficient (mm^-1), >= 0
    double sigma_s = 0.0;             ///< scattering coefficient (mm^-1), >= 0
    double g = 0.0;                   ///< Henyey-Greenstein mean cosine, |g| < 1
    double eta = 1.0;                 ///< relative index at the top surface, n_medium / n_above
    double thickness = kInfinity;     ///< slab thickness (mm); infinity means semi-infinite
    std::optional<double> eta_below;  ///< relative index at the bottom, n_medium / n_below

    /// \brief Throws BadInput naming the first offending parameter and its value,
    /// including values outside the documented range (kMaxCoefficient, kMinIndex, kMaxIndex).
    void Validate() const;

    bool IsSemiInfinite() const { return thickness == kInfinity; }
    double EtaBelow() const { return eta_below.value_or(eta); }

    /// The Medium of these coefficients in an outside of absolute index n_outside: n = eta
    /// n_outside (exactly eta for the default n_outside = 1).
    Medium Coefficients(double n_outside = 1.0) const {
        return Medium{sigma_a, sigma_s, g, eta * n_outside};
    }
    // The derived quantities are Medium's (computed in one place).
    double SigmaT() const { return Coefficients().SigmaT(); }
    double Albedo() const { return Coefficients().Albedo(); }
    double SigmaSReduced() const { return Coefficients().SigmaSReduced(); }
    double SigmaTReduced() const { return Coefficients().SigmaTReduced(); }
    double AlbedoReduced() const { return Coefficients().AlbedoReduced(); }
    double MeanFreePath() const { return Coefficients().MeanFreePath(); }

    /// \brief A short human-readable description, e.g. for plot titles and provenance.
    std::string Describe() const;
};

/// \brief The models' parameters of `medium` under an outside of absolute index n_outside
///        (eta = n / n_outside), as a slab of `thickness` (kInfinity: semi-infinite) over a
///        medium of index n_below (eta_below = n / n_below) when given. The one conversion from
///        a Medium to OpticalParams; not validated (the caller validates).
OpticalParams ModelParams(const Medium& medium, double n_outside, double thickness = kInfinity,
                          std::optional<double> n_below = std::nullopt);

/// \brief Builds a validated OpticalParams from the reduced scattering coefficient with g = 0.
OpticalParams FromReduced(double sigma_a, double sigma_s_prime, double eta);

}  // namespace sssval
