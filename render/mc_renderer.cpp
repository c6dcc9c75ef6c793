#include "render/mc_renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/parallel_loop.h"
#include "mc/event_rng.h"
#include "mc/fresnel_boundary.h"
#include "mc/photon_abort.h"
#include "mc/rng.h"
#include "mc/transport.h"
#include "render/chromatic_walk.h"
#include "render/delta_lights.h"
#include "render/sampling.h"

namespace sssval::render {
namespace {

constexpr double kInvPi = 1.0 / std::numbers::pi;
using scene::Facing;

// What one medium visit ended with: the kernel's record interface (a grey object, one weight
// for every channel) and the chromatic walk's (render/chromatic_walk.h, a throughput per
// channel).
struct WalkRecord {
    bool reflected = false;  // Fresnel reflection at the entry: the path stays outside
    bool exited = false;
    Vec3 exit_point, exit_direction, exit_normal;
    scene::Rgb weight{0.0, 0.0, 0.0};
    int scatters = 0;
    double absorbed = 0.0;

    // The kernel's (mc/transport.h).
    void Specular(double) { reflected = true; }
    double& Absorbed(int) { return absorbed; }
    void RouletteGain(double) {}
    void Lost(double) {}
    void ExitDirection(const Vec3& d, const Vec3& n, const mc::FresnelEvent& f) {
        exit_direction = mc::RefractDirection(d, n, f);
        exit_normal = n;
    }
    void Exit(bool, const Vec3& pos, double, double w, int scatters_so_far, double) {
        exited = true;
        exit_point = pos;
        weight = {w, w, w};
        scatters = scatters_so_far;
    }
    void Collision(const Vec3& pos, const Vec3& incident, double w, int n) {
        Collision(pos, incident, scene::Rgb{w, w, w}, n);
    }

    // The chromatic walk's.
    void Specular() { reflected = true; }
    void Lost() {}

    // Splitting at the first refraction (both walks): when split_entry is set the walk takes
    // the refraction with its whole weight and leaves the reflection, F_r, to the path, which
    // traces both (docs/rendering.md#28-splitting-at-the-first-refraction).
    bool split_entry = false;
    double entry_reflectance = -1.0;  // F_r when split (>= 0), else -1
    bool SplitEntry(double reflectance) {
        if (!split_entry) return false;
        entry_reflectance = reflectance;
        return true;
    }
    void Exit(const Vec3& pos, const Vec3& direction, const Vec3& normal, const scene::Rgb& t,
              int scatters_so_far) {
        exited = true;
        exit_point = pos;
        exit_direction = direction;
        exit_normal = normal;
        weight = t;
        scatters = scatters_so_far;
    }

    // The light seen straight through a chromatic medium by its expectation
    // (render/chromatic_walk.h, docs/rendering.md#27-light-straight-through-by-its-expectation):
    // set to the scene when on. straight[front][channel]: W x T x (1 - R) x the emission the exit
    // ray meets, per channel, summed over the walk's unscattered flights.
    const RenderScene* straight_scene = nullptr;
    scene::Rgb straight[2] = {};
    std::uint64_t straight_rays = 0;
    bool StraightThroughExpected() const { return straight_scene != nullptr; }
    // Whether the ray from the exit point x along d (outside) meets only emission, and which:
    // an area light before any surface (counted, as a path that leaves a medium without
    // scattering counts it), or nothing (the environment). As the path tracer's next vertex.
    bool SeenDirectly(const Vec3& x, const Vec3& d, scene::Rgb& radiance) {
        ++straight_rays;
        const scene::SurfaceHit hit =
            straight_scene->Surfaces().Intersect(x, d, kInfinity, Facing::kEntering);
        const std::optional<LightHit> light =
            straight_scene->Lights().Intersect(x, d, hit.Found() ? hit.distance : kInfinity);
        if (light) {
            radiance = light->radiance;
            return true;
        }
        if (hit.Found()) return false;
        radiance = straight_scene->Environment().Radiance(d);
        return true;
    }
    void StraightThrough(const Vec3& x, const Vec3& normal, const scene::Rgb& value) {
        scene::Rgb& sum = straight[straight_scene->Camera().IsFront(x, normal) ? 0 : 1];
        for (std::size_t c = 0; c < 3; ++c) sum[c] += value[c];
    }

