#include "render/subsurface_exitance.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/cpu_time.h"
#include "core/errors.h"
#include "core/fresnel.h"
#include "diffusion/profile.h"
#include "diffusion/single_scattering.h"
#include "render/profile_table_cache.h"
#include "render/slab_profile_grid.h"

namespace sssval::render {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// Relative tolerance of the single-scattering quadrature at the table nodes.
constexpr double kSingleRelTol = 1e-9;

// The one model whose value depends on the incident direction (diffusion/dirpole.h).
constexpr const char* kDirectionalModel = "dirpole";

DirpoleVec ToDirpole(const Vec3& v) {
    return {v.x, v.y, v.z};
}

}  // namespace

double ExitantRadianceFactor(double cos_o, double eta) {
    const double fdr_ext = 2.0 * FresnelMoment1(1.0 / eta);
    return (1.0 - FresnelReflectance(cos_o, 1.0 / eta)) / (std::numbers::pi * (1.0 - fdr_ext));
}

IlluminationMapOptions MaterialMapOptions(const SwissMaterial& material,
                                          const SubsurfaceOptions& options) {
    double min_mfp = kInfinity, top_mfp = kInfinity;
    for (int l = 0; l < kSssLayers; ++l) {
        const SssLayer& layer = material.layers[l];
        if (layer.weight == 0.0) continue;
        for (int c = 0; c < 3; ++c) {
            const double mfp = layer.channels[c].MeanFreePath();  // 1 / sigma_t': no eta, no d
            min_mfp = std::min(min_mfp, mfp);
            if (l == kTop) top_mfp = std::min(top_mfp, mfp);
        }
    }
    if (!std::isfinite(top_mfp)) top_mfp = min_mfp;  // no top layer: the first one present
    IlluminationMapOptions map_options;
    map_options.spacing = options.spacing_mfp * top_mfp;
    map_options.irradiance_samples = options.irradiance_samples;
    map_options.seed = options.seed;
    map_options.threads = options.threads;
    return map_options;
}

