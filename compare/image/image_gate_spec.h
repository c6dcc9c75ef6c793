#pragma once
// Image gates (issue 10 section 3): the render half of the accuracy gate. A spec file of image
// cases (a scene, its resolution, how to render the Monte Carlo ground truth) and image checks
// (a diffusion model, an AOV pair of the physical configuration, a metric and an upper bound),
// run by `sssval gate SPEC.json` like the profile gates (compare/gate_spec.h) and reported in
// the same JUnit format. It is its own file kind (a root with "image_checks"; a profile spec
// has "checks"), so the profile gates and the image gates are calibrated and merged apart.
//
// Format (every key below is the complete list; a key starting with '_' is a comment):
//   {
//     "name": "sssval image gate",                      optional, default: the file name
//     "image_cases": [ { "id": "skin-sphere-24",
//                        "scene": "skin-sphere",       a built-in name or a scene file
//                                                      (relative to the spec's directory)
//                        "width": 24, "height": 24,    optional, default: the scene's
//                        "spp": 64,                    MC samples per pixel (default 16), or
//                        "target_rel_error": 0.01,     with "spp" as the most it may take
//                        "seed": 1,                    both renderers' seed (default 1)
//                        "pixel_samples": 4,           diffusion camera samples (default 4)
//                        "sample_spacing_mfp": 0.25,   diffusion map spacing (default 0.25)
//                        "irradiance_samples": 64 } ], diffusion light samples (default 64)
//     "image_checks": [ { "case": "skin-sphere-24", "model": "bd",
//                         "pair": "subsurface=sss+single",   or "multiple_front=sss_front",
//                                                            "multiple_back=sss_back",
//                                                            "single" (or just the MC
//                                                            AOV: "subsurface", "multiple_front",
//                                                            "multiple_back", "single")
//                         "metric": "relmse",               relmse, bias_percent, p95,
//                                                           fraction_z_above_3,
//                                                           edge_bias_percent,
//                                                           interior_bias_percent
//                         "bound": 0.05 } ]
//   }
// Metrics are those of compare/image/render_validation.h (R, G, B pooled, over the MC's object
// mask). A check passes when |metric| <= bound; a metric that cannot be evaluated (the model
// rejected the scene, a bias over an empty region) is an error, which fails the gate. Every error
// in the file names the key and its line: "SPEC:LINE: key 'image_checks[0].bound'".

#include <cstdint>
#include <string>
#include <vector>

#include "compare/image/image_diff.h"
#include "core/json_locate.h"
#include "render/mc_render_run.h"
#include "scene/scene.h"

namespace sssval {

struct ImageGateCase {
    std::string id;
    scene::Scene scene;  ///< read, with width and height applied
    render::McRenderStop mc_stop;
    std::uint64_t seed = 1;
    int pixel_samples = 4;
    double sample_spacing_mfp = 0.25;
    int irradiance_samples = 64;
    int line = 0;
};

enum class ImageGateMetric {
    kRelMse,
    kBiasPercent,
    kP95,
    kFractionZAbove3,
    kEdgeBiasPercent,
    kInteriorBiasPercent
};

const char* ToString(ImageGateMetric metric);

struct ImageGateCheck {
    std::size_t case_index = 0;
    std::string model;
    ImageLayerPair pair;
    ImageGateMetric metric = ImageGateMetric::kRelMse;
    double bound = 0.0;
    int line = 0;

    /// \brief E.g. "bd subsurface=sss+single relmse".
    std::string Title() const;
};

struct ImageGateSpec {
    std::string name;
    std::string source;
    std::vector<ImageGateCase> cases;
    std::vector<ImageGateCheck> checks;
};

/// \brief Whether the text is an image gate spec (a JSON object with "image_checks").
bool IsImageGateSpecText(const std::string& text);

/// \brief Reads and validates an image gate spec (scenes are read too).
/// \throw JsonInputError "PATH:LINE: key 'KEY': problem" for malformed JSON, unknown keys,
///        wrong types, unknown scenes, models, pairs or metrics, bad sizes or bounds, duplicate
///        case ids, checks naming no case
ImageGateSpec LoadImageGateSpec(const std::string& path);

/// \brief The same for a text; name stands in for the file name; scene files resolve
///        relative to base_dir.
ImageGateSpec ParseImageGateSpec(std::string text, std::string name, const std::string& base_dir);

}  // namespace sssval
