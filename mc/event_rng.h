#pragma once
// The random numbers of one photon's transport, drawn per event.
//
// An event is what happens where a free flight ends: the entry, a collision or an interface
// hit. Each event gets four uniforms of the photon's Philox stream (rng.h, blocks 0, 1, ...),
// transformed ahead of use, 16 events per refill of 32 blocks:
//   tau      = -ln u      the optical depth of the free flight that follows [Wang1995 eq. 3.2]
//   mu_u     = u          for the polar scattering angle (HG inversion, or 2u - 1 isotropic)
//   azimuth  = 2 pi u     as (cos, sin)
//   aux      = u          for the event's one discrete choice: Russian roulette, analog
//                          absorption or a random Fresnel reflection (at most one per event)
// Refill r covers blocks [32 r, 32 r + 32); in its 64 uniforms (rng.h's refill layout) event i
// uses u[i] (tau), u[16 + i] (mu_u), u[32 + i] (azimuth) and u[48 + i] (aux). A uniform that an
// event does not need is skipped, never reused, so the draws of different events are independent
// and a photon's history depends only on (seed, photon).
//
// Why per event: the transforms (uniform_transforms.h) run as one vectorized loop per refill,
// and the kernel's loop is left with no call, no rejection loop and no unpredictable branch of
// its own; the rendering case became about twice as fast (mc/README.md, "Speed").

#include <cstdint>

#include "mc/rng.h"
#include "mc/uniform_transforms.h"

namespace sssval::mc {

/// The draws of one event.
struct EventDraws {
    double tau;       ///< exponential with mean 1, in (0, 36.8]
    double mu_u;      ///< uniform in (0, 1)
    Azimuth azimuth;  ///< uniform azimuth
    double aux;       ///< uniform in (0, 1)
};

class EventRng {
  public:
    static constexpr int kEventsPerRefill = 16;

    /// \brief The event draws of photon `photon` in a run with seed `seed`.
    EventRng(std::uint64_t seed, std::uint64_t photon) : seed_(seed), photon_(photon) {}

    /// \brief The draws of the next event.
    EventDraws Next() {
        if (next_ == kEventsPerRefill) Refill();  // out of line: keeps the hot path small
        const int i = next_++;
        return {u_[i], u_[16 + i], {u_[32 + i], sin_phi_[i]}, u_[48 + i]};
    }

    /// Number of events drawn so far.
    std::uint64_t Events() const {
        return refills_ * kEventsPerRefill - static_cast<std::uint64_t>(kEventsPerRefill - next_);
    }

  private:
    void Refill();

    std::uint64_t seed_, photon_;
    std::uint64_t refills_ = 0;
    int next_ = kEventsPerRefill;
    // The refill's uniforms, transformed in place: u_[0, 16) tau, u_[32, 48) cos of the
    // azimuth (its sin in sin_phi_); u_[16, 32) and u_[48, 64) stay uniforms.
    alignas(64) double u_[2 * PhotonRng::kBlocksPerRefill];
    alignas(64) double sin_phi_[kEventsPerRefill];
};

/// \brief The in-place transform of one refill (for tests): u[0, 16) -> -ln u,
/// u[32, 48) -> cos 2 pi u and sin_phi[i] = sin 2 pi u[32 + i], by one given path (must be
/// available, PhiloxPathAvailable).
void TransformEventUniformsVia(PhiloxPath path, double* u, double* sin_phi);

}  // namespace sssval::mc
