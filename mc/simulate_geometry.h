#pragma once
// The deterministic parallel driver over any Geometry: photons [first, first + count) of a
// configuration traced through `geometry` instead of the configuration's layer stack.
// Simulate() (simulation.h) is this driver on the plane-parallel LayerGeometry; a mesh geometry
// (scene/) uses it directly.
//
// Reproducibility (simulation.h): photon i draws only from its own Philox streams keyed by
// (seed, i), and tallies are exact fixed-point sums, so the result depends only on the
// geometry, the configuration and the photon range, never on threads, chunking or merge order.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/parallel_loop.h"
#include "mc/event_rng.h"
#include "mc/geometry.h"
#include "mc/photon_abort.h"
#include "mc/photon_record.h"
#include "mc/simulation.h"
#include "mc/source.h"
#include "mc/tally.h"
#include "mc/transport.h"

namespace sssval::mc {

/// A geometry whose radial tallies measure the Euclidean distance from a point (the entry
/// point on a curved surface) rather than the lateral distance of flat layers.
template <class G>
concept HasRadialCenter = requires(const G& geometry) {
    { geometry.RadialCenter() } -> std::same_as<Vec3>;
};

/// \brief Throws BadInput unless [first_photon, first_photon + count) is a valid
/// photon range (1 <= count, end < 2^63) and threads >= 0.
void ValidatePhotonRange(std::uint64_t first_photon, std::uint64_t count, int threads);

namespace detail {

template <bool kWeighted, bool kSplit, bool kAbsorptionAt, Geometry G>
void RunPhotonChunk(const G& geometry, const PreparedSource& source, std::uint64_t seed,
                    const TransportControls& controls, std::uint64_t begin, std::uint64_t end,
                    PhotonRecord& record, Tally& tally) {
    for (std::uint64_t photon = begin; photon < end; ++photon) {
        PhotonRng source_rng(seed, photon, kSourceStreamBlock);  // draws only for beams
        const Entry entry = SampleSourceEntry(source, source_rng);
        EventRng rng(seed, photon);
        const std::uint64_t collisions =
            TracePhoton<kWeighted, kSplit, G, PhotonRecord, kAbsorptionAt>(geometry, controls,
                                                                           entry, rng, record);
        record.Finish(tally, collisions);
    }
}

}  // namespace detail

/// \brief Simulates photons [first_photon, first_photon + count) of `config` in `geometry`.
///
/// Every field of config is used except config.stack, which the geometry replaces (it is not
/// validated here; the caller validates the geometry it built). Arguments and the early stop
/// through keep_going are those of Simulate (simulation.h).
template <Geometry G>
Tally SimulateGeometry(const G& geometry, const SimulationConfig& config,
                       std::uint64_t first_photon, std::uint64_t count, int threads,
                       const std::function<bool(std::uint64_t done)>& keep_going = {}) {
    config.ValidateTransport();
    ValidatePhotonRange(first_photon, count, threads);

    const PreparedSource source(config.source);
    const TallyLayout layout = LayoutFor(config.tallies, geometry.Regions());
    const TransportControls controls{config.roulette.threshold, config.roulette.survival,
                                     config.max_steps};
    using Runner =
        void (*)(const G&, const PreparedSource&, std::uint64_t, const TransportControls&,
                 std::uint64_t, std::uint64_t, PhotonRecord&, Tally&);
    const bool weighted = config.estimator == Estimator::kWeighted;
    const bool split = config.boundary == BoundaryMode::kSplit;
    // The absorption-position tallies get their own instantiations of the kernel, so that
    // runs without them do not pay for them (TracePhoton's kAbsorptionAt).
    const Runner run = config.tallies.z_bins > 0
                           ? (weighted ? (split ? detail::RunPhotonChunk<true, true, true, G>
                                                : detail::RunPhotonChunk<true, false, true, G>)
                                       : (split ? detail::RunPhotonChunk<false, true, true, G>
                                                : detail::RunPhotonChunk<false, false, true, G>))
                           : (weighted ? (split ? detail::RunPhotonChunk<true, true, false, G>
                                                : detail::RunPhotonChunk<true, false, false, G>)
                                       : (split ? detail::RunPhotonChunk<false, true, false, G>
                                                : detail::RunPhotonChunk<false, false, false, G>));

    const std::uint64_t chunks = (count + kChunkPhotons - 1) / kChunkPhotons;
    const unsigned workers = ParallelWorkers(threads, chunks);

    // One item per chunk (core/parallel_loop.h): chunks are handed out in increasing order and
    // every chunk handed out is finished, so after a stop the finished chunks are a
    // contiguous prefix of the range.
    std::atomic<std::uint64_t> done{0};
    std::vector<Tally> tallies(workers, Tally(layout));
    std::vector<std::optional<PhotonRecord>> records(workers);

    using Clock = std::chrono::steady_clock;
    auto last_report = Clock::now();
    const std::uint64_t aborted_before = AbortedPhotons();
    ParallelItems(chunks, workers, [&](unsigned id, std::size_t chunk) {
        if (!records[id]) {
            records[id].emplace(layout, config.tallies);
            if constexpr (HasRadialCenter<G>)
                records[id]->MeasureRadiusFrom(geometry.RadialCenter());
        }
        const std::uint64_t begin = first_photon + chunk * kChunkPhotons;
        const std::uint64_t end = std::min(begin + kChunkPhotons, first_photon + count);
        run(geometry, source, config.seed, controls, begin, end, *records[id], tallies[id]);
        done.fetch_add(end - begin);
        // The calling thread (worker 0) is the only one that calls keep_going.
        if (id == 0 && keep_going && Clock::now() - last_report > std::chrono::milliseconds(100)) {
            last_report = Clock::now();
            return keep_going(done.load());
        }
        return true;
    });
    if (aborted_before != AbortedPhotons())
        throw PhotonsAborted("photons abandoned on a stop request; the range has no tally");

    Tally total(layout);
    for (const Tally& t : tallies) total.Merge(t);  // exact: order does not matter
    if (keep_going) keep_going(total.photons());
    return total;
}

}  // namespace sssval::mc
