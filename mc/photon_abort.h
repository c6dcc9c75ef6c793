#pragma once
// Abandoning photons in flight (issue 14, point 5): a signal must stop a run in bounded time
// even inside one photon that would take minutes (a medium near the limits of the validated
// range, or max_steps = 10^9). The run layer's signal handler calls RequestPhotonAbort();
// TracePhoton (transport.h) polls the flag every kAbortPollSteps steps, once a photon has taken
// kAbortGraceSteps steps, and ends such a photon as lost, counting it in AbortedPhotons().
// Photons shorter than the grace finish normally, so an ordinary signal still stops the run
// at a chunk boundary with an exact result. The driver (simulate_geometry.h) throws
// PhotonsAborted when any photon of its range was abandoned: that range's tally is not the
// tally of its photons and must be discarded, never written.
//
// The flag is a relaxed atomic: polling it costs one predictable branch every 4096 steps.

#include <atomic>
#include <cstdint>
#include <stdexcept>

namespace sssval::mc {

inline constexpr std::uint64_t kAbortPollSteps = 4096;       ///< a power of two
inline constexpr std::uint64_t kAbortGraceSteps = 1u << 16;  ///< steps before a photon may abort

namespace detail {
inline std::atomic<bool> g_abort_photons{false};
inline std::atomic<std::uint64_t> g_aborted_photons{0};
static_assert(std::atomic<bool>::is_always_lock_free);  // async-signal-safe
}  // namespace detail

/// \brief Asks every photon in flight to end; async-signal-safe.
inline void RequestPhotonAbort() {
    detail::g_abort_photons.store(true, std::memory_order_relaxed);
}
/// \brief Clears the request and the count (at the start of a run).
inline void ResetPhotonAbort() {
    detail::g_abort_photons.store(false, std::memory_order_relaxed);
    detail::g_aborted_photons.store(0, std::memory_order_relaxed);
}
inline bool PhotonAbortRequested() {
    return detail::g_abort_photons.load(std::memory_order_relaxed);
}
/// \brief Photons abandoned since the last reset.
inline std::uint64_t AbortedPhotons() {
    return detail::g_aborted_photons.load(std::memory_order_relaxed);
}
inline void CountAbortedPhoton() {
    detail::g_aborted_photons.fetch_add(1, std::memory_order_relaxed);
}

/// Thrown by the driver when photons of its range were abandoned: no valid tally exists.
class PhotonsAborted : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

}  // namespace sssval::mc
