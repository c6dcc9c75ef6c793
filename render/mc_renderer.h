#pragma once
// The Monte Carlo ground-truth renderer (`sssval render --method mc`,
// docs/rendering.md#2-mc-ground-truth): a volumetric path tracer from the camera whose random walk
// inside translucent objects is the MC kernel itself (mc/transport.h, TracePhoton on the object's
// mesh geometry): free flights tau = -ln u, Henyey-Greenstein scattering, the weighted estimator
// with Russian roulette, exact Fresnel reflection and refraction with total internal reflection.
//
// A camera path serves all three colour channels with a throughput per channel
// (docs/rendering.md#21-one-path-for-all-channels):
//   - meets a translucent object: reflection (probability F_r) or refraction (or, at the first
//     entry with McRenderOptions::split_first_refraction, both with weights), a walk inside and
//     an exit through the boundary with a weight per channel: a grey object's walk is the
//     kernel's, traced once for all channels; a chromatic object's picks a channel for every
//     free flight and weights every channel by MIS over the channels (render/chromatic_walk.h);
//     the path goes on outside from the exit point, in the refracted direction; inside a
//     chromatic object the light seen straight through it, where the exit ray meets only
//     emission, is added by its expectation before the first scattering
//     (docs/rendering.md#27-light-straight-through-by-its-expectation);
//   - meets an opaque Lambert surface: next-event estimation towards one area light (shadow
//     ray), then a cosine-sampled bounce with weight albedo; area lights found by a bounce from
//     a Lambert surface are not counted again (they were sampled);
//   - meets an area light or escapes to the environment: adds its radiance times the weight.
// Russian roulette ends long opaque bounce chains after kMinBounces (survival = the largest
// channel's throughput, at most 0.95); a path reaching kMaxBounces outside vertices ends (its
// light is lost, counted in the summary).
//
// Radiance AOVs, each per pixel with its standard error from per-sample second moments:
//   beauty       everything
//   surface      first meets a translucent surface and never visits a medium (Fresnel reflection)
//   subsurface   first meets a translucent surface and visited a medium, scattered >= 1 time:
//                = single (exactly 1 scattering event on the whole path) + multiple (>= 2)
//   unscattered  first meets a translucent surface, visited a medium, never scattered
//                (light refracted straight through; not in the list of
//                docs/rendering.md#2-mc-ground-truth, and needed for
//                beauty = surface + subsurface + unscattered + opaque + background)
//   front, back  the subsurface light split by where the path last left a medium towards the
//                light (in the forward sense: where the light entered), by the camera's
//                front/back rule (camera_model.h): front + back = subsurface
//   opaque       first meets an opaque surface
//   multiple_front, multiple_back
//                front and back without the single-scattered light (>= 2 scattering events):
//                what the diffusion pipeline's sss_front and sss_back model (its profiles are
//                the multiply scattered light; docs/rendering.md#like-for-like-pairs)
// and per pixel (no error): mask (fraction of samples whose first hit is translucent), normal
// (mean first-hit normal, outward) and depth (mean first-hit distance; 0 where nothing is hit).
//
// Two half images (docs/rendering.md#2-mc-ground-truth): every radiance AOV is also summed over
// the odd samples alone (sample index s odd, counted from the first sample of the render), so
// "<aov>_half0" (even samples: the full sums minus the odd ones) and "<aov>_half1" (odd
// samples) are two independent estimates of half the samples each, the layout imgdiff reads as
// the reference's noise floor. The split is by the sample's global index, so it is the same for
// any thread count and any split into passes, as the full image is.
//
// Determinism: sample s of pixel p draws from Philox streams keyed by (seed, p 2^32 + s) only
// (the kernel's event stream, the outside stream from block 2^63, the chromatic walk's channel
// choices and the delta lights' reflection chains further on), and each pixel's samples
// are summed in order by one thread, so an image is bitwise the same for any thread count and
// for any split of the samples into passes (a resumed run equals the uninterrupted one).

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.h"
#include "mc/simulation.h"
#include "render/image.h"
#include "render/render_scene.h"

