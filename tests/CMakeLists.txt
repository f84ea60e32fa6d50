include(GoogleTest)

# What the tests share: the PNG reader of the picture tests.
add_library(hymesh_test_support STATIC support/png_image.cpp)
target_include_directories(hymesh_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(hymesh_test_support PUBLIC hymesh_mesher PRIVATE PkgConfig::CAIRO)
hymesh_warnings(hymesh_test_support)

# One test driver per module source file: tests/<module>/test_<concept>.cpp. The drivers of a
# module's internal concepts (viscous stages, the CDT, file-format plumbing) include its private
# headers from <module>/src.
function(hymesh_test_dir dir lib)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/test_*.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/${dir}/src)
    target_link_libraries(${name} PRIVATE ${lib} hymesh_pictures hymesh_test_support GTest::gtest
      GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      HYMESH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
      HYMESH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      HYMESH_BINARY="$<TARGET_FILE:hymesh>")
    add_dependencies(${name} hymesh)
    hymesh_warnings(${name})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
  endforeach()
endfunction()
hymesh_test_dir(mesher hymesh_mesher)
# The exact predicates against CGAL's: the one test translation unit that compiles CGAL.
target_link_libraries(test_predicates_cgal PRIVATE CGAL::CGAL)
# GCC 12 with the sanitizers' -O2 reports CGAL's own Epic_converter (a default-constructed
# Segment_2 returned in a pair, inlined into the exact do_intersect) as maybe uninitialized.
target_compile_options(test_predicates_cgal PRIVATE -Wno-maybe-uninitialized)
# The CGNS writer's files are read back with the CGNS library's own reading functions.
target_link_libraries(test_io_cgns PRIVATE CGNS::CGNS)
hymesh_test_dir(solver hymesh_solver)
hymesh_test_dir(adapt hymesh_adapt)

# Tests that drive the hymesh program and real outside clients (gmsh, meshio): tests/cli/*.sh.
# Those that take more than 20 s also carry the label `slow`, so that `ctest -LE slow` is the quick
# subset; scripts/test runs every test. solve_triangles solves with two threads, which on a
# machine whose other core is busy waits most of its 45 s (3 s with the cores free).
set(slow_cli_tests adapt_resume adapt_surface_spacing mpi_solve paraview_client solve_step_triangles
    solve_triangles)
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${cli_tests})
  get_filename_component(name ${script} NAME_WE)
  # The MPI runs under the sanitizers need the sanitizer build's program: registered below.
  if(name STREQUAL "mpi_sanitized")
    continue()
  endif()
  add_test(NAME cli_${name} COMMAND bash ${script} $<TARGET_FILE:hymesh> ${PROJECT_SOURCE_DIR})
  set(labels cli)
  if(name IN_LIST slow_cli_tests)
    list(APPEND labels slow)
  endif()
  set_tests_properties(cli_${name} PROPERTIES LABELS "${labels}")
endforeach()
# The MPI runs under ASan, UBSan and LSan (tests/cli/mpi_sanitized.sh), in the sanitizer build
# alone: label mpi_sanitized, which scripts/test runs there with the unit tests.
if(HYMESH_SANITIZE)
  add_test(NAME cli_mpi_sanitized COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_sanitized.sh
           $<TARGET_FILE:hymesh> ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_mpi_sanitized PROPERTIES LABELS "cli;mpi_sanitized" TIMEOUT 900)
endif()
# Exit 77: pvpython or xvfb-run missing (scripts/setup installs them). `ctest -L paraview` runs it alone.
set_tests_properties(cli_paraview_client PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
set_property(TEST cli_paraview_client APPEND PROPERTY LABELS paraview)

# The readers' fuzz harnesses and the replay of their seeds and findings: tests/fuzz.
add_subdirectory(fuzz)

# Every link and repository path in the README and the documents exists: tests/docs/check_links.py.
add_test(NAME docs_links COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py
         ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_links PROPERTIES LABELS docs)

if(HYMESH_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
  foreach(src ${benches})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE hymesh_adapt hymesh_pictures benchmark::benchmark)
    hymesh_warnings(${name})
  endforeach()
endif()
