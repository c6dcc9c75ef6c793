#pragma once
// The photon transport kernel: one photon from its entry to its end, for any Geometry.
//
// Free flight: the optical depth to the next collision is tau = -ln u (u in (0, 1), rng.h),
// i.e. the path is exponential with rate mu_t [Wang1995 eq. 3.2]. When an interface comes
// first, the photon stops on it and keeps the unused optical depth for the next region
// (MCML's "step left"; by the memorylessness of the exponential this is exact).
//
// Collision, weighted estimator: the weight w deposits w (1 - albedo) as absorption and goes
// on with w albedo (implicit capture [Wang1995 sec. 3.5]). Analog: the photon is absorbed
// with probability 1 - albedo. Then it scatters by Henyey-Greenstein (exact inversion,
// henyey_greenstein.h; isotropic for g = 0 without any rotation).
//
// Random numbers come per event (event_rng.h): the entry, every collision and every interface
// hit takes the next event's draws, and uses its aux uniform for its one discrete choice.
//
// Interface to the outside (exit or the entry's specular reflection): kSplit sends the
// Fresnel-transmitted fraction out and keeps the rest reflected; kRandom reflects the whole
// weight with probability R. Interfaces between two regions always use one random choice (a
// photon cannot be split into two without a stack). Both are unbiased.
//
// Russian roulette below roulette.threshold: survive with probability p and weight w / p
// [Wang1995 sec. 3.6]. Its net weight creation is tallied (mean 0) so that every photon
// balances exactly: Rd + Tt + A + R_specular + lost = 1 + roulette gain, to rounding.
//
// References: [Wang1995] MCML manual, L. Wang, S. L. Jacques, 1992/1995.

#include <cmath>
#include <concepts>
#include <cstdint>

#include "mc/direction_sampling.h"
#include "mc/event_rng.h"
#include "mc/fresnel_boundary.h"
#include "mc/geometry.h"
#include "mc/henyey_greenstein.h"
#include "mc/photon_abort.h"
#include "mc/photon_record.h"
#include "mc/source.h"

