// The SU2 mesh reader (read_mesh_file on .su2): any bytes as a mesh file.
#include "fuzz_support.hpp"
#include "hymesh/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const hymesh::fuzz::InputFile file(data, size, "input.su2");
  hymesh::fuzz::run_reader("SU2", [&] { hymesh::read_mesh_file(file.path()); });
  return 0;
}
