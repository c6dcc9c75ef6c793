// Slab profile tables over a thickness grid; see slab_profile_grid.h.
#include "render/slab_profile_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/errors.h"
#include "diffusion/profile.h"
#include "render/profile_table_cache.h"

namespace sssval::render {

SlabProfileGrid::SlabProfileGrid(const Settings& s) : settings_(s) {
    double shortest = kInfinity, longest = 0.0;
    for (const OpticalParams& p : s.channels) {
        shortest = std::min(shortest, p.MeanFreePath());
        longest = std::max(longest, p.MeanFreePath());
    }
    if (!(shortest > 0.0 && std::isfinite(longest)))
        throw BadInput("thickness auto: the medium has no finite mean free path");
    const double lo = kAutoThicknessMinMfp * shortest, hi = kAutoThicknessMfp * longest;
    const int nodes =
        static_cast<int>(std::ceil(std::log10(hi / lo) * kThicknessNodesPerDecade)) + 1;
    log_lo_ = std::log(lo);
    log_step_ = (std::log(hi) - log_lo_) / (nodes - 1);
    for (int k = 0; k < nodes; ++k)
        thickness_.push_back(k == nodes - 1 ? hi : std::exp(log_lo_ + k * log_step_));
    for (const double t : thickness_) {
        auto node = std::make_unique<Node>();
        node->r_key = "slab R";
        node->t_key = "slab T";
        for (const OpticalParams& channel : s.channels) {
            OpticalParams p = channel;
            p.thickness = t;
            p.eta_below.reset();
            node->params.push_back(p);
            node->r_key += " " + s.model_key + " " + ProfileParamsKey(p) + ";";
            node->t_key += " " + s.model_key + " " + ProfileParamsKey(p) + ";";
        }
        nodes_.push_back(std::move(node));
    }
    // The thinnest and thickest slabs up front: a medium the model rejects fails here, before
    // the render (the model's domain is a range of thicknesses, so the ends are its edges).
    for (const double t : {thickness_.front(), thickness_.back()})
        for (const OpticalParams& channel : s.channels) {
            OpticalParams p = channel;
            p.thickness = t;
            p.eta_below.reset();
            if (s.prepare_ends) (void)MakeProfile(s.model, p);
        }
}

const SlabProfileGrid::Node& SlabProfileGrid::Built(std::size_t k) const {
    Node& node = *nodes_[k];
    // Built on one thread each (ProfileSet's default): a node is first needed from inside the
    // renderer's parallel shading loop.
    std::call_once(node.built, [&] {
        const Settings& s = settings_;
        for (const OpticalParams& p : node.params) node.profiles.push_back(MakeProfile(s.model, p));
        node.reflect = CachedProfileSet(node.r_key + s.settings_key, [&] {
            std::vector<ProfileSet::Function> f;
            for (const auto& profile : node.profiles)
                f.push_back([profile](double r) { return profile->Reflectance(r).value; });
            return std::make_unique<ProfileSet>(std::move(f), s.r_min, s.r_max, s.eval,
                                                s.sample_radius);
        });
        node.transmit = CachedProfileSet(node.t_key + s.settings_key, [&] {
            std::vector<ProfileSet::Function> f;
            for (const auto& profile : node.profiles)
                f.push_back([profile](double r) { return profile->Transmittance(r).value; });
            return std::make_unique<ProfileSet>(std::move(f), s.r_min, s.r_max, s.eval,
                                                s.sample_radius);
        });
        if (s.near_radius > 0.0) {
            node.reflect->Mass(s.near_radius, node.reflect_mass.data());
            node.transmit->Mass(s.near_radius, node.transmit_mass.data());
        }
        built_.fetch_add(1);
    });
    return node;
}

std::size_t SlabProfileGrid::NodesBuilt() const {
    return built_.load();
}

ThicknessWeights SlabProfileGrid::Locate(double t) const {
    if (!(t > thickness_.front())) return {0, 0.0, 0.0};
    if (!(t < thickness_.back())) return {thickness_.size() - 2, 1.0, 1.0};
    const double x = (std::log(t) - log_lo_) / log_step_;
    const std::size_t k =
        std::min(static_cast<std::size_t>(std::max(0.0, std::floor(x))), thickness_.size() - 2);
    const double lo = thickness_[k], hi = thickness_[k + 1];
    return {k, std::clamp(x - static_cast<double>(k), 0.0, 1.0),
            std::clamp((t - lo) / (hi - lo), 0.0, 1.0)};
}

namespace {

double Linear(double a, double b, double u) {
    return (1.0 - u) * a + u * b;
}

// Geometric where both are > 0, else linear (see the header).
double Geometric(double a, double b, double v) {
    if (v == 0.0) return a;
    if (v == 1.0) return b;
    if (a > 0.0 && b > 0.0) return std::exp((1.0 - v) * std::log(a) + v * std::log(b));
    return Linear(a, b, v);
}

}  // namespace

void SlabProfileGrid::Reflectance(const ThicknessWeights& w, double d, double* out) const {
    double a[3], b[3];
    Built(w.k).reflect->Kernel(d, a);
    if (w.u == 0.0) {
        for (int c = 0; c < 3; ++c) out[c] = a[c];
        return;
    }
    Built(w.k + 1).reflect->Kernel(d, b);
    for (int c = 0; c < 3; ++c) out[c] = Linear(a[c], b[c], w.u);
}

void SlabProfileGrid::Transmittance(const ThicknessWeights& w, double r, double* out) const {
    double a[3], b[3];
    Built(w.k).transmit->Kernel(r, a);
    if (w.v == 0.0) {
        for (int c = 0; c < 3; ++c) out[c] = a[c];
        return;
    }
    Built(w.k + 1).transmit->Kernel(r, b);
    for (int c = 0; c < 3; ++c) out[c] = Geometric(a[c], b[c], w.v);
}

void SlabProfileGrid::ReflectanceMass(const ThicknessWeights& w, double* out) const {
    const Node& a = Built(w.k);
    const Node& b = w.u == 0.0 ? a : Built(w.k + 1);
    for (int c = 0; c < 3; ++c) out[c] = Linear(a.reflect_mass[c], b.reflect_mass[c], w.u);
}

void SlabProfileGrid::TransmittanceMass(const ThicknessWeights& w, double* out) const {
    const Node& a = Built(w.k);
    const Node& b = w.v == 0.0 ? a : Built(w.k + 1);
    for (int c = 0; c < 3; ++c) out[c] = Geometric(a.transmit_mass[c], b.transmit_mass[c], w.v);
}

}  // namespace sssval::render
