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
//   - incidence: normal (SelectionRequest::incidence_deg = 0), the table's normal-incidence
//     cases. A layer is lit from many directions, and a choice by its typical incidence (say
//     the irradiance-weighted mean cos theta_i over its illumination map, known only once the
//     map is built, after the choice) is not made yet: docs/guide/models.md says so.
// A layer that no model qualifies for is an input error (exit 2) naming the scene file, the
// line and the key of its "model", the closest row and its error.

#include <string>
#include <vector>

#include "compare/model_selection.h"
#include "core/errors.h"
#include "scene/swiss_spec.h"

namespace sssval::cli {

struct LayerModelChoice {
    int layer = 0;       ///< 0 top, 1 middle, 2 bottom
    std::string model;   ///< the registry model rendered
    std::string reason;  ///< why: "scene file", "--model", or the auto evidence
};

/// \brief Whether any layer (of weight != 0) of spec has model "auto".
bool HasAutoLayer(const scene::SwissSpec& spec);

/// \brief Replaces every auto layer's model by its choice (see the file comment), on a boundary
///        of relative index eta; returns one choice per layer of weight != 0.
/// \throw BadInput "FILE:LINE: key 'PATH': auto: ..." when no model qualifies
std::vector<LayerModelChoice> ResolveAutoLayers(scene::SwissSpec& spec, double eta,
                                                const ErrorTable& table);

}  // namespace sssval::cli
