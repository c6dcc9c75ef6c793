#pragma once
// The exact sum of a tally over processes (MPI ranks, core/process_group.h): each process
// tallied its own photons; afterwards every process holds the tally of all of them, bitwise the
// tally one process would have made of the same photons (mc/tally.h: integer sums are exact
// and associative), for any number of processes.

#include <span>

#include "core/process_group.h"
#include "mc/tally.h"

namespace sssval::mc {

/// \brief Replaces `tally` on every process by the sum of every process's tally: photons,
///        events and every cell of the layout (all cells, so new tallies need no code here),
///        in one collective (ProcessGroup::SumExact).
/// \param tally every process's must have the same layout (the caller checks: a difference
///        would give each process a different number of words to sum)
/// \param also more words, summed in the same collective (each sum must stay below 2^64)
void SumTallyOverProcesses(Tally& tally, const ProcessGroup& group,
                           std::span<std::uint64_t> also = {});

}  // namespace sssval::mc
