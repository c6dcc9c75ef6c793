#include "mc/run/config.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/errors.h"

namespace sssval {
namespace {

using nlohmann::json;

// Bounds on counts that would only exhaust memory; they are not physics limits.
constexpr std::uint64_t kMaxBins = 10'000'000;

std::string Show(double x) {
    return json(x).dump();
}

class Reader {
  public:
    Reader(const JsonDocument& doc, const JsonPointer& at) : doc_(doc), at_(at) {}

    void Read(McConfig& config) {
        doc_.CheckObject(
            at_, {"layers", "n_above", "n_below", "source", "tallies", "estimator", "boundary",
                  "roulette", "max_steps", "photons", "seed", "stop", "geometry"});
        mc::SimulationConfig& sim = config.simulation;
        if (Has("layers")) ReadLayers(sim.stack);
        if (Has("n_above")) sim.stack.n_above = Index(Key("n_above"));
        if (Has("n_below")) sim.stack.n_below = Index(Key("n_below"));
        if (Has("source")) ReadSource(sim.source);
        if (Has("geometry")) {
            // An object whose keys the mesh reader (scene/mesh_run.h) checks.
            const nlohmann::json& geometry = doc_.At(Key("geometry"));
            if (!geometry.is_object()) doc_.Fail(Key("geometry"), "must be an object");
            config.geometry = nlohmann::ordered_json::parse(geometry.dump());
        }
        if (Has("tallies")) ReadTallies(sim.tallies);
        if (Has("estimator")) {
            const std::string name = doc_.String(Key("estimator"));
            const auto value = mc::ParseEstimator(name);
            if (!value) doc_.Fail(Key("estimator"), "\"" + name + "\": use weighted or analog");
            sim.estimator = *value;
        }
        if (Has("boundary")) {
            const std::string name = doc_.String(Key("boundary"));
            const auto value = mc::ParseBoundaryMode(name);
            if (!value) doc_.Fail(Key("boundary"), "\"" + name + "\": use split or random");
            sim.boundary = *value;
        }
        if (Has("roulette")) ReadRoulette(sim.roulette);
        if (Has("max_steps")) {
            sim.max_steps = doc_.Unsigned(Key("max_steps"));
            if (sim.max_steps == 0) doc_.Fail(Key("max_steps"), "must be >= 1");
        }
        if (Has("photons")) {
            const std::uint64_t photons = doc_.Unsigned(Key("photons"));
            if (photons == 0 || photons >= mc::kMaxPhotons)
                doc_.Fail(Key("photons"), "must be in [1, 2^63), got " + std::to_string(photons));
            config.photons = photons;
        }
        if (Has("seed")) sim.seed = doc_.Unsigned(Key("seed"));
        if (Has("stop")) ReadStop(config.stop);
    }

  private:
    JsonPointer Key(const std::string& key) const { return at_ / key; }
    bool Has(const std::string& key) const { return doc_.Has(Key(key)); }

    double Index(const JsonPointer& p) const {
        const double n = doc_.Number(p);
        if (!(n > 0)) doc_.Fail(p, "refractive index must be > 0, got " + Show(n));
        if (n < kMinIndex || n > kMaxIndex)
            doc_.Fail(p, "refractive index must lie in [1e-3, 1e3] (the documented range), got " +
                             Show(n));
        return n;
    }
    double NonNegative(const JsonPointer& p) const {
        const double x = doc_.Number(p);
        if (x < 0) doc_.Fail(p, "must be >= 0, got " + Show(x));
        return x;
    }
    double Positive(const JsonPointer& p) const {
        const double x = doc_.Number(p);
        if (!(x > 0)) doc_.Fail(p, "must be > 0, got " + Show(x));
        return x;
    }
    int Count(const JsonPointer& p, std::uint64_t min) const {
        const std::uint64_t n = doc_.Unsigned(p);
        if (n < min || n > kMaxBins)
            doc_.Fail(p, "must be in [" + std::to_string(min) + ", " + std::to_string(kMaxBins) +
                             "], got " + std::to_string(n));
        return static_cast<int>(n);
    }

