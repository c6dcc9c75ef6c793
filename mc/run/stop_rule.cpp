// The stop rule of a run (stop_rule.h).
#include "mc/run/stop_rule.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "mc/simulation.h"

namespace sssval {
namespace {

constexpr std::uint64_t kFirstCheckChunks = 8;

double Seconds(McStopCheck::Clock::duration d) {
    return std::chrono::duration<double>(d).count();
}

}  // namespace

std::uint64_t McNextCheck(std::uint64_t done) {
    std::uint64_t chunks = kFirstCheckChunks;
    const std::uint64_t max_chunks = mc::kMaxPhotons / mc::kChunkPhotons;
    while (chunks * mc::kChunkPhotons <= done) {
        chunks += std::max(kFirstCheckChunks, chunks / 8);
        if (chunks >= max_chunks) return mc::kMaxPhotons - 1;
    }
    return chunks * mc::kChunkPhotons;
}

bool McIsCheckPoint(std::uint64_t done) {
    return done > 0 && McNextCheck(done - 1) == done;
}

std::optional<double> McWorstRelativeError(const mc::Results& results, const McStopRule& stop) {
    std::optional<double> worst;
    for (std::size_t i = 0; i < results.rd.size(); ++i) {
        if (!(results.r_lo[i] < stop.r_range_hi && results.r_hi[i] > stop.r_range_lo)) continue;
        const mc::Estimate& e = results.rd[i];
        const double rel =
            e.mean > 0 ? e.std_error / e.mean : std::numeric_limits<double>::infinity();
        worst = std::max(worst.value_or(0.0), rel);
    }
    return worst;
}

bool McRangeHasBins(const McConfig& config) {
    const std::vector<double> edges = config.simulation.tallies.radial.Edges();
    for (std::size_t i = 0; i + 1 < edges.size(); ++i)
        if (edges[i] < config.stop.r_range_hi && edges[i + 1] > config.stop.r_range_lo) return true;
    return false;
}

McStopCheck::McStopCheck(const McConfig& config, Clock::time_point start)
    : config_(config), total_(config.ResolvedPhotons()), start_(start) {}

std::uint64_t McStopCheck::SegmentEnd(std::uint64_t done) const {
    return HasTarget() ? std::min(McNextCheck(done), total_) : total_;
}

std::optional<double> McStopCheck::WorstError(const mc::Tally& tally) const {
    if (tally.photons() == 0) return std::nullopt;
    return McWorstRelativeError(mc::Summarize(tally, config_.simulation), config_.stop);
}

bool McStopCheck::Met(const mc::Tally& tally) const {
    const std::optional<double> worst = WorstError(tally);
    return worst && *worst <= *config_.stop.target_rel_error;
}

bool McStopCheck::MetAtResume(const mc::Tally& tally) const {
    return HasTarget() && McIsCheckPoint(tally.photons()) && Met(tally);
}

bool McStopCheck::MetAtSegmentEnd(const mc::Tally& tally, std::uint64_t segment_end) const {
    return HasTarget() && tally.photons() == segment_end && Met(tally);
}

bool McStopCheck::TimeUp(Clock::time_point now) const {
    const std::optional<double>& limit = config_.stop.time_limit_seconds;
    return limit && Seconds(now - start_) >= *limit;
}

double McStopCheck::SecondsLeft(Clock::time_point now) const {
    const std::optional<double>& limit = config_.stop.time_limit_seconds;
    return limit ? *limit - Seconds(now - start_) : std::numeric_limits<double>::infinity();
}

}  // namespace sssval
