#pragma once
// The kernel on any geometry, one thread, photons [first, first + count): the loop of
// mc/simulation.cpp's RunPhotons (weighted estimator, Fresnel splitting, the same RNG streams),
// for geometries the plane-parallel driver does not take.
#include <cstdint>

#include "mc/photon_record.h"
#include "mc/simulation.h"
#include "mc/source.h"
#include "mc/tally.h"
#include "mc/transport.h"

namespace sssval::test {

template <class G>
mc::Tally RunKernel(const G& geometry, const mc::SimulationConfig& config, std::uint64_t first,
                    std::uint64_t count, double entry_lift = 0.0) {
    const mc::PreparedSource source(config.source);
    const mc::TallyLayout layout = mc::LayoutFor(config.tallies, geometry.Regions());
    const mc::TransportControls controls{config.roulette.threshold, config.roulette.survival,
                                         config.max_steps};
    mc::PhotonRecord record(layout, config.tallies);
    mc::Tally tally(layout);
    for (std::uint64_t photon = first; photon < first + count; ++photon) {
        mc::PhotonRng source_rng(config.seed, photon, mc::kSourceStreamBlock);
        mc::Entry entry = mc::SampleSourceEntry(source, source_rng);
        entry.position.z -= entry_lift;  // start above the surface (normal incidence only)
        mc::EventRng rng(config.seed, photon);
        const std::uint64_t collisions =
            mc::TracePhoton<true, true>(geometry, controls, entry, rng, record);
        record.Finish(tally, collisions);
    }
    return tally;
}

}  // namespace sssval::test