    void ReadLayers(mc::LayerStack& stack) const {
        const JsonPointer p = Key("layers");
        const std::size_t count = doc_.ArraySize(p);  // fails on zero layers
        if (count > mc::kMaxLayers)
            doc_.Fail(p, std::to_string(count) + " layers exceed the layer-count limit of " +
                             std::to_string(mc::kMaxLayers));
        stack.layers.assign(count, mc::Layer{});
        for (std::size_t i = 0; i < count; ++i) {
            const JsonPointer lp = p / i;
            doc_.CheckObject(lp, {"mua", "mus", "g", "n", "thickness"});
            mc::Layer& layer = stack.layers[i];
            layer.sigma_a = NonNegative(lp / "mua");
            layer.sigma_s = NonNegative(lp / "mus");
            if (layer.SigmaT() > kMaxCoefficient)  // the documented range, core/medium.h
                doc_.Fail(lp, "mua + mus = " + Show(layer.SigmaT()) +
                                  " mm^-1 exceeds the documented range (<= 1e6 mm^-1, a mean "
                                  "free path of 1 nm)");
            if (doc_.Has(lp / "g")) {
                layer.g = doc_.Number(lp / "g");
                // No silent clamping: |g| = 1 is a delta function, not a phase function here.
                if (!(std::abs(layer.g) < 1))
                    doc_.Fail(lp / "g", "must satisfy |g| < 1, got " + Show(layer.g));
            }
            if (doc_.Has(lp / "n")) layer.n = Index(lp / "n");
            const bool last = i + 1 == count;
            if (!last || doc_.Has(lp / "thickness")) {
                layer.thickness = doc_.NumberOrInfinity(lp / "thickness");
                if (!(layer.thickness > 0))
                    doc_.Fail(lp / "thickness", "must be > 0 mm, got " + Show(layer.thickness));
                if (!last && std::isinf(layer.thickness))
                    doc_.Fail(lp / "thickness", "only the last layer may be semi-infinite");
            }
            if (last && std::isinf(layer.thickness) && !(layer.SigmaT() > 0))
                doc_.Fail(lp, "mua + mus = 0: a semi-infinite layer must interact");
        }
    }

    void ReadSource(mc::Source& source) const {
        const JsonPointer p = Key("source");
        doc_.CheckObject(p, {"type", "radius", "incidence_angle_deg"});
        if (doc_.Has(p / "type")) {
            const std::string name = doc_.String(p / "type");
            const auto kind = mc::ParseSourceKind(name);
            if (!kind) doc_.Fail(p / "type", "\"" + name + "\": use pencil, gaussian or flat");
            source.kind = *kind;
        }
        if (doc_.Has(p / "radius")) source.radius = NonNegative(p / "radius");
        if (doc_.Has(p / "incidence_angle_deg")) {
            const double deg = doc_.Number(p / "incidence_angle_deg");
            if (!(deg >= 0 && deg < 90))
                doc_.Fail(p / "incidence_angle_deg",
                          "must be in [0, 90) degrees, got " + Show(deg));
            source.polar_angle = RadiansOf(deg);
        }
    }

    void ReadTallies(mc::TallyOptions& tallies) const {
        const JsonPointer p = Key("tallies");
        doc_.CheckObject(
            p, {"r_max", "bins", "log_bins", "r_min", "angle_bins", "xy_bins", "xy_half_width",
                "xy_multiple", "path_bins", "path_max", "z_bins", "dz", "alpha_bins"});
        mc::RadialBins& radial = tallies.radial;
        if (doc_.Has(p / "r_max")) radial.r_max = Positive(p / "r_max");
        if (doc_.Has(p / "bins")) radial.bins = Count(p / "bins", 1);
        if (doc_.Has(p / "log_bins")) radial.log_spacing = doc_.Bool(p / "log_bins");
        if (doc_.Has(p / "r_min")) {
            radial.r_min = NonNegative(p / "r_min");
            // Checks across keys are made here only when the file gives both; otherwise the
            // merged configuration is checked by ValidateMcConfig (flags override the file).
            if (doc_.Has(p / "r_max") && radial.r_min >= radial.r_max)
                doc_.Fail(p / "r_min", "must be < r_max = " + Show(radial.r_max));
        }
        if (doc_.Has(p / "bins") && radial.log_spacing && radial.bins < 2)
            doc_.Fail(p / "bins", "logarithmic bins need bins >= 2");
        if (doc_.Has(p / "angle_bins")) tallies.angle_bins = Count(p / "angle_bins", 0);
        if (doc_.Has(p / "xy_bins")) tallies.xy_bins = Count(p / "xy_bins", 0);
        if (doc_.Has(p / "xy_half_width")) tallies.xy_half_width = NonNegative(p / "xy_half_width");
        if (doc_.Has(p / "xy_multiple")) tallies.xy_multiple = doc_.Bool(p / "xy_multiple");
        if (doc_.Has(p / "path_bins")) tallies.path_bins = Count(p / "path_bins", 0);
        if (doc_.Has(p / "path_max")) tallies.path_max = NonNegative(p / "path_max");
        if (doc_.Has(p / "z_bins")) tallies.z_bins = Count(p / "z_bins", 0);
        if (doc_.Has(p / "dz")) tallies.dz = NonNegative(p / "dz");
        if (doc_.Has(p / "alpha_bins")) tallies.alpha_bins = Count(p / "alpha_bins", 0);
        if (tallies.z_bins > 0 && !(tallies.dz > 0)) doc_.Fail(p / "z_bins", "needs dz > 0 mm");
        if (tallies.xy_bins > 0 && !(tallies.xy_half_width > 0))
            doc_.Fail(p / "xy_bins", "needs xy_half_width > 0 mm");
        if (tallies.xy_multiple && tallies.xy_bins == 0)
            doc_.Fail(p / "xy_multiple", "needs xy_bins > 0 (a map to split)");
        if (tallies.path_bins > 0 && !(tallies.path_max > 0))
            doc_.Fail(p / "path_bins", "needs path_max > 0 mm");
    }