SubsurfaceExitance::SubsurfaceExitance(const RenderScene& scene, int object,
                                       const SwissMaterial& material,
                                       const SubsurfaceOptions& options, IlluminationCache* maps)
    : material_(material) {
    std::vector<ProfileSet::Function> functions, single;
    std::vector<std::vector<ProfileSet::Function>> transmit;  // per active slab layer
    // The table keys: the profiles of each set, in order (profile_table_cache.h).
    std::string key, single_key;
    std::vector<std::string> transmit_key;
    double min_mfp = kInfinity;
    for (int l = 0; l < kSssLayers; ++l) {
        SssLayer& layer = material_.layers[l];
        if (layer.weight == 0.0) continue;
        active_.push_back(l);
        const std::string label = std::string("layer '") + LayerName(l) + "': ";
        const ModelInfo* info = FindModel(layer.model);
        if (layer.model == "auto")
            throw BadInput(label +
                           "model auto must be resolved before rendering "
                           "(cli/swiss_auto.h)");
        if (!info) throw BadInput(label + "unknown model '" + layer.model + "'");
        const bool slab = std::isfinite(layer.thickness);
        if (layer.auto_thickness && slab)
            throw BadInput(label + "thickness is either a number or auto, not both");
        if (layer.auto_thickness && !info->handles_slab)
            throw BadInput(label + "model " + layer.model +
                           " is semi-infinite; thickness auto needs a slab model "
                           "(multipole, qd, ext)");
        if (slab && !(layer.thickness > 0.0))
            throw BadInput(label + "the thickness must be > 0 mm");
        if (slab && !info->handles_slab)
            throw BadInput(label + "model " + layer.model +
                           " is semi-infinite; a layer with a thickness needs a "
                           "slab model (multipole, qd, ext)");
        // A user model by what its values come from (a table's digest, a Python function's
        // registration), so that a model redefined in a process gets tables of its own.
        const std::string model_key =
            layer.model + (info->content_key.empty() ? "" : "@" + info->content_key);
        thickness_.push_back(layer.thickness);
        directional_.emplace_back();
        directional_.back().on = layer.model == kDirectionalModel;
        transmit.emplace_back();
        transmit_key.emplace_back();
        for (int c = 0; c < 3; ++c) {
            OpticalParams p = layer.channels[c];
            p.eta = material_.eta;
            p.thickness = layer.thickness;  // kInfinity: semi-infinite
            p.eta_below.reset();
            std::shared_ptr<const Profile> profile;
            try {
                profile = MakeProfile(layer.model, p);
            } catch (const BadInput& e) {
                throw BadInput(label + e.what());
            }
            functions.push_back([profile](double r) { return profile->Reflectance(r).value; });
            if (directional_.back().on) {
                // The same coefficients as the profile's (default ModelOptions); the profile
                // above, its normal-incidence reduction, keeps the kernel and the near field.
                directional_.back().scatters[c] = p.SigmaSReduced() > 0.0;
                if (directional_.back().scatters[c])
                    directional_.back().coeffs[c] = DeriveDirpole(p, ModelOptions{}.moments);
            }
            key += "R " + model_key + " " + ProfileParamsKey(p) + ";";
            if (slab) {
                transmit.back().push_back(
                    [profile](double r) { return profile->Transmittance(r).value; });
                transmit_key.back() += "T " + model_key + " " + ProfileParamsKey(p) + ";";
            }
            min_mfp = std::min(min_mfp, p.MeanFreePath());
            if (l == kTop && material_.single_scattering && info->part != LightPart::kTotal) {
                single.push_back(
                    [p](double r) { return RdSingleScatteringExact(p, r, kSingleRelTol).value; });
                single_key +=
                    "ss-exact " + ProfileKeyNumber(kSingleRelTol) + " " + ProfileParamsKey(p) + ";";
            }
        }
    }
    if (active_.empty()) throw BadInput("material: no SSS layer has a weight");
    single_ = !single.empty();
    const IlluminationMapOptions map_options = MaterialMapOptions(material_, options);
    spacing_mm_ = map_options.spacing;

    double cpu = ProcessCpuSeconds();
    if (maps)
        lit_ = maps->Get(scene, object, map_options, &map_reused_);
    else
        lit_ = BuildLitSurface(scene, object, map_options);
    map_cpu_seconds_ = ProcessCpuSeconds() - cpu;

    // The range: 1e-5 of the smallest mean free path to the object's diagonal.
    const scene::TriangleMesh& mesh = scene.Surfaces().Mesh(object);
    Vec3 lo = mesh.vertices.front(), hi = lo;
    for (const Vec3& v : mesh.vertices) {
        lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)};
        hi = {std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
    }
    const double r_min = 1e-5 * min_mfp;
    const double sample_radius = lit_->map.points.empty()
                                     ? 0.0
                                     : std::sqrt(lit_->map.points.front().area / std::numbers::pi);
    const double r_max = std::max(1.01 * Length(hi - lo), 10.0 * r_min);
    const auto t = Clock::now();
    cpu = ProcessCpuSeconds();
    // The tables' settings close every key.
    auto settings = [&](ProfileEval eval) {
        return std::string(" | ") + ProfileKeyNumber(r_min) + " " + ProfileKeyNumber(r_max) + " " +
               ToString(eval) + " " + ProfileKeyNumber(sample_radius) + " " +
               std::to_string(kNodesPerDecade);
    };
    profiles_ = CachedProfileSet(key + settings(options.eval), [&] {
        return std::make_unique<ProfileSet>(std::move(functions), r_min, r_max, options.eval,
                                            sample_radius, options.threads);
    });
    if (single_)
        single_profiles_ = CachedProfileSet(single_key + settings(ProfileEval::kTable), [&] {
            return std::make_unique<ProfileSet>(std::move(single), r_min, r_max,
                                                ProfileEval::kTable, sample_radius,
                                                options.threads);
        });
    sample_radius_ = sample_radius;
    near_radius_ = kNearFieldRadii * sample_radius;
    near_mass_.resize(profiles_->Size());
    if (near_radius_ > 0.0) profiles_->Mass(near_radius_, near_mass_.data());
    // Transmittance: the same disc-mean kernel and near-field renormalisation, in the lateral
    // distance (a slab's T is peaked at r = 0 when its sources lie near the far face).
    transmit_.resize(transmit.size());
    transmit_mass_.resize(transmit.size());
    for (std::size_t a = 0; a < transmit.size(); ++a) {
        if (transmit[a].empty()) continue;
        transmit_[a] = CachedProfileSet(transmit_key[a] + settings(options.eval), [&] {
            return std::make_unique<ProfileSet>(std::move(transmit[a]), r_min, r_max, options.eval,
                                                sample_radius, options.threads);
        });
        if (near_radius_ > 0.0) transmit_[a]->Mass(near_radius_, transmit_mass_[a].data());
    }
    // Thickness auto: the slab tables over the thickness grid (slab_profile_grid.h).
    grids_.resize(active_.size());
    for (std::size_t a = 0; a < active_.size(); ++a) {
        const SssLayer& layer = material_.layers[active_[a]];
        if (!layer.auto_thickness) continue;
        const ModelInfo* info = FindModel(layer.model);
        SlabProfileGrid::Settings g;
        g.model = layer.model;
        g.model_key = layer.model + (info->content_key.empty() ? "" : "@" + info->content_key);
        for (int c = 0; c < 3; ++c) {
            g.channels[c] = layer.channels[c];
            g.channels[c].eta = material_.eta;
        }
        g.r_min = r_min;
        g.r_max = r_max;
        g.eval = options.eval;
        g.sample_radius = sample_radius;
        g.near_radius = near_radius_;
        g.settings_key = settings(options.eval);
        g.prepare_ends = info->IsBuiltIn();  // cheap to prepare (the oracle runs an MC)
        try {
            grids_[a] = std::make_unique<SlabProfileGrid>(g);
        } catch (const BadInput& e) {
            throw BadInput(std::string("layer '") + LayerName(active_[a]) +
                           "': thickness auto: " + e.what());
        }
    }
    if (single_) {
        single_near_mass_.resize(3);
        if (near_radius_ > 0.0) single_profiles_->Mass(near_radius_, single_near_mass_.data());
    }
    profile_seconds_ = Since(t);
    profile_cpu_seconds_ = ProcessCpuSeconds() - cpu;
}

