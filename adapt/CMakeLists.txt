# Spacing fields and the closed adaptation loop: sees both mesher and solver.
hymesh_module(hymesh_adapt DEPS hymesh_mesher hymesh_solver PRIVATE_DEPS hymesh_pictures
  tomlplusplus::tomlplusplus)
