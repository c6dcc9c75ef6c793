#pragma once
// The exact sum of a tally over processes (MPI ranks, core/process_group.h): each process
// tallied its own photons; afterwards every process holds the tally of all of them, bitwise the
// tally one process would have made of the same photons (mc/tally.h: integer sums are exact
// and associative), for any number of processes.

#include "core/process_group.h"
#include "mc/tally.h"

namespace sssval::mc {

/// \brief Replaces `tally` on every process by the sum of every process's tally: photons,
///        events and every cell of the layout (all cells, so new tallies need no code here).
///        Every process must hold the same layout.
void SumTallyOverProcesses(Tally& tally, const ProcessGroup& group);

}  // namespace sssval::mc
