#include "render/diffusion_renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/cpu_time.h"
#include "core/errors.h"
#include "core/parallel_loop.h"
#include "mc/rng.h"
#include "render/memory_estimate.h"
#include "render/phong_lighting.h"
#include "render/surface_irradiance.h"
#include "scene/local_thickness.h"

namespace sssval::render {
namespace {

using Clock = std::chrono::steady_clock;
using scene::Facing;
constexpr double kInvPi = 1.0 / std::numbers::pi;

struct PixelValues {
    double radiance[kDiffusionAovs][3] = {};
    double geometry[5] = {};  // mask, normal x, y, z, depth
};

struct Counters {
    std::uint64_t translucent = 0, nodes = 0, evaluations = 0, rays = 0;
    std::uint64_t directional = 0, clamped = 0;
};

class Shader {
  public:
    Shader(const RenderScene& scene, const std::vector<std::unique_ptr<SubsurfaceExitance>>& sss,
           const DiffusionRenderOptions& options)
        : scene_(scene), sss_(sss), options_(options) {}

    // Adds one camera sample of pixel (px, py) to v.
    void Sample(int px, int py, std::uint64_t path_id, PixelValues& v, Counters& k) const {
        mc::PhotonRng rng(options_.subsurface.seed, path_id, mc::kSourceStreamBlock);
        const double a = rng.Uniform(), b = rng.Uniform();
        const Ray ray = scene_.Camera().Generate(px, py, a, b);
        ++k.rays;
        const scene::SurfaceHit hit =
            scene_.Surfaces().Intersect(ray.origin, ray.direction, kInfinity, Facing::kEntering);
        const auto light = scene_.Lights().Intersect(ray.origin, ray.direction,
                                                     hit.Found() ? hit.distance : kInfinity);
        if (light) {
            for (int c = 0; c < 3; ++c) v.radiance[kDiffBeauty][c] += light->radiance[c];
            return;
        }
        if (!hit.Found()) {
            const scene::Rgb l = scene_.Environment().Radiance(ray.direction);
            for (int c = 0; c < 3; ++c) v.radiance[kDiffBeauty][c] += l[c];
            return;
        }
        const Vec3 x = ray.origin + hit.distance * ray.direction;
        const Vec3& n = hit.normal;
        const SubsurfaceExitance* sss = sss_[static_cast<std::size_t>(hit.object)].get();
        v.geometry[0] += sss ? 1.0 : 0.0;
        v.geometry[1] += n.x;
        v.geometry[2] += n.y;
        v.geometry[3] += n.z;
        v.geometry[4] += hit.distance;
        const int samples = options_.subsurface.irradiance_samples;
        if (!sss) {
            const scene::Rgb& albedo = scene_.Scene().objects[hit.object].lambert->albedo;
            const SurfaceIrradiance e = IrradianceAt(scene_, x, n, 1.0, samples, rng, k.rays);
            for (int c = 0; c < 3; ++c)
                v.radiance[kDiffBeauty][c] += albedo[c] * kInvPi * e.surface[c];
            return;
        }
        ++k.translucent;
        const SwissMaterial& m = sss->Material();
        const Vec3 w_o = -ray.direction;
        const double cos_o = std::max(0.0, Dot(n, w_o));
        // Thickness auto: the object's thickness behind x (only when a layer asks for it).
        double thickness = kInfinity;
        if (sss->AutoThickness()) {
            thickness = scene::LocalThickness(scene_.Surfaces(), x, n, &k.rays);
        }
        const Exitance ex = sss->At(x, n, options_.max_solid_angle, thickness);
        k.nodes += ex.nodes_visited;
        k.evaluations += ex.profile_evaluations;
        k.directional += ex.directional_evaluations;
        k.clamped += ex.directional_clamped;
        const double lobe = ExitantRadianceFactor(cos_o, m.eta);
        const SurfaceIrradiance e = IrradianceAt(scene_, x, n, m.eta, samples, rng, k.rays);
        const scene::Rgb spec1 = PhongLighting(scene_, x, n, w_o, m.lobes[0], samples, rng, k.rays);
        const scene::Rgb spec2 = PhongLighting(scene_, x, n, w_o, m.lobes[1], samples, rng, k.rays);
        const double f1 = m.lobes[0].weight * LobeFresnel(m.lobes[0], cos_o);
        const double f2 = m.lobes[1].weight * LobeFresnel(m.lobes[1], cos_o);
        const SssLayer& top = m.layers[kTop];
        for (int c = 0; c < 3; ++c) {
            double front = 0.0, back = 0.0, per_layer[kSssLayers] = {};
            for (int l = 0; l < kSssLayers; ++l) {
                const SssLayer& layer = m.layers[l];
                // top: front and back; middle: front only; bottom: back only.
                const double f =
                    l == kBottom ? 0.0 : lobe * layer.weight * layer.front_weight * ex.front[l][c];
                const double bk =
                    l == kMiddle ? 0.0 : lobe * layer.weight * layer.back_weight * ex.back[l][c];
                front += f;
                back += bk;
                per_layer[l] = f + bk;
            }
            const double single =
                lobe * top.weight *
                (top.front_weight * ex.single_front[c] + top.back_weight * ex.single_back[c]);
            const double diffuse = m.diffuse_weight * m.diffuse_color[c] * kInvPi * e.surface[c];
            const double base = BlendLayers(m.blend, front + back + single, diffuse);
            auto put = [&](int aov, double value) { v.radiance[aov][c] += value; };
            put(kDiffBeauty, Compose(m.layering, spec1[c], f1, spec2[c], f2, base));
            put(kDiffSss, front + back);
            put(kDiffSssFront, front);
            put(kDiffSssBack, back);
            put(kDiffSssTop, per_layer[kTop]);
            put(kDiffSssMiddle, per_layer[kMiddle]);
            put(kDiffSssBottom, per_layer[kBottom]);
            put(kDiffSingle, single);
            put(kDiffDiffuse, diffuse);
            put(kDiffSpec1, spec1[c]);
            put(kDiffSpec2, spec2[c]);
            put(kDiffIrradiance, e.surface[c]);
        }
    }