    void ReadRoulette(mc::Roulette& roulette) const {
        const JsonPointer p = Key("roulette");
        doc_.CheckObject(p, {"threshold", "survival"});
        if (doc_.Has(p / "survival")) {
            roulette.survival = doc_.Number(p / "survival");
            if (!(roulette.survival > 0 && roulette.survival <= 1))
                doc_.Fail(p / "survival", "must be in (0, 1], got " + Show(roulette.survival));
        }
        if (doc_.Has(p / "threshold")) {
            roulette.threshold = NonNegative(p / "threshold");
            if (doc_.Has(p / "survival") && roulette.threshold > roulette.survival)
                doc_.Fail(p / "threshold", "must be <= roulette.survival");
        }
    }

    void ReadStop(McStopRule& stop) const {
        const JsonPointer p = Key("stop");
        doc_.CheckObject(p, {"target_rel_error", "r_range", "time_limit_seconds"});
        if (doc_.Has(p / "target_rel_error"))
            stop.target_rel_error = Positive(p / "target_rel_error");
        if (doc_.Has(p / "r_range")) {
            const JsonPointer rp = p / "r_range";
            if (doc_.ArraySize(rp) != 2) doc_.Fail(rp, "must be [r_lo, r_hi] in mm");
            stop.r_range_lo = NonNegative(rp / 0);
            stop.r_range_hi = doc_.NumberOrInfinity(rp / 1);
            if (!(stop.r_range_hi > stop.r_range_lo)) doc_.Fail(rp, "must have r_lo < r_hi");
        }
        if (doc_.Has(p / "time_limit_seconds"))
            stop.time_limit_seconds = Positive(p / "time_limit_seconds");
    }

