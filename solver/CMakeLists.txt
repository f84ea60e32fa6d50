# Cell-centred finite-volume Euler solver: sees the mesher's data model, not the other way round.
hymesh_module(hymesh_solver DEPS hymesh_mesher PRIVATE_DEPS tomlplusplus::tomlplusplus PkgConfig::CAIRO PkgConfig::PETSC MPI::MPI_C)
