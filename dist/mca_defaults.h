#pragma once
// OpenMPI settings sssval chooses for itself before MPI_Init when the user has not
// (docs/guide/mc.md#mpi-start-up-and-openmpis-settings), so that `mpirun -np N sssval ...`
// starts fast without options on the command line.
//
// Only under OpenMPI's mpirun with every process on this node (OMPI_COMM_WORLD_LOCAL_SIZE ==
// OMPI_COMM_WORLD_SIZE): the point-to-point layer "ob1", which talks between the processes
// through shared memory (btl vader). Left to itself OpenMPI opens every point-to-point layer to
// compare them, and its "cm" layer loads the Omni-Path and InfiniPath libraries (libpsm2,
// libpsm_infinipath), which probe for their hardware: about 0.05 s of CPU and more wall time
// per process in MPI_Init on a machine that has neither. On one node ob1 over shared memory is
// what a run needs (its messages are a few per second). Between nodes nothing is chosen: the
// network's own layer (UCX, PSM2) is OpenMPI's to pick. A user's choice always stands: any
// OMPI_MCA_pml or OMPI_MCA_mtl in the environment (`mpirun --mca pml X` sets it too) leaves
// everything as it is. (A choice in an MCA parameter file is not looked at: the system's own,
// Debian's /etc/openmpi/openmpi-mca-params.conf, has pml and mtl lines that only exclude, and
// the environment wins over a file; the guide says so.)

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace sssval::dist {

/// \brief The environment variables to set (name, value) for the environment `getenv` shows
///        (null for a variable that is not set), none when the rule above does not apply.
std::vector<std::pair<std::string, std::string>> OpenMpiDefaults(
    const std::function<const char*(const char*)>& getenv);

}  // namespace sssval::dist
