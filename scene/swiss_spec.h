#pragma once
// The S(wi)SS material of a scene file (thesis section 5.3;
// docs/rendering.md#3-diffusion-pipeline), as plain
// values: what the scene reader (swiss_file.h) produces and the diffusion pipeline
// (render/swiss_material.h) consumes. Its top layer's medium is also the object's physical
// medium (Object::translucent), which is what the MC renderer renders.

#include <array>
#include <optional>
#include <string>

#include "core/optical_params.h"
#include "core/vec3.h"

namespace sssval::scene {

using SwissRgb = std::array<double, 3>;

struct SwissLayerSpec {
    double weight = 0.0;  ///< 0: the layer is off (an absent layer)
    double front_weight = 1.0;
    double back_weight = 1.0;
    std::string model = "bd";  ///< a diffusion/ registry name, or "auto" (max_error set)
    /// With model "auto": the largest validated error (l1) accepted; the model is chosen before
    /// rendering from the sweep's error table (cli/swiss_auto.h), which replaces "auto".
    std::optional<double> max_error;
    /// mm; finite: a slab (its model must handle slabs: R(r) front-lit, T(r) back-lit).
    double thickness = kInfinity;
    /// "thickness": "auto": the slab's thickness measured at each shading point, a slab model
    /// where the object is thin, the semi-infinite profile elsewhere
    /// (docs/rendering.md#auto-thickness); thickness stays kInfinity.
    bool auto_thickness = false;
    /// "FILE:LINE: key 'PATH'" of the layer's "model" key (the layer's when absent): where a
    /// later error about the layer (an auto choice that finds no model) points.
    std::string where;
    /// The layer's medium per channel (core/medium.h); n is the material's "ior" (the three
    /// layers share the boundary). Validated by the reader (swiss_file.h).
    ChannelMedia media{};
};

struct PhongSpec {
    SwissRgb color{1.0, 1.0, 1.0};
    double weight = 0.0;  ///< 0: the lobe is off
    double exponent = 1.0;
    double ior = 1.5;
    bool traced = false;  ///< the lobe's own rays also find the area lights (phong_lighting.h)
};

struct SwissSpec {
    std::array<SwissLayerSpec, 3> layers{};  ///< top, middle, bottom
    bool single_scattering = true;
    SwissRgb diffuse_color{1.0, 1.0, 1.0};
    double diffuse_weight = 0.0;
    bool blend_add = false;  ///< false: screen (the default)
    std::array<PhongSpec, 2> lobes{};
    bool additive = false;  ///< false: layered (the default)
};

}  // namespace sssval::scene
