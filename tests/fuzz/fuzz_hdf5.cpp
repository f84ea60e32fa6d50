// The HDF5 mesh and solution reader: any bytes as an .h5 file, read as a mesh (read_mesh_file);
// a mesh that reads is then read as a solution (state_from_mesh_data, as `hymesh solve --restart`
// does), which checks its cell fields.
#include "fuzz_support.hpp"
#include "hymesh/io.hpp"
#include "hymesh/solution_output.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const hymesh::fuzz::InputFile file(data, size, "input.h5");
  hymesh::MeshData mesh;
  if (hymesh::fuzz::run_reader("HDF5 mesh", [&] { mesh = hymesh::read_mesh_file(file.path()); }))
    hymesh::fuzz::run_reader("HDF5 solution", [&] { hymesh::state_from_mesh_data(mesh, file.path().string()); });
  return 0;
}