    // Next-event estimation to the delta lights at every scattering event (render/delta_lights.h):
    // sums of weight x in-scattered light, [single scattering on the whole path][front][channel].
    const DeltaLights* delta = nullptr;
    mc::PhotonRng* delta_rng = nullptr;
    int object = 0, scatters_before = 0;
    scene::Rgb delta_light[2][2] = {};
    std::uint64_t delta_rays = 0;
    void Collision(const Vec3& pos, const Vec3& incident, const scene::Rgb& w, int n) {
        if (!delta) return;
        scene::Rgb light[2];
        delta->InScattered(object, pos, incident, light, *delta_rng, delta_rays);
        const int single = scatters_before + n == 1 ? 1 : 0;
        for (int side = 0; side < 2; ++side)
            for (std::size_t c = 0; c < 3; ++c)
                delta_light[single][side][c] += w[c] * light[side][c];
    }
};

enum class FirstHit { kNothing, kTranslucent, kOpaque };

// The per-sample values of one path, all channels.
struct SampleValues {
    double radiance[kRadianceAovs][3] = {};
    double geometry[5] = {};  // mask, normal x, y, z, depth
};

// One cache line per worker: the counters are written at every ray and walk, and two workers'
// counters in one line made the cores fight over it (2 threads ran 1.70x one, not 2x).
struct alignas(64) PathCounters {
    std::uint64_t rays = 0, steps = 0, lost = 0;
};

bool AnyPositive(const scene::Rgb& x) {
    return x[0] > 0.0 || x[1] > 0.0 || x[2] > 0.0;
}

static_assert(kMaxChromaticLongFlights == kMaxLongFlights);

// On the reflected branch of a split (docs/rendering.md#28-splitting-at-the-first-refraction) a
// walk, and a bounce before kMinBounces, survive with probability min(1, this x the largest
// channel's throughput).
constexpr double kReflectedBranchSurvival = 10.0;

class PathTracer {
  public:
    PathTracer(const RenderScene& scene, const McRenderOptions& options)
        : scene_(scene),
          options_(options),
          controls_{options.roulette.threshold, options.roulette.survival, options.max_steps},
          delta_(scene, options.area_lights_from_inside) {
        for (std::size_t i = 0; i < scene.Scene().objects.size(); ++i) {
            const TranslucentObject* object = scene.Translucent(static_cast<int>(i));
            if (!object) {
                media_.emplace_back();
                continue;
            }
            media_.emplace_back(
                ChromaticMedium(std::array<mc::KernelMedium, 3>{object->channels[0].MediumOf(0),
                                                                object->channels[1].MediumOf(0),
                                                                object->channels[2].MediumOf(0)},
                                options.chromatic_long_flights));
        }
    }

