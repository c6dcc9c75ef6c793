#pragma once
// Reading the S(wi)SS material of a scene file (data/scenes/README.md, "S(wi)SS material"):
//
//   {"type": "swiss", "ior": 1.3,
//    "top":    {LAYER}, "middle": {LAYER}, "bottom": {LAYER},     top required, others optional
//    "single_scattering": true,
//    "diffuse": {"color": 0.8, "weight": 0},
//    "blend": "screen" | "add",
//    "specular": [{"color": 1, "weight": 0.2, "exponent": 50 | "glossiness": 0.7, "ior": 1.5,
//                  "traced": false}, ..]
//    "layering": "layered" | "additive"}
//   LAYER = {"model": "bd" | "auto" (with "max_error": E), "thickness": mm (slab models),
//            "weight": 1, "front_weight": 1, "back_weight": 1,
//            and a medium: "mua" + "mus" (+ "g"), or "preset", or "scatter_color" +
//            "scatter_radius" (inverted with the layer's model, diffusion/artist_inversion.h)}
//
// Glossiness G in [0, 1] maps to the Phong exponent n = 10^(3 G) - 1 (G = 0: n = 0, a cosine
// lobe; G = 0.5: n ~ 30.6; G = 1: n = 999); it is an alternative to "exponent", not both.
// At most two specular lobes.

#include "core/json_locate.h"
#include "scene/scene.h"

namespace sssval::scene {

/// \brief The S(wi)SS material at p, and the object's physical medium (the top layer's, with
///        eta = ior) in `physical`.
/// \throw JsonInputError "FILE:LINE: key 'PATH': problem" for a bad or unknown key
SwissSpec ReadSwissMaterial(const JsonDocument& doc, const JsonPointer& p,
                            TranslucentMaterial& physical);

/// \brief n = 10^(3 G) - 1 (see the file comment).
double GlossinessToExponent(double glossiness);

}  // namespace sssval::scene
