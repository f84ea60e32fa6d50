# The mesher, folder by folder in the order of its chain (src/<stage>/, public headers under
# include/hymesh/): a core every stage uses, the stages from the case's geometry to the assembled
# mesh, the checks, the file formats, and meshes built in code. The pictures are a library of
# their own (hymesh_pictures) that the chain does not depend on.
set(mesher_sources
  # core: the data model, boxes and ids, exact predicates, the spatial index, cell splitting,
  # atomic files, output folders, memory
  src/core/atomic_file.cpp
  src/core/box_tree.cpp
  src/core/cell_split.cpp
  src/core/memory.cpp
  src/core/mesh.cpp
  src/core/output_folder.cpp
  src/core/predicates.cpp
  src/core/segment_tree.cpp
  # geometry: loops, the case's placed bodies and outer boundary, smooth curves, random bodies
  src/geometry/case_geometry.cpp
  src/geometry/geometry.cpp
  src/geometry/loop_curve.cpp
  src/geometry/random_geometry.cpp
  # metric: tensors and their sources
  src/metric/metric.cpp
  # tree: the split-tree and its leaves as the background mesh
  src/tree/background_mesh.cpp
  src/tree/split_tree.cpp
  # viscous: the layers
  src/viscous/viscous.cpp
  src/viscous/viscous_cells.cpp
  src/viscous/viscous_collision.cpp
  src/viscous/viscous_normals.cpp
  src/viscous/viscous_stack.cpp
  # carve and stitch: the background cut back from the fronts, the gap triangulated
  src/carve/carve.cpp
  src/stitch/stitch.cpp
  # assemble: the parts joined into one mesh, and the chain that runs every stage
  src/assemble/assemble.cpp
  src/assemble/pipeline.cpp
  # check: geometry validation, the split-tree's invariants, mesh validity and quality
  src/check/crossing_edges.cpp
  src/check/geometry_check.cpp
  src/check/quality.cpp
  src/check/quality_report.cpp
  src/check/split_tree_check.cpp
  src/check/validity.cpp
  # io: case, loop and mesh files
  src/io/case_file.cpp
  src/io/case_override.cpp
  src/io/text_file.cpp
  src/io/geometry_io.cpp
  src/io/io.cpp
  src/io/io_cgns.cpp
  src/io/io_common.cpp
  src/io/io_gmsh.cpp
  src/io/io_hdf5.cpp
  src/io/io_su2.cpp
  src/io/io_vtu.cpp
  src/io/io_writer_common.cpp
  # generators: meshes built in code (structured grids, convergence families)
  src/generators/mesh_families.cpp
  src/generators/mesh_generators.cpp)

add_library(hymesh_mesher STATIC ${mesher_sources})
target_include_directories(hymesh_mesher PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hymesh_mesher
  PUBLIC Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  PRIVATE hdf5::hdf5 CGNS::CGNS tomlplusplus::tomlplusplus Boost::headers)
hymesh_warnings(hymesh_mesher)

# CGAL is confined to one translation unit (stitch_cdt.cpp): its headers are heavy to compile and
# it needs -frounding-math, which should not slow the rest of the library.
add_library(hymesh_cgal OBJECT src/stitch/stitch_cdt.cpp)
target_include_directories(hymesh_cgal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hymesh_cgal PRIVATE CGAL::CGAL Eigen3::Eigen fmt::fmt)
set_target_properties(hymesh_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)
hymesh_warnings(hymesh_cgal)
target_sources(hymesh_mesher PRIVATE $<TARGET_OBJECTS:hymesh_cgal>)
# The objects need CGAL's number-type libraries at link time, not its compile flags.
target_link_libraries(hymesh_mesher PRIVATE gmpxx gmp mpfr)

# pictures: PNG pictures of meshes (cairo), for the programs and tests that draw them.
add_library(hymesh_pictures STATIC src/pictures/plot.cpp)
target_link_libraries(hymesh_pictures PUBLIC hymesh_mesher PRIVATE PkgConfig::CAIRO)
hymesh_warnings(hymesh_pictures)
