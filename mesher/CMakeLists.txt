# Mesh data model, formats, quality, validity, geometry, split-tree, viscous layers, stitching.
hymesh_module(hymesh_mesher
  DEPS Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  PRIVATE_DEPS hdf5::hdf5 tomlplusplus::tomlplusplus PkgConfig::CAIRO CGAL::CGAL)
# CGAL is confined to one translation unit (stitch_cdt.cpp); its headers are heavy and its
# rounding-mode assumptions should not leak into the rest of the library.
