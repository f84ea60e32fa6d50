# The Python module `hymesh` (pybind11 from Debian): build/python/hymesh.*.so, imported with
# PYTHONPATH=build/python by Debian's /usr/bin/python3, whose numpy the arrays are made for.
# `python3` on PATH may be another interpreter without numpy, hence the explicit default.
set(HYMESH_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
set(Python_EXECUTABLE ${HYMESH_PYTHON_EXECUTABLE})
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)

# No link-time optimisation (pybind11's default when unset): the libraries are not built for it,
# and an LTO link of the whole library into the module costs minutes for nothing measurable.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
file(GLOB python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(hymesh_python ${python_sources})
set_target_properties(hymesh_python PROPERTIES OUTPUT_NAME hymesh
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(hymesh_python PRIVATE hymesh_adapt hymesh_solver hymesh_pictures hymesh_mesher
  fmt::fmt nlohmann_json::nlohmann_json)
hymesh_warnings(hymesh_python)

if(HYMESH_TESTS)
  # pytest on the module, driving the program beside it to compare (tests/test_*.py); no
  # bytecode written into the source tree.
  add_test(NAME python_module
    COMMAND ${HYMESH_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_module PROPERTIES LABELS python TIMEOUT 300
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};HYMESH_BINARY=$<TARGET_FILE:hymesh>;HYMESH_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