namespace sssval::mc {

/// The knobs of the kernel that are not physics (set from SimulationConfig, simulation.h,
/// which holds the defaults).
struct TransportControls {
    double roulette_threshold;
    double roulette_survival;
    std::uint64_t max_steps;  ///< collisions + interface hits
};

/// \brief Whether `record` takes the entry's Fresnel reflection itself: a record with
///        SplitEntry(reflectance) -> bool (a renderer that traces the reflected ray with weight
///        R and scales the walk by 1 - R) returning true; false, compiled out, for any other.
///        The walk then enters refracted with its whole weight.
template <class Record>
bool RecordTakesEntryReflection(Record& record, double reflectance) {
    if constexpr (requires {
                      { record.SplitEntry(reflectance) } -> std::same_as<bool>;
                  })
        return record.SplitEntry(reflectance);
    else
        return false;
}

/// \brief Traces one photon entering along `entry` from outside (region kOutsideTop).
/// \tparam kWeighted implicit absorption (true) or analog absorption (false)
/// \tparam kSplit deterministic Fresnel splitting at exits (true) or one random choice
/// \return the number of collisions (interaction steps)
/// \tparam Record PhotonRecord, or any type with its Specular, Absorbed, RouletteGain, Lost
///         and Exit members; one that also has ExitDirection(incident, normal, fresnel) is told
///         the refraction at every exit (a renderer continues the path outside), and one
///         that has Collision(pos, incident, w, n) every scattering event; one that has
///         SplitEntry(reflectance) -> bool may take the entry's Fresnel reflection itself.
/// \tparam kAbsorptionAt also report every absorption with its position to
///         record.AbsorbAt(pos, dw) (the A(z), A(r, z) tallies); false compiles it out, so the
///         kernel costs nothing when those tallies are off.
/// \tparam Draws EventRng; a type with its Next() -> EventDraws stands in for it only in a
///         measurement (bench/study_photon_lanes.cpp: the kernel with its draws from a table).
template <bool kWeighted, bool kSplit, Geometry G, class Record = PhotonRecord,
          bool kAbsorptionAt = false, class Draws = EventRng>
std::uint64_t TracePhoton(const G& geometry, const TransportControls& controls, const Entry& entry,
                          Draws& rng, Record& record) {
    Vec3 pos = entry.position;
    Vec3 dir = entry.direction;
    double w = 1.0;

    // Entry through the first surface; its reflection is the specular reflectance.
    const Interface first = geometry.NextInterface(pos, dir, kOutsideTop);
    if (first.distance == kInfinity) {  // the beam misses the medium: nothing enters
        record.Lost(w);
        return 0;
    }
    pos = pos + first.distance * dir;
    EventDraws draw = rng.Next();  // the entry's event
    {
        const FresnelEvent f = EvaluateFresnel(dir, first.normal, first.n_here, first.n_beyond);
        if (RecordTakesEntryReflection(record, f.reflectance)) {
            if (!(f.reflectance < 1.0)) return 0;  // total reflection: nothing enters
        } else if constexpr (kSplit) {
            record.Specular(w * f.reflectance);
            w -= w * f.reflectance;
            if (!(w > 0.0)) return 0;
        } else {
            if (f.reflectance > 0.0 && draw.aux < f.reflectance) {
                record.Specular(w);
                return 0;
            }
        }
        dir = RefractDirection(dir, first.normal, f);
    }

    int region = first.beyond;
    // Absorption is summed here for the current region and handed to the record when the
    // photon changes region or ends: no memory traffic in the collision loop.
    double absorbed = 0.0;
    auto flush_absorbed = [&]() {
        record.Absorbed(region) += absorbed;
        absorbed = 0.0;
    };
    int scatters = 0;
    double path = 0.0;
    std::uint64_t collisions = 0;
    std::uint64_t steps = 0;
    double tau = draw.tau;  // optical depth to the next collision
    // What the geometry keeps about this photon between steps (mc/geometry.h; empty for the
    // layers).
    typename PhotonStateOf<G>::type geometry_state{};

    // Roulette after any loss of weight, with the event's aux uniform; returns false when the
    // photon ends.
    auto survives_roulette = [&]() {
        if (!(w < controls.roulette_threshold)) return true;
        if (draw.aux < controls.roulette_survival) {
            const double boosted = w / controls.roulette_survival;
            record.RouletteGain(boosted - w);
            w = boosted;
            return true;
        }
        record.RouletteGain(-w);
        return false;
    };

    for (;;) {
        if (++steps > controls.max_steps) {
            record.Lost(w);
            break;
        }
        // A stop request reaches a long photon within kAbortPollSteps steps (photon_abort.h).
        if ((steps & (kAbortPollSteps - 1)) == 0 && steps >= kAbortGraceSteps &&
            PhotonAbortRequested()) {
            CountAbortedPhoton();
            record.Lost(w);
            break;
        }
        const KernelMedium& medium = geometry.MediumOf(region);
        const double free_path = medium.sigma_t > 0.0 ? tau * medium.inv_sigma_t : kInfinity;
        // Only an interface nearer than the collision matters (a mesh would set tfar to it).
        const Interface hit =
            NextInterfaceOnPath(geometry, pos, dir, region, free_path, geometry_state);

        if (free_path < hit.distance) {
            // Collision inside the region.
            pos = pos + free_path * dir;
            path += free_path;
            ++collisions;
            draw = rng.Next();
            if constexpr (kWeighted) {
                const double kept = w * medium.albedo;
                absorbed += w - kept;
                // MCML's Drop(): the deposit w mu_a / mu_t at the collision [Wang1995 3.5].
                if constexpr (kAbsorptionAt) record.AbsorbAt(pos, w - kept);
                w = kept;
                if (!(w > 0.0)) break;  // a pure absorber takes everything
            } else {
                if (!(draw.aux < medium.albedo)) {
                    absorbed += w;
                    if constexpr (kAbsorptionAt) record.AbsorbAt(pos, w);
                    break;
                }
            }
            // A record with Collision(pos, incident, w, n) is told every scattering event before
            // the new direction is drawn: w is the weight that scatters (after absorption), n the
            // event's number on this walk (a renderer's next-event estimation inside the medium).
            if constexpr (requires { record.Collision(pos, dir, w, scatters + 1); })
                record.Collision(pos, dir, w, scatters + 1);
            if (medium.g == 0.0) {
                dir = IsotropicDirection(draw.mu_u, draw.azimuth);
            } else {
                const double cos_theta = SampleHenyeyGreenstein(medium.g, draw.mu_u);
                dir = RotateAbout(dir, cos_theta, draw.azimuth);
            }
            ++scatters;
            if constexpr (kWeighted) {
                if (!survives_roulette()) break;
            }
            tau = draw.tau;
            continue;
        }

        // The photon reaches an interface.
        if (hit.distance == kInfinity) {  // no interface ahead and no collision: it never returns
            record.Lost(w);
            break;
        }
        pos = pos + hit.distance * dir;
        path += hit.distance;
        if (medium.sigma_t > 0.0) {
            tau -= hit.distance * medium.sigma_t;
            if (tau < 0.0) tau = 0.0;  // rounding when the collision falls on the interface
        }
        const FresnelEvent f = EvaluateFresnel(dir, hit.normal, hit.n_here, hit.n_beyond);
        draw = rng.Next();
        if (hit.beyond < 0) {
            const bool transmitted = hit.beyond == kOutsideBottom;
            if constexpr (kSplit) {
                const double out = w - w * f.reflectance;
                if (out > 0.0) {
                    if constexpr (requires { record.ExitDirection(dir, hit.normal, f); })
                        record.ExitDirection(dir, hit.normal, f);
                    record.Exit(transmitted, pos, f.cos_t, out, scatters, path);
                }
                w -= out;
                if (!(w > 0.0)) break;
                dir = ReflectDirection(dir, hit.normal, f.cos_i);
                if (!survives_roulette()) break;
            } else {
                if (f.reflectance > 0.0 && draw.aux < f.reflectance) {
                    dir = ReflectDirection(dir, hit.normal, f.cos_i);
                } else {
                    if constexpr (requires { record.ExitDirection(dir, hit.normal, f); })
                        record.ExitDirection(dir, hit.normal, f);
                    record.Exit(transmitted, pos, f.cos_t, w, scatters, path);
                    break;
                }
            }
        } else if (f.reflectance > 0.0 && draw.aux < f.reflectance) {
            dir = ReflectDirection(dir, hit.normal, f.cos_i);
        } else {
            dir = RefractDirection(dir, hit.normal, f);
            flush_absorbed();
            region = hit.beyond;
        }
    }
    flush_absorbed();
    return collisions;
}

}  // namespace sssval::mc
