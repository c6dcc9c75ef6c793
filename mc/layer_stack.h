#pragma once
// The plane-parallel medium of MCML [Wang1995]: a stack of homogeneous layers between an
// ambient medium above (z < 0) and one below. Depth z points into the medium; the top surface
// is z = 0. Lengths in mm, coefficients in mm^-1, refractive indices absolute.
//
// References: [Wang1995] L. Wang, S. L. Jacques, L. Zheng, "MCML - Monte Carlo modeling of
// light transport in multi-layered tissues", Comput. Methods Programs Biomed. 47 (1995) 131.

#include <cstddef>
#include <vector>

#include "core/errors.h"
#include "core/optical_params.h"

namespace sssval::mc {

/// The layer-count limit (issue 14, point 2): far beyond any tissue model, and it keeps the
/// per-layer tallies (absorption per layer in every photon record) within memory.
inline constexpr std::size_t kMaxLayers = 100'000;

/// One homogeneous layer: a Medium (core/medium.h: sigma_a, sigma_s, g and the absolute index
/// n) and its thickness.
struct Layer : Medium {
    double thickness = kInfinity;  ///< mm, > 0; kInfinity only for the last layer
};

/// Layers from the top (z = 0) down, with the ambient absolute indices above and below.
struct LayerStack {
    double n_above = 1.0;  ///< index of the medium the light comes from (z < 0)
    double n_below = 1.0;  ///< index below the last layer (unused when it is semi-infinite)
    std::vector<Layer> layers;

    /// \brief Throws BadInput naming the field, e.g. "layers[1].thickness = -1:
    /// must be > 0", for: zero or more than kMaxLayers layers, a layer's Medium that fails
    /// Medium::Validate ("layers[1].sigma_a = -1: ..."), thickness <= 0 or NaN, or infinite on a
    /// layer that is not the last one, and n_above, n_below outside ValidateIndex.
    void Validate() const;

    /// z of the top of layer i (mm); z_top(layers.size()) is the bottom of the stack.
    double TopOf(int layer) const;
    /// Total thickness (mm); kInfinity when the last layer is semi-infinite.
    double Thickness() const;
    bool IsSemiInfinite() const;
};

/// \brief One layer described by sssval::OpticalParams in an ambient index n_above = 1:
/// n = eta, n_below = eta / eta_below (so that eta_below = n_medium / n_below), thickness as
/// given (kInfinity = semi-infinite). The result is validated.
LayerStack FromOpticalParams(const OpticalParams& params);

}  // namespace sssval::mc
