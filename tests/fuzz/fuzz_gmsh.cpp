// The Gmsh MSH 4.1 reader (read_mesh_file on .msh): any bytes as a mesh file.
#include "fuzz_support.hpp"
#include "hymesh/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const hymesh::fuzz::InputFile file(data, size, "input.msh");
  hymesh::fuzz::run_reader("MSH", [&] { hymesh::read_mesh_file(file.path()); });
  return 0;
}
