file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(hymesh ${app_sources})
target_link_libraries(hymesh PRIVATE hymesh_adapt hymesh_solver hymesh_pictures hymesh_mesher
  CLI11::CLI11 fmt::fmt tomlplusplus::tomlplusplus)
hymesh_warnings(hymesh)
