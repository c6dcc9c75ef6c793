#pragma once
// The render half of `sssval compare` (`sssval validate-render`, issue 10 section 2): the
// Monte Carlo ground truth of a scene, rendered once, against the diffusion pipeline in the
// physical configuration (docs/rendering.md#3-diffusion-pipeline: one layer of weight 1 with the
// objects' true coefficients, front and back weights 1, no diffuse layer, no Phong lobes), once per
// model. Both come through the render cache (compare/image/render_cache.h).
//
// The AOVs compared (PhysicalAovPairs), reference (MC) = test (diffusion):
//   subsurface     = sss + single   all light that scattered inside the medium
//   multiple_front = sss_front      scattered twice or more, entered on the camera's side
//   multiple_back  = sss_back       scattered twice or more, entered on the far side (back-lit)
//   single         = single         scattered once (the pipeline's first-order term)
// Like for like (docs/rendering.md#like-for-like-pairs): the profiles, the oracle's included,
// are the multiply scattered light, so the front/back split is of the MC's multiply scattered
// light; the MC's front and back AOVs hold single scattering too (a third of the backlit disc's
// front-lit light), which no profile models.
// over the MC's object mask (pixels whose first hit is translucent), with the image metrics of
// compare/image/image_diff.h on the pooled R, G, B values ("rgb"). The Fresnel mirror reflection
// (the MC's `surface`) and unscattered light are in neither side of a pair.
//
// Besides the image metrics, each pair's signed bias is split into two regions of the mask:
// the edge band (mask pixels within kEdgeBandPixels of a pixel outside the mask, where the
// surface turns away from the camera and the semi-infinite flat-surface assumption of every
// diffusion model breaks down) and the interior (the rest): the region bias of image_diff.h.
//
// With an oracle (compare/oracle_model.h: the MC's own profile of each layer's flat medium as
// a model), each model's bias splits into the profile's (model render - oracle render: what a
// better profile could fix) and the method's (oracle render - MC render: what no flat-medium
// profile can fix), per pair and region. The oracle is rendered from `splits` independent MC
// references (seeds seed, seed + 1, ...); its render is their mean, and the noise of its bias
// the standard error of their biases (splits - 1 degrees of freedom) combined with the MC
// render's own (from its standard errors), so a method error is claimed only beyond twice that
// noise. A model's auto-thickness variant ("qd@auto-thickness", docs/rendering.md#auto-thickness)
// splits against the oracle rendered the same way (row "oracle@auto-thickness": the MC's own
// slab R(r), T(r) where the object is thin), so that its method error is the thickness-aware
// method's.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compare/image/image_diff.h"
#include "compare/image/render_cache.h"
#include "compare/mc_reference.h"
#include "core/errors.h"
#include "render/exr_io.h"
#include "scene/scene.h"