bool SubsurfaceExitance::AutoThickness() const {
    return std::any_of(grids_.begin(), grids_.end(), [](const auto& g) { return g != nullptr; });
}

std::size_t SubsurfaceExitance::SlabNodesBuilt() const {
    std::size_t n = 0;
    for (const auto& g : grids_)
        if (g) n += g->NodesBuilt();
    return n;
}

bool SubsurfaceExitance::Directional() const {
    return std::any_of(directional_.begin(), directional_.end(),
                       [](const DirectionalLayer& d) { return d.on; });
}

Exitance SubsurfaceExitance::At(const Vec3& x_o, const Vec3& n_o, double epsilon,
                                double thickness) const {
    return Sum(x_o, &n_o, epsilon, thickness);
}

Exitance SubsurfaceExitance::At(const Vec3& x_o, double epsilon, double thickness) const {
    if (Directional())
        throw std::logic_error("SubsurfaceExitance::At: a directional layer needs the exit normal");
    return Sum(x_o, nullptr, epsilon, thickness);
}

Exitance SubsurfaceExitance::Sum(const Vec3& x_o, const Vec3* n_o, double epsilon,
                                 double thickness) const {
    Exitance e;
    const bool directional = n_o && Directional();
    // Thickness auto: the layers that are a slab at this point, and where t falls on their grid
    // (a thicker point, or a layer without auto, takes the paths of before unchanged).
    bool slab_here[kSssLayers] = {};
    ThicknessWeights weights[kSssLayers];
    bool all_slab = true;  // then the semi-infinite tables are not needed at this point
    for (std::size_t a = 0; a < active_.size(); ++a) {
        if (grids_[a] && thickness < grids_[a]->MaxThickness()) {
            slab_here[a] = true;
            weights[a] = grids_[a]->Locate(thickness);
        }
        all_slab = all_slab && slab_here[a];
    }
    const std::size_t k = profiles_->Size();
    // Far and near (within rho) sums kept apart; the near ones are renormalised at the end.
    struct Sums {
        std::array<std::array<double, 3>, kSssLayers> front{}, back{};
        std::array<double, 3> single_front{}, single_back{};
    } near;
    double near_weight[3 * kSssLayers] = {}, single_near_weight[3] = {};
    // A slab layer's back-lit near sums and weights (its transmittance), per active layer.
    double near_transmit[kSssLayers][3] = {}, transmit_weight[kSssLayers][3] = {};
    double rd[3 * kSssLayers] = {};
    double rd_plain[3 * kSssLayers] = {};
    double ss[3];
    std::uint64_t evaluations = 0;
    // The directional layers' values at one cluster side g (see the file comment): the model's
    // exitance at x_o from an entry at g, times K_0(d) / Rd_0(d) of layer a's reduction.
    // A channel without light in the cluster (an unlit face) needs no evaluation.
    auto directional_values = [&](std::size_t a, const ClusterGeometry& g,
                                  const std::array<double, 3>& sum, double* out) {
        const DirectionalLayer& layer = directional_[a];
        for (int c = 0; c < 3; ++c) {
            out[c] = 0.0;
            if (!layer.scatters[c] || sum[c] == 0.0) continue;
            const DirpoleCoeffs& coeffs = layer.coeffs[c];
            const DirpoleValue v =
                DirpoleDiffuse(ToDirpole(g.position), ToDirpole(g.normal),
                               ToDirpole(g.direction[c]), ToDirpole(x_o), ToDirpole(*n_o), coeffs);
            ++e.directional_evaluations;
            if (v.clamped) ++e.directional_clamped;
            const double kernel = rd[3 * a + c], plain = rd_plain[3 * a + c];
            const double correction = plain > 0.0 && std::isfinite(plain) ? kernel / plain : 1.0;
            out[c] = correction * std::numbers::pi * coeffs.exit_norm * v.value;
        }
    };
    // Adds one side's sums at distance d to that side's exitance (g: the side's geometry).
    auto add = [&](double d, const std::array<double, 3>& sum, bool front, double area,
                   bool count_area, const ClusterGeometry& g) {
        ++evaluations;
        double w = 0.0;
        if (d < near_radius_) {
            const double u = 1.0 - (d / near_radius_) * (d / near_radius_);
            w = u * u;
        }
        if (!all_slab) profiles_->Kernel(d, rd);
        // The kernel's disc-mean correction needs the plain profile where they differ.
        if (directional) {
            if (d < kKernelOuter * sample_radius_)
                profiles_->Evaluate(d, rd_plain);
            else
                std::copy(rd, rd + k, rd_plain);
        }
        for (std::size_t a = 0; a < active_.size(); ++a)
            if (slab_here[a] && front) grids_[a]->Reflectance(weights[a], d, &rd[3 * a]);
        for (std::size_t a = 0; a < active_.size(); ++a) {
            const int l = active_[a];
            if (!front && (transmit_[a] || slab_here[a])) {
                // A slab layer's back-lit light: T at the lateral distance through the slab,
                // r = sqrt(d^2 - t^2) (the far face t below x_o; 0 nearer than t), with the
                // window on r. Its area counts for the transmittance whenever the cluster has
                // back points (a cluster holding both sides, only in a slab thinner than a
                // leaf, counts all of its area).
                const double t = slab_here[a] ? thickness : thickness_[a];
                const double r = std::sqrt(std::max(0.0, (d - t) * (d + t)));
                double wt = 0.0;
                if (r < near_radius_) {
                    const double u = 1.0 - (r / near_radius_) * (r / near_radius_);
                    wt = u * u;
                }
                double tr[3];
                if (slab_here[a])
                    grids_[a]->Transmittance(weights[a], r, tr);
                else
                    transmit_[a]->Kernel(r, tr);
                for (int c = 0; c < 3; ++c) {
                    e.back[l][c] += (1.0 - wt) * tr[c] * sum[c];
                    near_transmit[a][c] += wt * tr[c] * sum[c];
                    if (wt > 0.0) transmit_weight[a][c] += wt * tr[c] * area;
                }
                continue;
            }
            auto& far = front ? e.front[l] : e.back[l];
            auto& close = front ? near.front[l] : near.back[l];
            const double* value = &rd[3 * a];
            double directed[3];
            if (directional && directional_[a].on) {
                directional_values(a, g, sum, directed);
                value = directed;
            }
            for (int c = 0; c < 3; ++c) {
                far[c] += (1.0 - w) * value[c] * sum[c];
                close[c] += w * value[c] * sum[c];
            }
            // The near weight of this layer's reflectance counts the area of its R points.
            if (w > 0.0 && count_area)
                for (int c = 0; c < 3; ++c) near_weight[3 * a + c] += w * rd[3 * a + c] * area;
        }
        if (single_) {
            single_profiles_->Kernel(d, ss);
            auto& far = front ? e.single_front : e.single_back;
            auto& close = front ? near.single_front : near.single_back;
            for (int c = 0; c < 3; ++c) {
                far[c] += (1.0 - w) * ss[c] * sum[c];
                close[c] += w * ss[c] * sum[c];
            }
            if (w > 0.0 && count_area)
                for (int c = 0; c < 3; ++c) single_near_weight[c] += w * ss[c] * area;
        }
    };
    e.nodes_visited = lit_->tree.Traverse(x_o, epsilon, [&](const ClusterSum& s) {
        // The area counts once per cluster (both sides share it): with the front side, or the
        // back side when there is no front.
        if (s.has_front) add(s.front_distance, s.front, true, s.area, true, *s.front_geometry);
        if (s.has_back) add(s.back_distance, s.back, false, s.area, !s.has_front, *s.back_geometry);
    });
    e.profile_evaluations = evaluations * (k + (single_ ? 3 : 0));
    for (std::size_t a = 0; a < active_.size(); ++a) {
        const int l = active_[a];
        double slab_mass[3] = {};
        if (slab_here[a]) grids_[a]->ReflectanceMass(weights[a], slab_mass);
        for (int c = 0; c < 3; ++c) {
            const std::size_t j = 3 * a + c;
            const double mass = slab_here[a] ? slab_mass[c] : near_mass_[j];
            const double f = near_weight[j] > 0.0 ? mass / near_weight[j] : 1.0;
            e.front[l][c] += f * near.front[l][c];
            e.back[l][c] += f * near.back[l][c];
        }
    }
    for (std::size_t a = 0; a < active_.size(); ++a)
        if (transmit_[a] || slab_here[a]) {
            double slab_mass[3] = {};
            if (slab_here[a]) grids_[a]->TransmittanceMass(weights[a], slab_mass);
            for (int c = 0; c < 3; ++c) {
                const double w = transmit_weight[a][c];
                const double mass = slab_here[a] ? slab_mass[c] : transmit_mass_[a][c];
                e.back[active_[a]][c] += (w > 0.0 ? mass / w : 1.0) * near_transmit[a][c];
            }
        }
    if (single_)
        for (int c = 0; c < 3; ++c) {
            const double f =
                single_near_weight[c] > 0.0 ? single_near_mass_[c] / single_near_weight[c] : 1.0;
            e.single_front[c] += f * near.single_front[c];
            e.single_back[c] += f * near.single_back[c];
        }
    return e;
}

}  // namespace sssval::render
