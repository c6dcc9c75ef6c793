#pragma once
// The stop rule of `sssval mc` (McStopRule, config.h) applied to a run: one object that RunMc
// (run_loop.h) and RunMcDistributed (distributed_run.h) both ask, so that one process and many
// stop at the same photon counts for the same reasons.
//
// The rule: the run ends at its photon count; with a target error, also at the first check point
// (McNextCheck: fixed photon counts, never timing) where the worst relative error of Rd(r) over
// the rule's r range is at most the target; with a time limit, at the first safe point after the
// limit of this invocation has passed. A signal stops it too, but that is the run loop's business.

#include <chrono>
#include <cstdint>
#include <optional>

#include "mc/results.h"
#include "mc/run/config.h"
#include "mc/tally.h"

namespace sssval {

/// \brief The fixed photon counts at which a target error is checked: multiples of
///        mc::kChunkPhotons growing by about 12.5% per step from 8 chunks.
/// \return the smallest such count > done
std::uint64_t McNextCheck(std::uint64_t done);
/// \brief Whether done is one of those counts.
bool McIsCheckPoint(std::uint64_t done);

/// \brief Largest relative standard error of Rd(r) over the bins that overlap the stop rule's
///        r range (r_lo < b and r_hi > a; an empty bin counts as infinite relative error).
/// \return nullopt when no bin overlaps the range
std::optional<double> McWorstRelativeError(const mc::Results& results, const McStopRule& stop);
/// \brief Whether any radial bin of the configuration overlaps its stop rule's r range.
bool McRangeHasBins(const McConfig& config);

/// The stop rule of one invocation of a run, started at `start`.
class McStopCheck {
  public:
    using Clock = std::chrono::steady_clock;

    /// \param config validated (ValidateMcConfig); must outlive the object
    McStopCheck(const McConfig& config, Clock::time_point start);

    /// \brief The photon count the run does at most (McConfig::ResolvedPhotons).
    std::uint64_t Total() const { return total_; }
    /// \brief Whether a tally of `photons` photons has done them all.
    bool Done(std::uint64_t photons) const { return photons >= total_; }
    /// \brief Where the segment that starts at `done` photons ends: the next check point with
    ///        a target error (at most Total()), else Total().
    std::uint64_t SegmentEnd(std::uint64_t done) const;

    /// \brief Whether the run has a target error (its progress shows the worst error).
    bool HasTarget() const { return config_.stop.target_rel_error.has_value(); }
    /// \brief The worst relative error of the tally over the rule's r range (McWorstRelativeError),
    ///        nullopt for an empty tally or no bin in the range.
    std::optional<double> WorstError(const mc::Tally& tally) const;
    /// \brief Whether a run resumed at `tally` stops at once: it ends exactly at a check point
    ///        whose target is met (an uninterrupted run would have stopped there).
    bool MetAtResume(const mc::Tally& tally) const;
    /// \brief Whether the segment that was to end at `segment_end` (SegmentEnd) ended there
    ///        with the target met.
    bool MetAtSegmentEnd(const mc::Tally& tally, std::uint64_t segment_end) const;

    /// \brief Whether the time limit of this invocation has passed at `now`.
    bool TimeUp(Clock::time_point now) const;
    /// \brief Seconds left of the time limit at `now` (negative once passed; infinite without).
    double SecondsLeft(Clock::time_point now) const;

  private:
    bool Met(const mc::Tally& tally) const;

    const McConfig& config_;
    std::uint64_t total_;
    Clock::time_point start_;
};

}  // namespace sssval
