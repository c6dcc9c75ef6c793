#pragma once
// The coefficients of one homogeneous medium in one colour channel: the project's one medium
// type (docs/design.md#one-medium). A layer of the MC is a Medium and a thickness
// (mc/layer_stack.h), the kernel's precomputed struct is built from one (mc/geometry.h), a
// scene's translucent material holds one per channel (scene/scene.h), and the models' type
// OpticalParams is built from one (core/optical_params.h).
//
// Conventions (docs/design.md#conventions):
//   - coefficients in mm^-1;
//   - n is the medium's ABSOLUTE refractive index. A relative index belongs to an interface,
//     not to a medium: eta = n / n_outside, which is what the models see (OpticalParams::eta).
//     Where the outside is vacuum or air (n_outside = 1, every scene and every medium given by
//     the medium options), eta = n exactly.

#include <array>
#include <limits>
#include <string>

namespace sssval {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// The documented range of media (issue 14, point 5). Beyond it double arithmetic overflows
/// (mua = mus = 1e308 gave mu_t = inf and Rd 0) or a photon needs astronomically many steps
/// (sigma_s' = 1e300 with g = 0.999999 ran for ever), and radiative transfer itself stops
/// applying long before:
/// - every attenuation coefficient (sigma_a, sigma_s, their sum sigma_t) is at most
///   kMaxCoefficient = 1e6 mm^-1, a mean free path of 1 nm;
/// - refractive indices (absolute, and relative eta) lie in [kMinIndex, kMaxIndex].
inline constexpr double kMaxCoefficient = 1e6;  ///< mm^-1
inline constexpr double kMinIndex = 1e-3;
inline constexpr double kMaxIndex = 1e3;

struct Medium {
    double sigma_a = 0.0;  ///< absorption coefficient (mm^-1), finite, >= 0
    double sigma_s = 0.0;  ///< scattering coefficient (mm^-1), finite, >= 0
    double g = 0.0;        ///< Henyey-Greenstein mean cosine, |g| < 1 (0 = isotropic)
    double n = 1.0;        ///< absolute refractive index, in [kMinIndex, kMaxIndex]

    /// \brief Throws BadInput naming the first offending field and its value ("sigma_a = -1:
    ///        must be finite and >= 0"), each field name written `prefix` + its C++ name:
    ///        sigma_a, sigma_s finite and >= 0, |g| < 1, n finite and > 0, and the documented
    ///        range (sigma_a + sigma_s <= kMaxCoefficient, n in [kMinIndex, kMaxIndex]). A
    ///        medium that does not interact (sigma_t = 0) is valid: a clear layer.
    void Validate(const std::string& prefix = "") const;

    /// \brief The same checks of the coefficients alone (sigma_a, sigma_s, g, their range),
    ///        for a type that carries its index otherwise (OpticalParams' relative eta).
    void ValidateCoefficients(const std::string& prefix = "") const;

    // The derived quantities, computed here and nowhere else (docs/formulas.md#0-conventions).
    double SigmaT() const { return sigma_a + sigma_s; }  ///< sigma_t = sigma_a + sigma_s
    /// 1 / sigma_t (mm): the mean free path between collisions; kInfinity when sigma_t = 0.
    double InvSigmaT() const { return SigmaT() > 0.0 ? 1.0 / SigmaT() : kInfinity; }
    /// Single-scattering albedo sigma_s / sigma_t; 0 when sigma_t = 0 (nothing scatters).
    double Albedo() const { return SigmaT() > 0.0 ? sigma_s / SigmaT() : 0.0; }
    double SigmaSReduced() const { return (1.0 - g) * sigma_s; }  ///< sigma_s' = (1-g) sigma_s
    double SigmaTReduced() const {
        return sigma_a + SigmaSReduced();
    }  ///< sigma_t' = sigma_a + sigma_s'
    double AlbedoReduced() const { return SigmaSReduced() / SigmaTReduced(); }  ///< alpha'
    /// Transport mean free path 1/sigma_t' (mm): the unit "mfp" in reports.
    double MeanFreePath() const { return 1.0 / SigmaTReduced(); }
};

/// \brief Throws BadInput ("<name> = <value>: ...") unless `index` is a refractive index:
///        finite, > 0 and in [kMinIndex, kMaxIndex] (absolute n or relative eta alike).
void ValidateIndex(const std::string& name, double index);

/// One medium per colour channel R, G, B (a scene's translucent material).
using ChannelMedia = std::array<Medium, 3>;

/// \brief One field of each channel, e.g. PerChannel(media, &Medium::sigma_a): the R, G, B
///        triple a scene file writes.
inline std::array<double, 3> PerChannel(const ChannelMedia& media, double Medium::*field) {
    return {media[0].*field, media[1].*field, media[2].*field};
}

}  // namespace sssval
