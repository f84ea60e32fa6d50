// Format dispatch by file extension (see the table in io.hpp).
#include <algorithm>
#include <cctype>
#include <fmt/format.h>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"

namespace hymesh {

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return ext;
}

}  // namespace

MeshFormat format_from_path(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".su2") return MeshFormat::su2;
  if (ext == ".msh") return MeshFormat::gmsh;
  if (ext == ".vtu") return MeshFormat::vtu;
  if (ext == ".cgns") return MeshFormat::cgns;
  if (ext == ".h5" || ext == ".hdf5" || ext == ".xdmf") return MeshFormat::hdf5;
  throw InputError(path.string(),
                   fmt::format("unknown mesh file extension '{}' (expected .su2, .msh, .vtu, .cgns, .h5, "
                               ".hdf5 or .xdmf)",
                               ext.empty() ? std::string("none") : ext));
}

MeshData read_mesh_file(const std::filesystem::path& path) {
  switch (format_from_path(path)) {
    case MeshFormat::su2: return read_su2(path);
    case MeshFormat::gmsh: return read_gmsh(path);
    case MeshFormat::hdf5: {
      if (lower_extension(path) != ".xdmf") return read_hdf5(path);
      // The sidecar only describes the data; the mesh itself is the .h5 beside it.
      std::filesystem::path h5 = path;
      h5.replace_extension(".h5");
      std::error_code ec;
      if (!std::filesystem::exists(h5, ec)) {
        std::filesystem::path alt = path;
        alt.replace_extension(".hdf5");
        if (std::filesystem::exists(alt, ec)) h5 = alt;
        else throw InputError(path.string(), fmt::format("the HDF5 file {} that this XDMF sidecar describes does not exist", h5.string()));
      }
      return read_hdf5(h5);
    }
    case MeshFormat::vtu:
      throw InputError(path.string(), ".vtu is an output format (for ParaView); read .h5, .su2 or .msh");
    case MeshFormat::cgns: return read_cgns(path);
  }
  throw InputError(path.string(), "unknown mesh format");
}

void write_mesh_file(const std::filesystem::path& path, const MeshData& data) {
  switch (format_from_path(path)) {
    case MeshFormat::su2: return write_su2(path, data);
    case MeshFormat::gmsh: return write_gmsh(path, data);
    case MeshFormat::vtu: return write_vtu(path, data);
    case MeshFormat::cgns: return write_cgns(path, data);
    case MeshFormat::hdf5:
      if (lower_extension(path) == ".xdmf") {
        // The sidecar is written with its HDF5 file; asking for the .xdmf means both.
        std::filesystem::path h5 = path;
        h5.replace_extension(".h5");
        return write_hdf5(h5, data);
      }
      return write_hdf5(path, data);
  }
}

}  // namespace hymesh
