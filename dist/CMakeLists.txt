# dist: the processes of a run under an MPI launcher (mpi_context.h), the only target that links
# MPI. Without MPI (SSSVAL_MPI=OFF) the same interface, one process (mpi_context_stub.cpp).
# mca_defaults.cpp (the OpenMPI settings chosen before MPI_Init) and tcp_no_delay.cpp (before
# MPI_Finalize) are in both, so that their tests run in either build.
if(SSSVAL_MPI)
    add_library(sssval_dist STATIC mpi_context.cpp mca_defaults.cpp tcp_no_delay.cpp)
    target_link_libraries(sssval_dist PUBLIC sssval_core PRIVATE MPI::MPI_CXX)
else()
    add_library(sssval_dist STATIC mpi_context_stub.cpp mca_defaults.cpp tcp_no_delay.cpp)
    target_link_libraries(sssval_dist PUBLIC sssval_core)
endif()