  private:
    const RenderScene& scene_;
    const std::vector<std::unique_ptr<SubsurfaceExitance>>& sss_;
    const DiffusionRenderOptions& options_;
};

double Seconds(Clock::duration d) {
    return std::chrono::duration<double>(d).count();
}

}  // namespace

const char* DiffusionAovName(int aov) {
    static constexpr const char* kNames[kDiffusionAovs] = {
        "beauty",     "sss",    "sss_front", "sss_back", "sss_top", "sss_middle",
        "sss_bottom", "single", "diffuse",   "spec1",    "spec2",   "irradiance"};
    return kNames[aov];
}

DiffusionRender RenderDiffusion(const RenderScene& scene,
                                const std::vector<std::optional<SwissMaterial>>& materials,
                                const DiffusionRenderOptions& options) {
    const std::size_t objects = scene.Scene().objects.size();
    if (materials.size() != objects)
        throw BadInput("diffusion render: one material per object is needed");
    if (!(options.max_solid_angle >= 0.0) || !std::isfinite(options.max_solid_angle))
        throw BadParameter("max-solid-angle", "must be >= 0");
    if (options.pixel_samples < 1) throw BadParameter("pixel-samples", "must be >= 1");
    if (options.subsurface.irradiance_samples < 1)
        throw BadParameter("irradiance-samples", "must be >= 1");

    DiffusionRender out;
    std::vector<std::unique_ptr<SubsurfaceExitance>> sss(objects);
    for (std::size_t i = 0; i < objects; ++i) {
        if (!scene.IsTranslucent(static_cast<int>(i))) continue;
        if (!materials[i]) throw BadInput("diffusion render: a material is missing");
        const std::string label =
            "objects[" + std::to_string(i) + "] '" + scene.Scene().objects[i].name + "': ";
        try {
            sss[i] = std::make_unique<SubsurfaceExitance>(scene, static_cast<int>(i), *materials[i],
                                                          options.subsurface, options.maps.get());
        } catch (const BadParameter&) {
            throw;  // about a render option, not this object
        } catch (const BadInput& e) {
            throw BadInput(label + e.what());
        }
        out.stats.map_seconds += sss[i]->MapSeconds();
        out.stats.tree_seconds += sss[i]->TreeSeconds();
        out.stats.profile_seconds += sss[i]->ProfileSeconds();
        out.stats.map_cpu_seconds += sss[i]->MapCpuSeconds();
        out.stats.profile_cpu_seconds += sss[i]->ProfileCpuSeconds();
        if (sss[i]->MapReused()) ++out.stats.maps_reused;
        out.stats.points += sss[i]->Map().points.size();
        out.stats.tree_nodes += sss[i]->Tree().Nodes();
        if (!sss[i]->MapReused()) out.stats.rays += sss[i]->Map().rays;  // traced here
    }

    const int width = scene.Camera().Width(), height = scene.Camera().Height();
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    // The maps are sized now: the whole render must fit (render/memory_estimate.h).
    CheckRenderFitsInMemory(
        "a " + std::to_string(width) + "x" + std::to_string(height) + " diffusion render with " +
            std::to_string(out.stats.points) + " illumination points (--sample-spacing)",
        pixels * DiffusionRenderBytesPerPixel() + out.stats.points * IlluminationPointBytes());
    std::vector<PixelValues> values(pixels);
    const Shader shader(scene, sss, options);
    const unsigned workers =
        ParallelWorkers(options.subsurface.threads, static_cast<std::size_t>(height));
    std::vector<Counters> counters(workers);
    std::atomic<int> rows_done{0};
    auto last = Clock::now();
    const auto begin = Clock::now();
    const double cpu = ProcessCpuSeconds();
    ParallelItems(static_cast<std::size_t>(height), workers, [&](unsigned id, std::size_t row) {
        const int y = static_cast<int>(row);
        for (int x = 0; x < width; ++x) {
            const std::size_t p = static_cast<std::size_t>(y) * width + x;
            PixelValues& v = values[p];
            for (int s = 0; s < options.pixel_samples; ++s)
                shader.Sample(x, y,
                              (static_cast<std::uint64_t>(p) << 32) | static_cast<unsigned>(s), v,
                              counters[id]);
        }
        rows_done.fetch_add(1);
        if (id == 0 && options.progress && Clock::now() - last > std::chrono::milliseconds(100)) {
            last = Clock::now();
            options.progress(rows_done.load());
        }
    });
    out.stats.shading_seconds = Seconds(Clock::now() - begin);
    out.stats.shading_cpu_seconds = ProcessCpuSeconds() - cpu;
    if (options.progress) options.progress(height);
    for (const Counters& k : counters) {
        out.stats.translucent_samples += k.translucent;
        out.stats.nodes_visited += k.nodes;
        out.stats.profile_evaluations += k.evaluations;
        out.stats.directional_evaluations += k.directional;
        out.stats.directional_clamped += k.clamped;
        out.stats.rays += k.rays;
    }

    // The image, and the masked means in double.
    out.image = AovImage(width, height);
    for (int a = 0; a < kDiffusionAovs; ++a) out.image.AddLayer(DiffusionAovName(a), false);
    out.image.AddLayer("mask", false);
    out.image.AddLayer("normal", false);
    out.image.AddLayer("depth", false);
    const double inv = 1.0 / options.pixel_samples;
    std::size_t covered = 0;
    for (const PixelValues& v : values)
        if (v.geometry[0] > 0.0) ++covered;
    std::array<std::array<double, 3>, kDiffusionAovs> sums{};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const PixelValues& v = values[static_cast<std::size_t>(y) * width + x];
            const bool in_mask = covered == 0 || v.geometry[0] > 0.0;
            for (int a = 0; a < kDiffusionAovs; ++a) {
                RgbF mean;
                for (int c = 0; c < 3; ++c) {
                    const double m = v.radiance[a][c] * inv;
                    mean[c] = static_cast<float>(m);
                    if (in_mask) sums[a][c] += m;
                }
                out.image.SetMean(DiffusionAovName(a), x, y, mean);
            }
            const float mask = static_cast<float>(v.geometry[0] * inv);
            out.image.SetMean("mask", x, y, {mask, mask, mask});
            out.image.SetMean(
                "normal", x, y,
                {static_cast<float>(v.geometry[1] * inv), static_cast<float>(v.geometry[2] * inv),
                 static_cast<float>(v.geometry[3] * inv)});
            const float depth = static_cast<float>(v.geometry[4] * inv);
            out.image.SetMean("depth", x, y, {depth, depth, depth});
        }
    const double count = static_cast<double>(covered == 0 ? pixels : covered);
    for (int a = 0; a < kDiffusionAovs; ++a)
        for (int c = 0; c < 3; ++c) out.masked_mean[a][c] = sums[a][c] / count;
    return out;
}

}  // namespace sssval::render