namespace sssval::render {

enum RadianceAov : int {
    kBeauty,
    kSurface,
    kSubsurface,
    kSingle,
    kMultiple,
    kUnscattered,
    kFront,
    kBack,
    kOpaque,
    kMultipleFront,
    kMultipleBack,
    kRadianceAovs
};

/// \brief "beauty", "surface", ... (the EXR layer names).
const char* AovName(RadianceAov aov);

inline constexpr int kMinBounces = 4;
inline constexpr int kMaxBounces = 256;
/// Largest samples per pixel (the low 32 bits of a path's stream key).
inline constexpr std::uint64_t kMaxSpp = std::uint64_t{1} << 32;

/// The largest McRenderOptions::chromatic_long_flights (render/chromatic_walk.h's
/// kMaxLongFlights, which says why).
inline constexpr double kMaxChromaticLongFlights = 4.0;

struct McRenderOptions {
    std::uint64_t seed = 1;
    int threads = 0;                        ///< 0 = all cores
    mc::Roulette roulette;                  ///< inside media, as `sssval mc`
    std::uint64_t max_steps = 100'000'000;  ///< per medium visit, as `sssval mc`
    /// Quad and disc lights also by next-event estimation from every scattering event inside a
    /// medium (docs/rendering.md#26-area-lights-from-inside; off: the paths that leave the
    /// medium and hit the lights count them). nullopt (the default): on where it pays, when
    /// every translucent object has at most kAutoInsidePlanes face planes a quad or disc light
    /// can lie above (render/delta_lights.h): the cost per event grows with those planes, and
    /// on a curved mesh it costs more time than it saves variance (measured in the docs).
    std::optional<bool> area_lights_from_inside;
    /// Inside a chromatic medium, before the walk's first scattering, a flight that would
    /// pass straight through and leave into a ray meeting only emission (an area light, the
    /// environment) adds that light by its expectation W T (1 - R) L and samples only the other
    /// outcomes, a collision on [0, exit) or the reflection at the exit
    /// (docs/rendering.md#27-light-straight-through-by-its-expectation). A grey medium's kernel
    /// walk does not.
    bool straight_through_expected = true;
    /// k in [0, 4]: inside a chromatic medium each free flight's channel is chosen with
    /// probability proportional to throughput x albedo x (sigma_t,min / sigma_t,c)^k
    /// (render/chromatic_walk.h; docs/rendering.md#21-one-path-for-all-channels). 0 is Cycles'
    /// rule; larger k samples the longer flights, which lowers every channel's variance of
    /// light transmitted through a thin object and raises the short-flight channels' of
    /// reflected light (measured in the docs).
    double chromatic_long_flights = 0.0;
    /// Where a camera path first enters a translucent object it traces both outcomes of the
    /// Fresnel choice: the mirror reflection with weight F_r and the walk inside with weight
    /// 1 - F_r, instead of one by a random draw
    /// (docs/rendering.md#28-splitting-at-the-first-refraction). Off by default: on the grey
    /// sphere it lowers the per-sample variance 0.89x but costs more time than that (the walk
    /// at every sample, the reflected branch's rays), measured in the docs.
    bool split_first_refraction = false;
};

/// \brief Whether a render of `scene` with `options` reaches the quad and disc lights from
///        inside (McRenderOptions::area_lights_from_inside, its default decided for the scene).
bool AreaLightsFromInside(const RenderScene& scene, const McRenderOptions& options);

/// The exact running sums of a render: per pixel, per radiance AOV and channel, the sum of the
/// per-sample values and of their squares (double, in sample order), and the sums of the
/// geometric AOVs. Deterministic for a given scene, seed and sample count.
struct McRenderSums {
    int width = 0, height = 0;
    std::uint64_t samples = 0;              ///< per pixel
    std::vector<double> sum, sum2;          ///< [(pixel * kRadianceAovs + aov) * 3 + channel]
    std::vector<double> odd_sum, odd_sum2;  ///< the same over the odd samples only (half 1)
    std::vector<double> geometry;           ///< [pixel * 5 + k]: mask, normal x, y, z, depth
    /// paths: camera paths traced, one per sample and pixel (for all channels)
    std::uint64_t paths = 0, rays = 0, steps = 0, lost_paths = 0;

    McRenderSums() = default;
    McRenderSums(int w, int h);
    std::size_t Index(std::size_t pixel, int aov, int channel) const {
        return (pixel * kRadianceAovs + static_cast<std::size_t>(aov)) * 3 +
               static_cast<std::size_t>(channel);
    }
};

/// The rows one process renders in a pass spread over processes (render/mc_render_run.h):
/// rows y with y % stride == offset, interleaved so that every process gets a like share of
/// the object. The default is every row.
struct RowShare {
    int offset = 0;
    int stride = 1;
    bool Has(int y) const { return y % stride == offset; }
};

/// \brief Adds samples [sums.samples, sums.samples + count) of every pixel of `rows` to `sums`
///        (the other pixels' sums are unchanged; the counters count `rows` only).
/// \param keep_going called about every 0.1 s with the rows finished; false stops at the end of
///        the rows in progress and returns false (the sums are then unchanged: a pass is all or
///        nothing, so a stopped pass loses only itself)
/// \return true when the pass completed
/// \throw BadInput for too many samples
bool RenderMcPass(const RenderScene& scene, const McRenderOptions& options, std::uint64_t count,
                  McRenderSums& sums, const std::function<bool(int rows_done)>& keep_going = {},
                  const RowShare& rows = {});

/// \brief The image of the sums: means and standard errors of every radiance AOV, and the
///        geometric AOVs; with >= 2 samples also each radiance AOV's two halves, "<aov>_half0"
///        (the even samples: ceil(n/2)) and "<aov>_half1" (the odd: floor(n/2)), each with its
///        standard error. (half0 n0 + half1 n1) / n equals the full mean to rounding (the even
///        sums are the full sums minus the odd ones, a few ulps apart from summing them apart).
AovImage McRenderImage(const McRenderSums& sums);

/// \brief Image mean of one radiance AOV over the pixels of mask > 0 (all pixels when the mask
///        is empty), with its standard error (pixels treated as independent), per channel.
struct AovMean {
    std::array<double, 3> mean{}, std_error{};
};
AovMean MaskedMean(const McRenderSums& sums, RadianceAov aov);

/// \brief Largest relative standard error of the masked mean of beauty over the channels.
double MaskedRelativeError(const McRenderSums& sums);

}  // namespace sssval::render
