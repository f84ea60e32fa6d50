# Cell-centred finite-volume Euler solver: sees the mesher's data model, not the other way round.
hymesh_module(hymesh_solver DEPS hymesh_mesher PRIVATE_DEPS tomlplusplus::tomlplusplus PkgConfig::CAIRO PkgConfig::PETSC MPI::MPI_C hymesh_metis)
# The MPI C interface only: mpi.h would otherwise pull in Open MPI's deprecated C++ bindings.
target_compile_definitions(hymesh_solver PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