    // One camera path for all three channels (docs/rendering.md#21-one-path-for-all-channels):
    // an RGB throughput, the walk inside a grey object the kernel's, inside a chromatic one
    // render/chromatic_walk.h's.
    void Sample(int px, int py, std::uint64_t path_id, SampleValues& out,
                PathCounters& counters) const {
        mc::PhotonRng outside(options_.seed, path_id, mc::kSourceStreamBlock);
        mc::EventRng walk(options_.seed, path_id);
        mc::PhotonRng reflections(options_.seed, path_id, kReflectionStreamBlock);
        mc::PhotonRng choices(options_.seed, path_id, kChannelStreamBlock);
        const double jitter_x = outside.Uniform(), jitter_y = outside.Uniform();
        const Ray camera_ray = scene_.Camera().Generate(px, py, jitter_x, jitter_y);
        Vec3 o = camera_ray.origin, d = camera_ray.direction;
        scene::Rgb throughput{1.0, 1.0, 1.0};
        FirstHit first = FirstHit::kNothing;
        bool visited = false, front = false, count_lights = true;
        // The path has just left a medium in which it scattered: the quad and disc lights were
        // reached from every scattering event (render/delta_lights.h), so a hit on one of them
        // now is not counted again (docs/rendering.md#26-area-lights-from-inside).
        bool left_scattered = false;
        int scatters = 0;

        // Light reaching the camera along a path of this history (a delta light's next event
        // inside a medium brings its own scattering count and entry side).
        auto add_as = [&](const scene::Rgb& value, bool in_medium, int scattered,
                          bool entered_front) {
            auto to = [&](RadianceAov aov) {
                for (int c = 0; c < 3; ++c)
                    out.radiance[aov][c] += value[static_cast<std::size_t>(c)];
            };
            to(kBeauty);
            if (first == FirstHit::kOpaque) {
                to(kOpaque);
            } else if (first == FirstHit::kTranslucent) {
                if (!in_medium) {
                    to(kSurface);
                } else if (scattered == 0) {
                    to(kUnscattered);
                } else {
                    to(kSubsurface);
                    to(scattered == 1 ? kSingle : kMultiple);
                    to(entered_front ? kFront : kBack);
                    if (scattered > 1) to(entered_front ? kMultipleFront : kMultipleBack);
                }
            }
        };
        auto add = [&](const scene::Rgb& value) { add_as(value, visited, scatters, front); };
        auto times = [](const scene::Rgb& a, const scene::Rgb& b) {
            return scene::Rgb{a[0] * b[0], a[1] * b[1], a[2] * b[2]};
        };
        auto scale = [](const scene::Rgb& a, double k) {
            return scene::Rgb{a[0] * k, a[1] * k, a[2] * k};
        };

        // Splitting at the first refraction
        // (docs/rendering.md#28-splitting-at-the-first-refraction): the path's first entry into a
        // translucent object is taken by both outcomes, the walk inside with weight 1 - F_r and the
        // mirror reflection with weight F_r, which waits here while the walk's branch is traced to
        // its end and then goes on with the same streams.
        struct Pending {
            Vec3 o, d;
            scene::Rgb throughput;
            bool visited, front;
            int scatters, vertex;
        };
        std::optional<Pending> pending;
        bool split = !options_.split_first_refraction, lost = false;
        // On the reflected branch a walk (the reflection seen on a surface that sees the object
        // again) and an opaque bounce are taken by Russian roulette (kReflectedBranchSurvival):
        // its weight is F_r times what it met, mostly small, and without it the split took 6 %
        // more steps and 8 % more rays on the grey sphere for 1 % less variance.
        bool reflected_branch = false;
        // Ends a branch: true when the reflected one is left, now restored (its next vertex is
        // vertex + 1, as an unsplit reflection's).
        auto resume = [&](int& vertex) {
            if (!pending) return false;
            o = pending->o;
            d = pending->d;
            throughput = pending->throughput;
            visited = pending->visited;
            front = pending->front;
            scatters = pending->scatters;
            vertex = pending->vertex;
            count_lights = true;
            left_scattered = false;
            reflected_branch = true;
            pending.reset();
            return true;
        };

        for (int vertex = 0;; ++vertex) {
            if (vertex == kMaxBounces) {
                lost = true;
                if (resume(vertex)) continue;
                break;
            }
            ++counters.rays;
            const scene::SurfaceHit hit =
                scene_.Surfaces().Intersect(o, d, kInfinity, Facing::kEntering);
            const std::optional<LightHit> light =
                scene_.Lights().Intersect(o, d, hit.Found() ? hit.distance : kInfinity);
            if (light) {
                if (count_lights && !(left_scattered && delta_.CoversAreaLight(light->light)))
                    add(times(throughput, light->radiance));
                if (resume(vertex)) continue;
                break;
            }
            if (!hit.Found()) {
                add(times(throughput, scene_.Environment().Radiance(d)));
                if (resume(vertex)) continue;
                break;
            }
            const Vec3 x = o + hit.distance * d;
            const TranslucentObject* object = scene_.Translucent(hit.object);
            if (vertex == 0) {
                first = object ? FirstHit::kTranslucent : FirstHit::kOpaque;
                out.geometry[0] = object ? 1.0 : 0.0;
                out.geometry[1] = hit.normal.x;
                out.geometry[2] = hit.normal.y;
                out.geometry[3] = hit.normal.z;
                out.geometry[4] = hit.distance;
            }
            if (object) {
                if (reflected_branch) {
                    const double survive = std::min(
                        1.0, kReflectedBranchSurvival *
                                 std::max(throughput[0], std::max(throughput[1], throughput[2])));
                    if (!(outside.Uniform() < survive)) {
                        if (resume(vertex)) continue;
                        break;
                    }
                    for (double& t : throughput) t /= survive;
                }
                // The medium visit (random Fresnel choices: one path).
                WalkRecord record;
                if (!delta_.Empty()) {
                    record.delta = &delta_;
                    record.delta_rng = &reflections;
                    record.object = hit.object;
                    record.scatters_before = scatters;
                }
                const ChromaticMedium& medium = *media_[static_cast<std::size_t>(hit.object)];
                // The expectation replaces the analog straight-through exit, so the path must
                // have a vertex left for it (an exit at kMaxBounces would be lost).
                if (options_.straight_through_expected && vertex + 1 < kMaxBounces)
                    record.straight_scene = &scene_;
                record.split_entry = !split;
                if (medium.Grey())
                    counters.steps += mc::TracePhoton<true, false>(object->channels[0], controls_,
                                                                   mc::Entry{o, d}, walk, record);
                else
                    counters.steps +=
                        TraceChromatic(*object->mesh, medium, controls_, mc::Entry{o, d},
                                       throughput, walk, choices, record);
                counters.rays += record.delta_rays + record.straight_rays;
                if (record.entry_reflectance >= 0.0) {  // split: the walk's share is 1 - F_r
                    split = true;
                    const double r = record.entry_reflectance;
                    if (r > 0.0)
                        pending = Pending{x,
                                          mc::ReflectDirection(d, -hit.normal, -Dot(d, hit.normal)),
                                          scale(throughput, r),
                                          visited,
                                          front,
                                          scatters,
                                          vertex};
                    throughput = scale(throughput, 1.0 - r);
                }
                for (int side = 0; side < 2; ++side)
                    if (AnyPositive(record.straight[side]))
                        add_as(times(throughput, record.straight[side]), true, scatters, side == 0);
                for (int single = 0; single < 2; ++single)
                    for (int side = 0; side < 2; ++side)
                        if (AnyPositive(record.delta_light[single][side]))
                            add_as(times(throughput, record.delta_light[single][side]), true,
                                   single ? 1 : 2, side == 0);
                if (record.reflected) {
                    o = x;
                    d = mc::ReflectDirection(d, -hit.normal, -Dot(d, hit.normal));
                    count_lights = true;
                    left_scattered = false;
                    continue;
                }
                if (!record.exited) {  // absorbed (roulette), or the step cap
                    if (resume(vertex)) continue;
                    break;
                }
                visited = true;
                scatters += record.scatters;
                throughput = times(throughput, record.weight);
                front = scene_.Camera().IsFront(record.exit_point, record.exit_normal);
                o = record.exit_point;
                d = record.exit_direction;
                count_lights = true;
                left_scattered = record.scatters > 0;
                continue;
            }
            // An opaque Lambert surface: next-event estimation to one area light, then a
            // cosine-weighted bounce.
            const scene::Rgb& albedo = scene_.Scene().objects[hit.object].lambert->albedo;
            const double choice = outside.Uniform(), u1 = outside.Uniform(), u2 = outside.Uniform();
            if (const auto sample = scene_.Lights().Sample(x, choice, u1, u2)) {
                const double cos_x = Dot(sample->direction, hit.normal);
                if (cos_x > 0.0 && AnyPositive(sample->radiance)) {
                    // Another area light in between shadows it (RenderScene::Occluded).
                    if (!scene_.Occluded(x, sample->direction, sample->distance * (1.0 - 1e-9),
                                         hit.normal, counters.rays)) {
                        scene::Rgb value;
                        for (std::size_t c = 0; c < 3; ++c)
                            value[c] = throughput[c] * albedo[c] * kInvPi * cos_x *
                                       sample->radiance[c] / sample->pdf;
                        add(value);
                    }
                }
            }
            if (!delta_.Empty()) {
                const scene::Rgb e = delta_.LambertIrradiance(x, hit.normal, counters.rays);
                scene::Rgb value;
                for (std::size_t c = 0; c < 3; ++c)
                    value[c] = throughput[c] * albedo[c] * kInvPi * e[c];
                add(value);
            }
            throughput = times(throughput, albedo);
            const double b1 = outside.Uniform(), b2 = outside.Uniform(), r = outside.Uniform();
            if (vertex + 1 >= kMinBounces || reflected_branch) {
                // Survival by the largest channel, so that no channel's weight grows by more
                // than 1 / 0.95 per bounce (on a reflected branch's first bounces: above 0.1).
                const double largest =
                    std::max(throughput[0], std::max(throughput[1], throughput[2]));
                const double survive = vertex + 1 >= kMinBounces
                                           ? std::min(0.95, largest)
                                           : std::min(1.0, kReflectedBranchSurvival * largest);
                if (!(r < survive)) {
                    if (resume(vertex)) continue;
                    break;
                }
                for (double& t : throughput) t /= survive;
            }
            if (!AnyPositive(throughput)) {
                if (resume(vertex)) continue;
                break;
            }
            o = x;
            d = CosineHemisphere(hit.normal, b1, b2);
            count_lights = false;  // area lights were sampled at this vertex
            left_scattered = false;
        }
        if (lost) ++counters.lost;  // once per path, whichever branch was cut
    }

