# The readers' fuzz harnesses (fuzz_<reader>.cpp). In every build each harness is linked with
# replay_main.cpp into fuzz_replay_<reader>, and the test of that name runs the harness over its
# seeds (seeds.txt) and its saved findings (regressions/<reader>/). With HYMESH_FUZZ (clang) each
# is also linked with libFuzzer into fuzz_<reader>, which scripts/fuzz runs.
set(fuzz_harness_libs
  su2:hymesh_mesher
  gmsh:hymesh_mesher
  hdf5:hymesh_solver
  loop:hymesh_mesher
  case:hymesh_adapt
  flow:hymesh_adapt)

add_library(hymesh_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(hymesh_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hymesh_fuzz_support PUBLIC hymesh_mesher)
hymesh_warnings(hymesh_fuzz_support)

# Seeds of each harness, from seeds.txt: lines "<harness> <glob relative to the repository>".
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/seeds.txt seed_lines REGEX "^[a-z0-9]+ ")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds.txt)

foreach(entry ${fuzz_harness_libs})
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 name)
  list(GET entry 1 lib)
  set(seeds)
  foreach(line ${seed_lines})
    string(REGEX MATCH "^([a-z0-9]+) +(.+)$" _ "${line}")
    if(CMAKE_MATCH_1 STREQUAL name)
      file(GLOB matched CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${CMAKE_MATCH_2})
      list(APPEND seeds ${matched})
    endif()
  endforeach()

  add_executable(fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp)
  target_link_libraries(fuzz_replay_${name} PRIVATE hymesh_fuzz_support ${lib})
  hymesh_warnings(fuzz_replay_${name})
  add_test(NAME fuzz_replay_${name}
           COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name} ${seeds})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS "unit;fuzz")

  if(HYMESH_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE hymesh_fuzz_support ${lib})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    hymesh_warnings(fuzz_${name})
  endif()
endforeach()
