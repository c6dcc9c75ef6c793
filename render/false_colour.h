#pragma once
// False-colour maps for error images (docs/rendering.md#4-error-maps): a FIXED, stated range, never
// a per-image automatic maximum, so that two strips with the same range read the same.
//
//   Diverging (signed relative error): ColorBrewer "RdBu" (Cynthia Brewer, Apache-2.0 style
//     licence; the 11 control points of matplotlib's _RdBu_data), reversed so that negative
//     (test too dark) is blue, zero is the neutral grey #f7f7f7, positive (test too bright)
//     is red.
//   Sequential (|z|, |error|): viridis (van der Walt and Smith, CC0; 17 evenly spaced samples
//     of matplotlib's 256-entry table, from #440154 at 0 to #fde725 at 1).
//   Sequential (FLIP, in [0, 1]): magma (same authors and licence, 17 samples, #000004 at 0
//     to #fcfdbf at 1), the map of the FLIP papers.
// Between control points the sRGB bytes are interpolated linearly; values outside the range
// clamp to its ends (so the ends of a colour bar mean "at least").

#include <array>
#include <cstdint>

namespace sssval::render {

using Rgb8 = std::array<std::uint8_t, 3>;

/// \brief The diverging map at t in [0, 1] (0 blue, 0.5 neutral, 1 red); clamped; NaN -> 0.5.
Rgb8 DivergingColour(double t);

/// \brief viridis at t in [0, 1]; clamped; NaN -> 0.
Rgb8 ViridisColour(double t);

/// \brief magma at t in [0, 1]; clamped; NaN -> 0.
Rgb8 MagmaColour(double t);

/// \brief Signed value v on the symmetric range [-range, +range] -> DivergingColour.
/// \param range > 0
Rgb8 SignedErrorColour(double v, double range);

/// \brief Non-negative value v on [0, range] -> ViridisColour.
/// \param range > 0
Rgb8 MagnitudeColour(double v, double range);

}  // namespace sssval::render