    const JsonDocument& doc_;
    JsonPointer at_;
};

nlohmann::ordered_json Exact(double x) {
    if (std::isinf(x)) return "inf";  // JSON has no infinity; NumberOrInfinity reads it back
    return x;
}

}  // namespace

std::uint64_t McConfig::ResolvedPhotons() const {
    if (photons) return *photons;
    return stop.target_rel_error ? mc::kMaxPhotons - 1 : kDefaultMcPhotons;
}

void ReadMcConfig(const JsonDocument& doc, const JsonPointer& at, McConfig& config) {
    Reader(doc, at).Read(config);
}

nlohmann::ordered_json McConfigToJson(const McConfig& config) {
    using json = nlohmann::ordered_json;
    const mc::SimulationConfig& sim = config.simulation;
    json layers = json::array();
    layers.get_ref<json::array_t&>().reserve(sim.stack.layers.size());
    for (const mc::Layer& layer : sim.stack.layers) {
        // Member by member: an initializer list copies every value once more, which made
        // 10^5 layers slow (issue 14, point 2).
        json& out = layers.emplace_back(json::object());
        out["mua"] = layer.sigma_a;
        out["mus"] = layer.sigma_s;
        out["g"] = layer.g;
        out["n"] = layer.n;
        out["thickness"] = Exact(layer.thickness);
    }
    const mc::RadialBins& radial = sim.tallies.radial;
    json out = {
        {"layers", layers},
        {"n_above", sim.stack.n_above},
        {"n_below", sim.stack.n_below},
        {"source",
         {{"type", mc::ToString(sim.source.kind)},
          {"radius", sim.source.radius},
          {"incidence_angle_deg", DegreesOf(sim.source.polar_angle)}}},
        {"tallies",
         {{"r_max", radial.r_max},
          {"bins", radial.bins},
          {"log_bins", radial.log_spacing},
          {"r_min", radial.r_min},
          {"angle_bins", sim.tallies.angle_bins},
          {"xy_bins", sim.tallies.xy_bins},
          {"xy_half_width", sim.tallies.xy_half_width},
          {"path_bins", sim.tallies.path_bins},
          {"path_max", sim.tallies.path_max}}},
        {"estimator", mc::ToString(sim.estimator)},
        {"boundary", mc::ToString(sim.boundary)},
        {"roulette", {{"threshold", sim.roulette.threshold}, {"survival", sim.roulette.survival}}},
        {"max_steps", sim.max_steps},
        {"photons", config.ResolvedPhotons()},
        {"seed", sim.seed},
    };
    // The absorption-by-depth and exit-angle tallies appear only when on: the echo (and so
    // the cache key) of a run without them is the text it was before they existed.
    json& tallies = out["tallies"];
    if (sim.tallies.z_bins > 0) {
        tallies["z_bins"] = sim.tallies.z_bins;
        tallies["dz"] = sim.tallies.dz;
    }
    if (sim.tallies.alpha_bins > 0) tallies["alpha_bins"] = sim.tallies.alpha_bins;
    if (sim.tallies.xy_multiple) tallies["xy_multiple"] = true;
    json stop = json::object();
    if (config.stop.target_rel_error) {
        stop["target_rel_error"] = *config.stop.target_rel_error;
        stop["r_range"] = {config.stop.r_range_lo, Exact(config.stop.r_range_hi)};
    }
    if (config.stop.time_limit_seconds)
        stop["time_limit_seconds"] = *config.stop.time_limit_seconds;
    out["stop"] = stop;
    if (!config.geometry.is_null()) out["geometry"] = config.geometry;
    return out;
}

void SetSingleMedium(const OpticalParams& medium, mc::SimulationConfig& simulation) {
    simulation.stack = mc::FromOpticalParams(medium);
}

std::optional<OpticalParams> SingleMediumOf(const mc::LayerStack& stack) {
    if (stack.layers.size() != 1) return std::nullopt;
    const mc::Layer& layer = stack.layers[0];
    return ModelParams(
        layer, stack.n_above, layer.thickness,
        std::isinf(layer.thickness) ? std::nullopt : std::optional<double>(stack.n_below));
}

void ValidateMcConfig(const McConfig& config) {
    config.simulation.Validate();
    if (!config.geometry.is_null() && config.simulation.stack.layers.size() != 1)
        throw BadInput("geometry: a mesh holds one medium: give exactly one layer");
    // A photon in a semi-infinite layer that neither scatters nor absorbs never ends.
    const mc::LayerStack& stack = config.simulation.stack;
    if (stack.IsSemiInfinite() && !(stack.layers.back().SigmaT() > 0)) {
        const std::string layer = "stack.layers[" + std::to_string(stack.layers.size() - 1) + "]";
        throw BadInput(layer + ".mua + " + layer + ".mus = 0: a semi-infinite layer must interact");
    }
    mc::ValidatePhotonCount(config.ResolvedPhotons());
    const McStopRule& stop = config.stop;
    if (stop.target_rel_error &&
        !(*stop.target_rel_error > 0 && std::isfinite(*stop.target_rel_error)))
        throw BadInput("stop.target_rel_error = " + Show(*stop.target_rel_error) +
                       ": must be finite and > 0");
    if (!(stop.r_range_lo >= 0 && stop.r_range_hi > stop.r_range_lo))
        throw BadInput("stop.r_range = [" + Show(stop.r_range_lo) + ", " + Show(stop.r_range_hi) +
                       "]: must satisfy 0 <= r_lo < r_hi");
    if (stop.time_limit_seconds &&
        !(*stop.time_limit_seconds > 0 && std::isfinite(*stop.time_limit_seconds)))
        throw BadInput("stop.time_limit_seconds = " + Show(*stop.time_limit_seconds) +
                       ": must be finite and > 0");
}

// Unit conversion only. The search makes the echoed degrees read back to the
// same radians: multiplication by pi/180 is not exactly invertible in floating point.
double RadiansOf(double degrees) {
    return degrees * (std::numbers::pi / 180.0);
}

double DegreesOf(double radians) {
    const double guess = radians * (180.0 / std::numbers::pi);
    double best = guess;
    double below = guess, above = guess;
    for (int step = 0; step < 64; ++step) {
        if (RadiansOf(above) == radians) return above;
        if (RadiansOf(below) == radians) return below;
        above = std::nextafter(above, kInfinity);
        below = std::nextafter(below, -kInfinity);
    }
    return best;  // no exact preimage (not produced by RadiansOf): the nearest value
}

}  // namespace sssval
