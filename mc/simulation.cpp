#include "mc/simulation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/format.h"
#include "mc/layer_geometry.h"
#include "mc/photon_record.h"
#include "mc/transport.h"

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
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string(prefix) + e.what());
    }
}

}  // namespace

void SimulationConfig::Validate() const {
    Nested("stack.", [&] { stack.Validate(); });
    source.Validate();
    tallies.Validate();
    if (!std::isfinite(roulette.survival) || roulette.survival <= 0 || roulette.survival > 1)
        RejectValue("roulette.survival", roulette.survival, "must be in (0, 1]");
    // threshold <= survival keeps every boosted weight w / survival below 1 (tally.h bound).
    if (!std::isfinite(roulette.threshold) || roulette.threshold < 0 ||
        roulette.threshold > roulette.survival)
        RejectValue("roulette.threshold", roulette.threshold, "must be in [0, roulette.survival]");
    if (max_steps == 0) throw std::invalid_argument("max_steps = 0: must be >= 1");
}

void ValidatePhotonCount(std::uint64_t count) {
    if (count == 0 || count >= kMaxPhotons)
        throw std::invalid_argument("photons = " + std::to_string(count) +
                                    ": must be in [1, 2^63)");
}

namespace {

using ChunkRunner = void (*)(const LayerGeometry&, const PreparedSource&, std::uint64_t seed,
                             const TransportControls&, std::uint64_t, std::uint64_t, PhotonRecord&,
                             Tally&);

template <bool kWeighted, bool kSplit>
void RunPhotons(const LayerGeometry& geometry, const PreparedSource& source, std::uint64_t seed,
                const TransportControls& controls, std::uint64_t begin, std::uint64_t end,
                PhotonRecord& record, Tally& tally) {
    for (std::uint64_t photon = begin; photon < end; ++photon) {
        PhotonRng source_rng(seed, photon, kSourceStreamBlock);  // draws only for beams
        const Entry entry = SampleSourceEntry(source, source_rng);
        EventRng rng(seed, photon);
        const std::uint64_t collisions =
            TracePhoton<kWeighted, kSplit>(geometry, controls, entry, rng, record);
        record.Finish(tally, collisions);
    }
}

ChunkRunner SelectRunner(Estimator estimator, BoundaryMode boundary) {
    const bool weighted = estimator == Estimator::kWeighted;
    const bool split = boundary == BoundaryMode::kSplit;
    if (weighted) return split ? RunPhotons<true, true> : RunPhotons<true, false>;
    return split ? RunPhotons<false, true> : RunPhotons<false, false>;
}

}  // namespace

Tally Simulate(const SimulationConfig& config, std::uint64_t first_photon, std::uint64_t count,
               int threads, const std::function<bool(std::uint64_t done)>& keep_going) {
    config.Validate();
    ValidatePhotonCount(count);
    if (first_photon >= kMaxPhotons || count > kMaxPhotons - first_photon)
        throw std::invalid_argument("first photon " + std::to_string(first_photon) + " + photons " +
                                    std::to_string(count) + ": must be < 2^63");
    if (threads < 0)
        throw std::invalid_argument("threads = " + std::to_string(threads) + ": must be >= 0");

    const LayerGeometry geometry(config.stack);
    const PreparedSource source(config.source);
    const TallyLayout layout = LayoutFor(config.tallies, geometry.Regions());
    const TransportControls controls{config.roulette.threshold, config.roulette.survival,
                                     config.max_steps};
    const ChunkRunner run = SelectRunner(config.estimator, config.boundary);

    const std::uint64_t chunks = (count + kChunkPhotons - 1) / kChunkPhotons;
    unsigned workers = threads > 0 ? static_cast<unsigned>(threads)
                                   : std::max(1u, std::thread::hardware_concurrency());
    workers = static_cast<unsigned>(std::min<std::uint64_t>(workers, chunks));

    // Chunks are handed out in increasing order and every chunk handed out is finished, so
    // after a stop the finished chunks are exactly [0, next_chunk): a contiguous prefix.
    std::atomic<std::uint64_t> next_chunk{0};
    std::atomic<std::uint64_t> done{0};
    std::atomic<bool> stop{false};
    std::vector<Tally> tallies(workers, Tally(layout));
    std::vector<std::exception_ptr> errors(workers);

    using Clock = std::chrono::steady_clock;
    auto last_report = Clock::now();
    auto work = [&](unsigned id, bool reports) {
        try {
            PhotonRecord record(layout, config.tallies);
            while (!stop.load(std::memory_order_relaxed)) {
                const std::uint64_t chunk = next_chunk.fetch_add(1);
                if (chunk >= chunks) break;
                const std::uint64_t begin = first_photon + chunk * kChunkPhotons;
                const std::uint64_t end = std::min(begin + kChunkPhotons, first_photon + count);
                run(geometry, source, config.seed, controls, begin, end, record, tallies[id]);
                done.fetch_add(end - begin);
                if (reports && keep_going &&
                    Clock::now() - last_report > std::chrono::milliseconds(100)) {
                    last_report = Clock::now();
                    if (!keep_going(done.load())) stop.store(true);
                }
            }
        } catch (...) {
            errors[id] = std::current_exception();
            stop.store(true);
        }
    };

    // The calling thread is worker 0 and the only one that calls keep_going.
    std::vector<std::thread> pool;
    for (unsigned id = 1; id < workers; ++id) pool.emplace_back(work, id, false);
    work(0, true);
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);

    Tally total(layout);
    for (const Tally& t : tallies) total.Merge(t);  // exact: order does not matter
    if (keep_going) keep_going(total.photons());
    return total;
}

}  // namespace sssval::mc