  private:
    const RenderScene& scene_;
    McRenderOptions options_;
    mc::TransportControls controls_;
    DeltaLights delta_;
    std::vector<std::optional<ChromaticMedium>> media_;  ///< per scene object (opaque: none)
};

}  // namespace

bool AreaLightsFromInside(const RenderScene& scene, const McRenderOptions& options) {
    return DeltaLights(scene, options.area_lights_from_inside).AreaLightsFromInside();
}

const char* AovName(RadianceAov aov) {
    static constexpr const char* kNames[kRadianceAovs] = {
        "beauty", "surface", "subsurface", "single",         "multiple",     "unscattered",
        "front",  "back",    "opaque",     "multiple_front", "multiple_back"};
    return kNames[aov];
}

McRenderSums::McRenderSums(int w, int h)
    : width(w),
      height(h),
      sum(static_cast<std::size_t>(w) * h * kRadianceAovs * 3, 0.0),
      sum2(sum.size(), 0.0),
      odd_sum(sum.size(), 0.0),
      odd_sum2(sum.size(), 0.0),
      geometry(static_cast<std::size_t>(w) * h * 5, 0.0) {}

bool RenderMcPass(const RenderScene& scene, const McRenderOptions& options, std::uint64_t count,
                  McRenderSums& sums, const std::function<bool(int rows_done)>& keep_going,
                  const RowShare& rows) {
    if (count == 0 || sums.samples + count > kMaxSpp || sums.samples + count < count)
        throw BadInput("samples per pixel: must be in [1, 2^32] in all");
    const int width = scene.Camera().Width(), height = scene.Camera().Height();
    if (sums.width != width || sums.height != height)
        throw BadInput("render sums: size differs from the camera's");
    if (options.threads < 0) throw BadInput("threads: must be >= 0");
    if (rows.stride < 1 || rows.offset < 0 || rows.offset >= rows.stride)
        throw BadInput("row share: offset must be in [0, stride)");
    // This process's rows: offset, offset + stride, ...
    const int share_rows = rows.offset < height ? (height - 1 - rows.offset) / rows.stride + 1 : 0;

    // The pass works on copies and replaces the sums only when it completes.
    std::vector<double> sum = sums.sum, sum2 = sums.sum2, geometry = sums.geometry;
    std::vector<double> odd_sum = sums.odd_sum, odd_sum2 = sums.odd_sum2;
    const PathTracer tracer(scene, options);
    const std::uint64_t first_sample = sums.samples;
    const std::uint64_t aborted_before = mc::AbortedPhotons();

    const unsigned workers =
        ParallelWorkers(options.threads, static_cast<std::size_t>(std::max(1, share_rows)));
    std::atomic<int> rows_done{0};
    std::vector<PathCounters> counters(workers);
    using Clock = std::chrono::steady_clock;
    auto last_report = Clock::now();

    // One item per row of this process's share (core/parallel_loop.h).
    ParallelItems(static_cast<std::size_t>(share_rows), workers, [&](unsigned id, std::size_t row) {
        const int y = rows.offset + static_cast<int>(row) * rows.stride;
        for (int x = 0; x < width; ++x) {
            const std::size_t pixel = static_cast<std::size_t>(y) * width + x;
            for (std::uint64_t s = first_sample; s < first_sample + count; ++s) {
                SampleValues v;
                tracer.Sample(x, y, (static_cast<std::uint64_t>(pixel) << 32) | s, v, counters[id]);
                for (int a = 0; a < kRadianceAovs; ++a)
                    for (int c = 0; c < 3; ++c) {
                        const double value = v.radiance[a][c];
                        const std::size_t i = sums.Index(pixel, a, c);
                        sum[i] += value;
                        sum2[i] += value * value;
                        if (s & 1) {  // half 1 (see the header)
                            odd_sum[i] += value;
                            odd_sum2[i] += value * value;
                        }
                    }
                for (int k = 0; k < 5; ++k) geometry[pixel * 5 + k] += v.geometry[k];
            }
        }
        rows_done.fetch_add(1);
        if (id == 0 && keep_going && Clock::now() - last_report > std::chrono::milliseconds(100)) {
            last_report = Clock::now();
            return keep_going(rows_done.load());
        }
        return true;
    });
    // A photon cut short by a stop request (mc/photon_abort.h) would bias the pass: drop it.
    if (rows_done.load() < share_rows || mc::AbortedPhotons() > aborted_before) return false;

    sums.sum.swap(sum);
    sums.sum2.swap(sum2);
    sums.odd_sum.swap(odd_sum);
    sums.odd_sum2.swap(odd_sum2);
    sums.geometry.swap(geometry);
    sums.samples += count;
    sums.paths += count * static_cast<std::uint64_t>(width) * share_rows;
    for (const PathCounters& k : counters) {
        sums.rays += k.rays;
        sums.steps += k.steps;
        sums.lost_paths += k.lost;
    }
    if (keep_going) keep_going(share_rows);
    return true;
}

namespace {

// Mean and standard error of the mean from the sums of n values and of their squares.
void MeanAndError(double s1, double s2, double n, double& mean, double& error) {
    mean = s1 / n;
    const double variance = n > 1.0 ? std::max(0.0, (s2 - s1 * mean) / (n - 1.0)) : 0.0;
    error = std::sqrt(variance / n);
}

}  // namespace

AovImage McRenderImage(const McRenderSums& sums) {
    AovImage image(sums.width, sums.height);
    for (int a = 0; a < kRadianceAovs; ++a) image.AddLayer(AovName(static_cast<RadianceAov>(a)));
    image.AddLayer("mask", false);
    image.AddLayer("normal", false);
    image.AddLayer("depth", false);
    const double n = static_cast<double>(sums.samples);
    if (sums.samples == 0) return image;
    // The halves need a sample each (with one sample half 1 would be empty).
    const bool halves = sums.samples >= 2;
    const double n1 = static_cast<double>(sums.samples / 2), n0 = n - n1;
    std::vector<std::string> half_names;  // [aov * 2 + k]
    for (int a = 0; a < kRadianceAovs; ++a)
        for (int k = 0; k < 2; ++k)
            half_names.push_back(std::string(AovName(static_cast<RadianceAov>(a))) + "_half" +
                                 std::to_string(k));
    if (halves)
        for (const std::string& name : half_names) image.AddLayer(name);
    for (int y = 0; y < sums.height; ++y)
        for (int x = 0; x < sums.width; ++x) {
            const std::size_t pixel = static_cast<std::size_t>(y) * sums.width + x;
            for (int a = 0; a < kRadianceAovs; ++a) {
                RgbF mean{}, error{};
                for (int c = 0; c < 3; ++c) {
                    double m, e;
                    MeanAndError(sums.sum[sums.Index(pixel, a, c)],
                                 sums.sum2[sums.Index(pixel, a, c)], n, m, e);
                    mean[c] = static_cast<float>(m);
                    error[c] = static_cast<float>(e);
                }
                image.SetMean(AovName(static_cast<RadianceAov>(a)), x, y, mean);
                image.SetStdError(AovName(static_cast<RadianceAov>(a)), x, y, error);
                if (!halves) continue;
                RgbF half_mean[2]{}, half_error[2]{};
                for (int c = 0; c < 3; ++c) {
                    const std::size_t i = sums.Index(pixel, a, c);
                    double m, e;
                    MeanAndError(sums.sum[i] - sums.odd_sum[i], sums.sum2[i] - sums.odd_sum2[i], n0,
                                 m, e);
                    half_mean[0][c] = static_cast<float>(m);
                    half_error[0][c] = static_cast<float>(e);
                    MeanAndError(sums.odd_sum[i], sums.odd_sum2[i], n1, m, e);
                    half_mean[1][c] = static_cast<float>(m);
                    half_error[1][c] = static_cast<float>(e);
                }
                for (int k = 0; k < 2; ++k) {
                    image.SetMean(half_names[a * 2 + k], x, y, half_mean[k]);
                    image.SetStdError(half_names[a * 2 + k], x, y, half_error[k]);
                }
            }
            const double* g = &sums.geometry[pixel * 5];
            const float mask = static_cast<float>(g[0] / n);
            image.SetMean("mask", x, y, {mask, mask, mask});
            image.SetMean("normal", x, y,
                          {static_cast<float>(g[1] / n), static_cast<float>(g[2] / n),
                           static_cast<float>(g[3] / n)});
            const float depth = static_cast<float>(g[4] / n);
            image.SetMean("depth", x, y, {depth, depth, depth});
        }
    return image;
}

AovMean MaskedMean(const McRenderSums& sums, RadianceAov aov) {
    AovMean result;
    const std::size_t pixels = static_cast<std::size_t>(sums.width) * sums.height;
    const double n = static_cast<double>(sums.samples);
    std::size_t covered = 0;
    for (std::size_t p = 0; p < pixels; ++p)
        if (sums.geometry[p * 5] > 0.0) ++covered;
    const bool all = covered == 0;
    const double count = static_cast<double>(all ? pixels : covered);
    if (sums.samples == 0) return result;
    for (int c = 0; c < 3; ++c) {
        double mean = 0.0, variance = 0.0;
        for (std::size_t p = 0; p < pixels; ++p) {
            if (!all && !(sums.geometry[p * 5] > 0.0)) continue;
            double m, e;
            MeanAndError(sums.sum[sums.Index(p, aov, c)], sums.sum2[sums.Index(p, aov, c)], n, m,
                         e);
            mean += m;
            variance += e * e;
        }
        result.mean[static_cast<std::size_t>(c)] = mean / count;
        result.std_error[static_cast<std::size_t>(c)] = std::sqrt(variance) / count;
    }
    return result;
}

double MaskedRelativeError(const McRenderSums& sums) {
    const AovMean m = MaskedMean(sums, kBeauty);
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
        const double mean = m.mean[static_cast<std::size_t>(c)];
        const double rel = mean > 0.0 ? m.std_error[static_cast<std::size_t>(c)] / mean : kInfinity;
        worst = std::max(worst, rel);
    }
    return worst;
}

}  // namespace sssval::render
