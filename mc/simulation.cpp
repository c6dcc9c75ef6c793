#include "mc/simulation.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "core/format.h"
#include "mc/layer_geometry.h"
#include "mc/simulate_geometry.h"

namespace sssval::mc {

const char* ToString(Estimator estimator) {
    return estimator == Estimator::kWeighted ? "weighted" : "analog";
}

const char* ToString(BoundaryMode mode) {
    return mode == BoundaryMode::kSplit ? "split" : "random";
}

std::optional<Estimator> ParseEstimator(std::string_view name) {
    if (name == "weighted") return Estimator::kWeighted;
    if (name == "analog") return Estimator::kAnalog;
    return std::nullopt;
}

std::optional<BoundaryMode> ParseBoundaryMode(std::string_view name) {
    if (name == "split") return BoundaryMode::kSplit;
    if (name == "random") return BoundaryMode::kRandom;
    return std::nullopt;
}

namespace {

// Prefixes the field path of a nested Validate() message with `prefix`.
template <class F>
void Nested(const char* prefix, F&& validate) {
    try {
        validate();
    } catch (const BadInput& e) {
        throw BadInput(std::string(prefix) + e.what());
    }
}

}  // namespace

void SimulationConfig::Validate() const {
    Nested("stack.", [&] { stack.Validate(); });
    ValidateTransport();
}

void SimulationConfig::ValidateTransport() const {
    source.Validate();
    tallies.Validate();
    if (!std::isfinite(roulette.survival) || roulette.survival <= 0 || roulette.survival > 1)
        RejectValue("roulette.survival", roulette.survival, "must be in (0, 1]");
    // threshold <= survival keeps every boosted weight w / survival below 1 (tally.h bound).
    if (!std::isfinite(roulette.threshold) || roulette.threshold < 0 ||
        roulette.threshold > roulette.survival)
        RejectValue("roulette.threshold", roulette.threshold, "must be in [0, roulette.survival]");
    if (max_steps == 0) throw BadInput("max_steps = 0: must be >= 1");
}

void ValidatePhotonCount(std::uint64_t count) {
    if (count == 0 || count >= kMaxPhotons)
        throw BadInput("photons = " + std::to_string(count) + ": must be in [1, 2^63)");
}

void ValidatePhotonRange(std::uint64_t first_photon, std::uint64_t count, int threads) {
    ValidatePhotonCount(count);
    if (first_photon >= kMaxPhotons || count > kMaxPhotons - first_photon)
        throw BadInput("first photon " + std::to_string(first_photon) + " + photons " +
                       std::to_string(count) + ": must be < 2^63");
    if (threads < 0) throw BadInput("threads = " + std::to_string(threads) + ": must be >= 0");
}

Tally Simulate(const SimulationConfig& config, std::uint64_t first_photon, std::uint64_t count,
               int threads, const std::function<bool(std::uint64_t done)>& keep_going) {
    config.Validate();
    const LayerGeometry geometry(config.stack);
    return SimulateGeometry(geometry, config, first_photon, count, threads, keep_going);
}

}  // namespace sssval::mc
