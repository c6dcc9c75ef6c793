#pragma once
// `"model": "auto"` in a layer of an S(wi)SS material (data/scenes/README.md): the model is
// chosen before rendering, here in cli/ (the table lookup lives in compare/, which render/ may
// not see), as `sssval profile --model auto` chooses it (compare/model_selection.h), per layer:
// the cheapest registry model whose validated error for that layer's coefficients is <= the
// layer's max_error in every channel R, G, B.
//   - metric: l1 (the r-weighted relative L1 of 2 pi r Rd over the table's range);
//   - light: multiple, i.e. rows compared against the MC's multiply scattered light (the
//     renderer adds the exact single scattering of the top layer itself; middle and bottom
//     layers are diffusion layers);
//   - validated error of a row in a channel: the worst over the sweep cases that bracket the
//     channel's medium; over the three channels the worst of the three, and the cost (ns per
//     evaluation) the largest of the three;
//   - a layer with a thickness can only take a slab model (handles_slab): its channels are
//     located on the table's thickness grid (d sigma_t = 0.5-20 mfp and the half-space in the
//     shipped table) and only slab rows are validated there (compare/model_selection.h); a
//     layer with "thickness": "auto" is chosen on the half-space cases, among slab models.
//   - incidence: the object's typical incidence per channel, theta_c = arccos of the
//     E_t-weighted mean cos theta_i of the light entering its illumination map
//     (render::TypicalIncidenceDeg; docs/formulas.md#the-typical-incidence-of-a-rendered-layer),
//     rounded to 1e-6 deg (so that light at exactly 60 deg, summed in floating point, is at the
//     table's 60 deg and not bracketed by 30 and 60). The caller builds that map first
//     (render::MaterialMapOptions: it depends on the coefficients, not on the models) and
//     renders with the same one (render/illumination_cache.h). Every layer of the object takes
//     the object's angles: each layer's profile spreads the same entering light.
//     When the table does not validate the layer at those angles in every channel (the shipped
//     oblique cases are half-spaces at g = 0; a slab, g != 0 or an angle past 75 deg is not
//     bracketed), or no light enters, the layer is chosen at normal incidence, as before, and
//     its reason says so and why.
// A layer that no model qualifies for is an input error (exit 2) naming the scene file, the
// line and the key of its "model", the closest row and its error.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "compare/model_selection.h"
#include "core/errors.h"
#include "scene/swiss_spec.h"

namespace sssval::cli {

/// Per channel R, G, B: an object's typical incidence in degrees (render::TypicalIncidenceDeg),
/// nullopt for a channel of which no light entered.
using ChannelIncidence = std::array<std::optional<double>, 3>;

struct LayerModelChoice {
    int layer = 0;       ///< 0 top, 1 middle, 2 bottom
    std::string model;   ///< the registry model rendered
    std::string reason;  ///< why: "scene file", "--model", or the auto evidence
    /// An auto layer's angles per channel: the typical incidence (rounded; nullopt: no light)
    /// and the angle the table was read at (it, or 0 when it is not validated there).
    std::optional<ChannelIncidence> typical_incidence_deg;
    std::array<double, 3> incidence_deg{};
};

/// \brief The angle a typical incidence is chosen at: rounded to 1e-6 degrees.
double RoundIncidenceDeg(double degrees);

/// \brief Whether any layer (of weight != 0) of spec has model "auto".
bool HasAutoLayer(const scene::SwissSpec& spec);

/// \brief Replaces every auto layer's model by its choice (see the file comment), on a boundary
///        of relative index eta, lit at the object's typical incidence (unrounded); returns one
///        choice per layer of weight != 0.
/// \throw BadInput "FILE:LINE: key 'PATH': auto: ..." when no model qualifies
std::vector<LayerModelChoice> ResolveAutoLayers(scene::SwissSpec& spec, double eta,
                                                const ErrorTable& table,
                                                const ChannelIncidence& incidence);

}  // namespace sssval::cli
