# Mesh data model, formats, quality, validity, geometry, split-tree, viscous layers, stitching.
hymesh_module(hymesh_mesher
  DEPS Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  PRIVATE_DEPS hdf5::hdf5 tomlplusplus::tomlplusplus PkgConfig::CAIRO
  EXCLUDE stitch_cdt.cpp)

# CGAL is confined to one translation unit (stitch_cdt.cpp): its headers are heavy to compile and
# it needs -frounding-math, which should not slow the rest of the library.
add_library(hymesh_cgal OBJECT src/stitch_cdt.cpp)
target_include_directories(hymesh_cgal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hymesh_cgal PRIVATE CGAL::CGAL Eigen3::Eigen fmt::fmt)
set_target_properties(hymesh_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)
hymesh_warnings(hymesh_cgal)
target_sources(hymesh_mesher PRIVATE $<TARGET_OBJECTS:hymesh_cgal>)
# The objects need CGAL's number-type libraries at link time, not its compile flags.
target_link_libraries(hymesh_mesher PRIVATE gmpxx gmp mpfr)