namespace sssval {

/// \brief subsurface=sss+single, multiple_front=sss_front, multiple_back=sss_back,
///        single (the same layer on both sides).
std::vector<ImageLayerPair> PhysicalAovPairs();

/// \brief Every profile model the diffusion renderer supports (the non-single-scattering
///        models of diffusion/profile.h), in registry order.
std::vector<std::string> RenderableModels();

/// \brief Checks that a scene can be validated against the MC: it has a translucent object
///        (any lights: the MC renders point, spot and directional lights, render/delta_lights.h).
/// \throw BadInput "NAME: the scene has no translucent object"
void CheckValidationScene(const scene::Scene& scene);

/// The MC ground truth of a validation (validate-render, validate-external).
struct McGroundTruth {
    render::AovImage image{1, 1};
    std::uint64_t spp = 0;
    double seconds = 0.0;  ///< of the render that made the image (cached or not)
    bool cache_hit = false, resumed = false;
    nlohmann::json settings;  ///< McRenderSettingsJson
    std::vector<char> mask;   ///< per pixel: inside the object mask (any channel > 0)
};

/// \brief Renders or loads (render cache) the MC ground truth of a checked scene (at its
///        camera's size) and checks that its object mask is not empty.
/// \param progress optional, one line before and one after ("mc: cached, 16 spp, 0.1 s")
/// \throw BadInput for an empty mask (nothing to compare); RenderInterrupted
McGroundTruth RunMcGroundTruth(const scene::Scene& scene, const render::RenderScene& prepared,
                               const render::McRenderOptions& options,
                               const render::McRenderStop& stop, const RenderCacheControl& cache,
                               const std::function<void(const std::string&)>& progress = {});

/// \brief The provenance a validation's report.json starts with: command_line, version, git,
///        scene, scene_hash, width, height.
nlohmann::ordered_json ValidationJsonHeader(const std::string& command_line,
                                            const std::string& scene_name,
                                            const std::string& scene_hash, int width, int height);

/// \brief Creates dir and writes dir/reference.exr, the MC ground truth, with the provenance
///        attributes of a validation (program, sssval_version, git, scene, scene_hash) and
///        method "mc", spp.
/// \return the attributes without method and spp, for the validation's other images
/// \throw std::runtime_error "cannot write PATH: reason"
render::ExrAttributes WriteValidationReference(const std::string& dir, const std::string& program,
                                               const std::string& scene_name,
                                               const std::string& scene_hash,
                                               const render::AovImage& reference,
                                               std::uint64_t spp);

/// The oracle of a validation (see the file comment).
struct OracleOptions {
    McReferenceSettings mc;        ///< of each split (its seed: the first split's)
    McReferenceProvider provider;  ///< the MC references (CachedMcReferences)
    int splits = 2;                ///< independent references, >= 2
};

/// The model name of the oracle's row.
inline constexpr const char* kOracleRow = "oracle";

struct RenderValidationOptions {
    /// empty = RenderableModels(); a slab model may carry render::kAutoThicknessSuffix
    /// ("qd@auto-thickness": its layer with "thickness": "auto", docs/rendering.md#auto-thickness)
    std::vector<std::string> models;
    std::optional<OracleOptions> oracle;
    render::McRenderOptions mc;
    render::McRenderStop mc_stop;
    render::DiffusionRenderOptions diffusion;  ///< its progress callback is not used
    RenderCacheControl cache;
    double eps = 1e-2;  ///< of relMSE and the relative errors
};

/// The headline numbers of one pair (the "rgb" metrics inside the mask).
struct PairSummary {
    std::string pair;  ///< ImageLayerPair::Label()
    double relmse = 0.0;
    std::optional<double> bias_percent;
    double p95 = 0.0;
    std::optional<double> fraction_z_above_3;
    std::optional<double> edge_bias_percent, interior_bias_percent;
    std::size_t edge_pixels = 0, interior_pixels = 0;
    /// The oracle's row only: the standard errors of its three biases against the MC (its
    /// splits' spread and the MC render's standard errors, combined).
    std::optional<double> bias_noise, edge_bias_noise, interior_bias_noise;
};

/// One model's bias in one region split into profile and method (percent).
struct ErrorSplit {
    std::string pair;    ///< ImageLayerPair::Label()
    std::string region;  ///< "all", "edge" or "interior"
    std::optional<double> total, profile, method, method_noise;
    /// "profile", "method", "both" (neither exceeds the other twice), or "profile (method
    /// within noise)" when |method| <= 2 method_noise
    std::string dominant;
};

struct ModelRenderValidation {
    std::string model;
    double render_seconds = 0.0;  ///< of the render that made the image (cached or not)
    bool cache_hit = false;
    std::string error;  ///< the pipeline rejected the scene for this model (then no diff)
    std::optional<render::AovImage> image;
    std::optional<ImageDiffResult> diff;
    std::vector<PairSummary> pairs;  ///< PhysicalAovPairs order
    /// With an oracle: the model against the oracle render (the profile error), and the
    /// split of each pair's and region's bias.
    std::vector<PairSummary> against_oracle;
    std::vector<ErrorSplit> splits;
};

struct RenderValidation {
    std::string scene_name, scene_hash;
    int width = 0, height = 0;
    double eps = 1e-2;
    render::AovImage reference{1, 1};
    double mc_seconds = 0.0;
    std::uint64_t mc_spp = 0;
    bool mc_cache_hit = false, mc_resumed = false;
    /// The MC's own expected relMSE of `subsurface` over the mask: mean s^2 / (r^2 + eps)
    /// (its variance against the truth, from its standard errors).
    double mc_expected_relmse = 0.0;
    nlohmann::json mc_settings, diffusion_settings;
    std::vector<ModelRenderValidation> models;
};

/// \brief Renders (or loads) the MC once and the diffusion pipeline per model, and compares.
/// \param progress optional, one line per stage ("mc: rendering", "bd: cached", ...)
/// \throw BadInput for an unknown model, a scene the MC cannot render (delta
///        lights), that has no translucent object or none in view (an empty MC mask, over
///        which no metric is defined); RenderInterrupted after a signal
RenderValidation RunRenderValidation(const scene::Scene& scene,
                                     const RenderValidationOptions& options,
                                     const std::function<void(const std::string&)>& progress = {});

/// \brief The per-model strip file, relative to the output directory: "MODEL/strip_PAIR.png".
std::string StripPath(const std::string& model, const ImageLayerPair& pair);

/// \brief report.md: conventions, the table per model, the speed-against-error table, strips.
std::string FormatRenderValidationMarkdown(const RenderValidation& v,
                                           const std::string& command_line);

/// \brief report.json: every number of report.md, machine-readable.
nlohmann::ordered_json RenderValidationJson(const RenderValidation& v,
                                            const std::string& command_line);

/// \brief Writes into dir (created): report.md, report.json, reference.exr, and per model
///        MODEL/render.exr plus the image-diff outputs (metrics, errors.exr, strips).
/// \throw std::runtime_error "cannot write PATH: reason"
void WriteRenderValidation(const std::string& dir, const RenderValidation& v,
                           const std::string& command_line);

}  // namespace sssval
