cmake_minimum_required(VERSION 3.25)
project(hymesh VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: meshing and solving are numerical workloads.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HYMESH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HYMESH_TESTS "Build the unit tests" ON)
option(HYMESH_BENCH "Build the Google Benchmark programs" ON)
option(HYMESH_FUZZ "Build the readers' libFuzzer harnesses (clang; a build folder of its own)" OFF)
option(HYMESH_PYTHON "Build the Python module (python/, pybind11)" ON)

include(cmake/hymesh_warnings.cmake)

# ccache, when present, makes rebuilds in several build trees (plain, sanitizer) cheap.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
# CGNS (Debian libcgns-dev) ships neither a CMake package nor a pkg-config file; its library is
# built on the same serial libhdf5 as hymesh's own HDF5 files.
find_path(CGNS_INCLUDE_DIR cgnslib.h REQUIRED)
find_library(CGNS_LIBRARY cgns REQUIRED)
add_library(CGNS::CGNS UNKNOWN IMPORTED)
set_target_properties(CGNS::CGNS PROPERTIES IMPORTED_LOCATION "${CGNS_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${CGNS_INCLUDE_DIR}")
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(CGAL REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Boost.Geometry's R-tree: the mesher's spatial index
# PETSc (Debian petsc-dev) carries the implicit solver's linear algebra; its pkg-config file
# gives PETSc's flags but not MPI's.
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
find_package(MPI REQUIRED COMPONENTS C)
# METIS (Debian libmetis-dev) partitions the cell graph among the solver's MPI ranks.
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
add_library(hymesh_metis INTERFACE)
target_include_directories(hymesh_metis INTERFACE ${METIS_INCLUDE_DIR})
target_link_libraries(hymesh_metis INTERFACE ${METIS_LIBRARY})

if(HYMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every library is instrumented for libFuzzer's coverage and checked by the sanitizers; only the
# harnesses link libFuzzer itself (tests/fuzz).
if(HYMESH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HYMESH_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(mesher)
add_subdirectory(solver)
add_subdirectory(adapt)
add_subdirectory(app)
# The Python module (python/) is a shared object that links the static libraries into it, so
# their code must be position-independent; the programs and tests keep their own flags.
set_target_properties(hymesh_mesher hymesh_pictures hymesh_solver hymesh_adapt PROPERTIES
  POSITION_INDEPENDENT_CODE ON)

if(HYMESH_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# After enable_testing(): the module's pytest suite is a ctest test.
if(HYMESH_PYTHON)
  add_subdirectory(python)
endif()
