// Native hymesh HDF5 file (format version 1) and its XDMF 3 sidecar. docs/formats.md has the
// same layout with the reasons for each choice.
//
//   /                     attributes: hymesh_format_version (int32, 1) and one UTF-8 string
//                         attribute per metadata entry, in creation order
//   /mesh/points          float64 [num_points][2]           x, y
//   /mesh/cell_offsets    int32   [num_cells + 1]           CSR offsets into cell_nodes
//   /mesh/cell_nodes      int32   [cell_offsets[num_cells]] node ids, counter-clockwise per cell
//   /mesh/cell_region     int32   [num_cells]               0 background, 1 viscous, 2 stitch
//   /mesh/boundary        int32   [num_edges][3]            a, b, marker id (-1: none); the
//                                                           domain lies left of a -> b
//   /mesh/markers         string  [num_markers]             marker names, indexed by marker id
//   /fields/<name>        float64 [num_cells][components]   in creation order
//   /xdmf/mixed_topology  int32   XDMF "Mixed" connectivity for the sidecar only; never read
//
// The sidecar <stem>.xdmf points at these datasets through the h5 file's own name (relative), so
// the pair can be moved together. Cells go into one Mixed topology: a triangle is code 4 and its
// three nodes, a quad code 5 and its four nodes, any larger polygon code 3, its node count, then
// its nodes (XdmfTopologyType ids). Geometry is XY straight from /mesh/points: ParaView's XDMF 3
// reader pads z with 0 and meshio accepts XY, so no second copy of the points is stored.
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "io_writer_common.hpp"

namespace hymesh {
namespace {

using io_detail::append_xml_escaped;

constexpr int kFormatVersion = 1;
constexpr const char* kVersionAttribute = "hymesh_format_version";
// The XDMF attribute name of the region tag; a cell field may not take it.
constexpr std::string_view kRegionAttribute = "region";
constexpr std::int64_t kXdmfPolygon = 3;
constexpr std::int64_t kXdmfTriangle = 4;
constexpr std::int64_t kXdmfQuadrilateral = 5;

// An HDF5 identifier closed when it goes out of scope.
class Hid {
public:
  using Closer = herr_t (*)(hid_t);
  Hid() = default;
  Hid(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)), closer_(o.closer_) {}
  Hid& operator=(Hid&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
      closer_ = o.closer_;
    }
    return *this;
  }
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  ~Hid() { reset(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Closes now; closing a file flushes it, so the writer must know whether that worked.
  bool close() {
    if (id_ < 0) return true;
    const herr_t status = closer_(id_);
    id_ = H5I_INVALID_HID;
    return status >= 0;
  }

private:
  void reset() {
    if (id_ >= 0) closer_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

// HDF5 prints its whole error stack to stderr by default; we report one clean InputError
// instead. The handler is per thread in a thread-safe HDF5 and the caller's is put back.
class QuietHdf5Errors {
public:
  QuietHdf5Errors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

herr_t collect_error_text(unsigned, const H5E_error2_t* err, void* out) {
  if (err->desc != nullptr && err->desc[0] != '\0')
    static_cast<std::vector<std::string>*>(out)->emplace_back(err->desc);
  return 0;
}

// The outermost and innermost messages of the current HDF5 error stack ("unable to open file
// (file signature not found)"), then clears it.
std::string hdf5_reason() {
  std::vector<std::string> texts;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error_text, &texts);
  H5Eclear2(H5E_DEFAULT);
  if (texts.empty()) return "unknown HDF5 error";
  if (texts.size() == 1 || texts.front() == texts.back()) return texts.front();
  return texts.front() + " (" + texts.back() + ")";
}

Hid utf8_string_type() {
  Hid t(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!t.valid() || H5Tset_size(t.get(), H5T_VARIABLE) < 0 ||
      H5Tset_cset(t.get(), H5T_CSET_UTF8) < 0)
    throw InputError("", "HDF5 cannot make a string type: " + hdf5_reason());
  return t;
}

// .h5 / .hdf5 -> itself and <stem>.xdmf beside it; .xdmf / .xmf -> <stem>.h5 and itself.
std::pair<std::filesystem::path, std::filesystem::path> file_pair(const std::filesystem::path& path) {
  const auto ext = path.extension();
  if (ext == ".xdmf" || ext == ".xmf") {
    auto h5 = path;
    h5.replace_extension(".h5");
    return {h5, path};
  }
  auto xdmf = path;
  xdmf.replace_extension(".xdmf");
  return {path, xdmf};
}

// Names that HDF5 or the sidecar cannot carry unchanged, refused before any file exists.
void check_names(const MeshData& data, const std::filesystem::path& h5_path, const std::string& where) {
  const std::string h5_name = h5_path.filename().string();
  // XDMF separates file and dataset with ':'; readers split at the first one.
  if (h5_name.find(':') != std::string::npos)
    throw InputError(where, "the file name contains ':', which the XDMF sidecar cannot reference");
  for (std::size_t k = 0; k < data.mesh.markers.size(); ++k)
    if (data.mesh.markers[k].find('\0') != std::string::npos)
      throw InputError(where, fmt::format("marker {} contains a NUL character", k));
  for (const CellField& f : data.fields) {
    if (f.name.find('/') != std::string::npos || f.name == "." ||
        f.name.find('\0') != std::string::npos)
      throw InputError(where, fmt::format("field name '{}' cannot be an HDF5 dataset name "
                                          "(no '/', NUL or '.')",
                                          f.name));
    if (f.name == kRegionAttribute)
      throw InputError(where, "a cell field may not be named 'region': the region tag is written "
                              "under that name");
  }
  std::unordered_set<std::string_view> keys;
  for (const auto& [key, value] : data.metadata) {
    if (key.empty()) throw InputError(where, "a metadata entry has an empty key");
    if (key == kVersionAttribute)
      throw InputError(where, fmt::format("metadata key '{}' is reserved", key));
    if (!keys.insert(key).second)
      throw InputError(where, fmt::format("metadata key '{}' appears twice", key));
    if (key.find('\0') != std::string::npos || value.find('\0') != std::string::npos)
      throw InputError(where, fmt::format("metadata '{}' contains a NUL character", key));
  }
}

std::size_t mixed_topology_size(const Mesh& m) {
  std::size_t size = 0;
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto n = static_cast<std::size_t>(m.cell_size(c));
    size += n + (n <= 4 ? 1 : 2);
  }
  return size;
}

std::vector<std::int32_t> mixed_topology(const Mesh& m) {
  std::vector<std::int32_t> out;
  out.reserve(mixed_topology_size(m));
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto nodes = m.cell(c);
    if (nodes.size() == 3) {
      out.push_back(static_cast<std::int32_t>(kXdmfTriangle));
    } else if (nodes.size() == 4) {
      out.push_back(static_cast<std::int32_t>(kXdmfQuadrilateral));
    } else {
      out.push_back(static_cast<std::int32_t>(kXdmfPolygon));
      out.push_back(static_cast<std::int32_t>(nodes.size()));
    }
    out.insert(out.end(), nodes.begin(), nodes.end());
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Writing

class H5Writer {
public:
  explicit H5Writer(std::string where) : where_(std::move(where)) {}

  hid_t check(hid_t id, std::string_view what) const {
    if (id < 0) fail(what);
    return id;
  }
  void check_status(herr_t status, std::string_view what) const {
    if (status < 0) fail(what);
  }
  [[noreturn]] void fail(std::string_view what) const {
    throw InputError(where_, fmt::format("HDF5 cannot write {}: {}", what, hdf5_reason()));
  }

  Hid group(hid_t parent, const char* name, hid_t gcpl = H5P_DEFAULT) const {
    return {check(H5Gcreate2(parent, name, H5P_DEFAULT, gcpl, H5P_DEFAULT), name), H5Gclose};
  }

  // A rank-1 (cols == 0) or rank-2 dataset of `rows` x `cols` values from `values`.
  template <class T>
  void dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t mem_type,
               const std::vector<T>& values, std::size_t rows, std::size_t cols,
               std::string_view what) const {
    const std::array<hsize_t, 2> dims{rows, cols};
    Hid space(check(H5Screate_simple(cols == 0 ? 1 : 2, dims.data(), nullptr), what), H5Sclose);
    Hid set(check(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                             H5P_DEFAULT, H5P_DEFAULT),
                  what),
            H5Dclose);
    if (!values.empty())
      check_status(H5Dwrite(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), what);
  }

  void strings(hid_t parent, const char* name, const std::vector<std::string>& values,
               std::string_view what) const {
    const Hid type = utf8_string_type();
    std::vector<const char*> ptrs;
    ptrs.reserve(values.size());
    for (const auto& s : values) ptrs.push_back(s.c_str());
    dataset(parent, name, type.get(), type.get(), ptrs, ptrs.size(), 0, what);
  }

  void string_attribute(hid_t object, const std::string& name, const std::string& value) const {
    const std::string what = fmt::format("attribute '{}'", name);
    const Hid type = utf8_string_type();
    Hid space(check(H5Screate(H5S_SCALAR), what), H5Sclose);
    Hid attr(check(H5Acreate2(object, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   what),
             H5Aclose);
    const char* ptr = value.c_str();
    check_status(H5Awrite(attr.get(), type.get(), &ptr), what);
  }

  void int_attribute(hid_t object, const char* name, std::int32_t value) const {
    Hid space(check(H5Screate(H5S_SCALAR), name), H5Sclose);
    Hid attr(check(H5Acreate2(object, name, H5T_STD_I32LE, space.get(), H5P_DEFAULT, H5P_DEFAULT), name),
             H5Aclose);
    check_status(H5Awrite(attr.get(), H5T_NATIVE_INT32, &value), name);
  }

private:
  std::string where_;
};

void write_h5_file(const std::filesystem::path& temp, const MeshData& data, const std::string& where) {
  const H5Writer w(where);
  const Mesh& m = data.mesh;
  const auto np = static_cast<std::size_t>(m.num_points());
  const auto nc = static_cast<std::size_t>(m.num_cells());

  // Creation order is tracked so metadata and fields come back in the order they were given.
  Hid fcpl(w.check(H5Pcreate(H5P_FILE_CREATE), "file properties"), H5Pclose);
  w.check_status(H5Pset_attr_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
                 "file properties");
  // The HDF5 1.8 file format (superblock version 2): its metadata carries checksums, which the
  // reader requires (superblock_version), and HDF5 1.8 and later read it.
  Hid fapl(w.check(H5Pcreate(H5P_FILE_ACCESS), "file access properties"), H5Pclose);
  w.check_status(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "file access properties");
  Hid file(w.check(H5Fcreate(temp.string().c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), "the file"),
           H5Fclose);
  {
    Hid root(w.check(H5Gopen2(file.get(), "/", H5P_DEFAULT), "the root group"), H5Gclose);
    w.int_attribute(root.get(), kVersionAttribute, kFormatVersion);
    for (const auto& [key, value] : data.metadata) w.string_attribute(root.get(), key, value);

    {
      const Hid mesh = w.group(file.get(), "/mesh");
      std::vector<double> xy;
      xy.reserve(2 * np);
      for (const Vec2& p : m.points) {
        xy.push_back(p.x);
        xy.push_back(p.y);
      }
      w.dataset(mesh.get(), "points", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, xy, np, 2, "/mesh/points");
      w.dataset(mesh.get(), "cell_offsets", H5T_STD_I32LE, H5T_NATIVE_INT32, m.cell_offsets, nc + 1, 0,
                "/mesh/cell_offsets");
      w.dataset(mesh.get(), "cell_nodes", H5T_STD_I32LE, H5T_NATIVE_INT32, m.cell_nodes,
                m.cell_nodes.size(), 0, "/mesh/cell_nodes");
      std::vector<std::int32_t> region(nc);
      for (std::size_t c = 0; c < nc; ++c) region[c] = static_cast<std::int32_t>(m.cell_region[c]);
      w.dataset(mesh.get(), "cell_region", H5T_STD_I32LE, H5T_NATIVE_INT32, region, nc, 0,
                "/mesh/cell_region");
      {
        Hid set(w.check(H5Dopen2(mesh.get(), "cell_region", H5P_DEFAULT), "/mesh/cell_region"), H5Dclose);
        w.string_attribute(set.get(), "codes", "0 background, 1 viscous, 2 stitch");
      }
      std::vector<std::int32_t> edges;
      edges.reserve(3 * m.boundary.size());
      for (const BoundaryEdge& e : m.boundary) {
        edges.push_back(e.a);
        edges.push_back(e.b);
        edges.push_back(e.marker);
      }
      w.dataset(mesh.get(), "boundary", H5T_STD_I32LE, H5T_NATIVE_INT32, edges, m.boundary.size(), 3,
                "/mesh/boundary");
      w.strings(mesh.get(), "markers", m.markers, "/mesh/markers");
    }
    {
      Hid gcpl(w.check(H5Pcreate(H5P_GROUP_CREATE), "group properties"), H5Pclose);
      w.check_status(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
                     "group properties");
      const Hid fields = w.group(file.get(), "/fields", gcpl.get());
      for (const CellField& f : data.fields)
        w.dataset(fields.get(), f.name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, f.values, nc,
                  static_cast<std::size_t>(f.components), "/fields/" + f.name);
    }
    {
      const Hid xdmf = w.group(file.get(), "/xdmf");
      const auto topo = mixed_topology(m);
      w.dataset(xdmf.get(), "mixed_topology", H5T_STD_I32LE, H5T_NATIVE_INT32, topo, topo.size(), 0,
                "/xdmf/mixed_topology");
    }
  }
  if (!file.close()) w.fail("the file (closing it)");
}

std::string xdmf_text(const MeshData& data, const std::string& h5_name) {
  const Mesh& m = data.mesh;
  const Index nc = m.num_cells();
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  const auto ref = [&](std::string_view dataset) {
    append_xml_escaped(out, h5_name);
    fmt::format_to(std::back_inserter(out), ":{}</DataItem>\n", dataset);
  };
  fmt::format_to(it,
                 "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                 "<Xdmf Version=\"3.0\">\n"
                 "  <Domain>\n"
                 "    <Grid Name=\"mesh\" GridType=\"Uniform\">\n"
                 "      <Topology TopologyType=\"Mixed\" NumberOfElements=\"{}\">\n"
                 "        <DataItem Dimensions=\"{}\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">",
                 nc, mixed_topology_size(m));
  ref("/xdmf/mixed_topology");
  fmt::format_to(it,
                 "      </Topology>\n"
                 "      <Geometry GeometryType=\"XY\">\n"
                 "        <DataItem Dimensions=\"{} 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">",
                 m.num_points());
  ref("/mesh/points");
  fmt::format_to(it,
                 "      </Geometry>\n"
                 "      <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
                 "        <DataItem Dimensions=\"{}\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">",
                 kRegionAttribute, nc);
  ref("/mesh/cell_region");
  fmt::format_to(it, "      </Attribute>\n");
  for (const CellField& f : data.fields) {
    // ParaView takes the component count from the data size whatever the type says, and makes
    // a "Vector" its active vectors only with 3 components; meshio ignores the type. So: 1 is
    // a Scalar, 3 a Vector, any other count (2, the 4 conserved variables, ...) a Matrix.
    const char* type = f.components == 1 ? "Scalar" : f.components == 3 ? "Vector" : "Matrix";
    fmt::format_to(it, "      <Attribute Name=\"");
    append_xml_escaped(out, f.name);
    fmt::format_to(it,
                   "\" AttributeType=\"{}\" Center=\"Cell\">\n"
                   "        <DataItem Dimensions=\"{} {}\" NumberType=\"Float\" Precision=\"8\" "
                   "Format=\"HDF\">",
                   type, nc, f.components);
    append_xml_escaped(out, h5_name);
    fmt::format_to(it, ":/fields/");
    append_xml_escaped(out, f.name);
    fmt::format_to(it, "</DataItem>\n      </Attribute>\n");
  }
  fmt::format_to(it,
                 "    </Grid>\n"
                 "  </Domain>\n"
                 "</Xdmf>\n");
  return fmt::to_string(out);
}

// ---------------------------------------------------------------------------------------------
// Reading

herr_t collect_link_name(hid_t, const char* name, const H5L_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}

herr_t collect_attribute_name(hid_t, const char* name, const H5A_info_t*, void* out) {
  static_cast<std::vector<std::string>*>(out)->emplace_back(name);
  return 0;
}

class H5Reader {
public:
  H5Reader(std::string where, hid_t file) : where_(std::move(where)), file_(file) {}

  [[noreturn]] void fail(const std::string& what) const { throw InputError(where_, what); }

  bool exists(const std::string& path) const {
    // H5Lexists fails rather than answers when a parent group is missing: test each level.
    std::size_t pos = 0;
    while ((pos = path.find('/', pos + 1)) != std::string::npos)
      if (H5Lexists(file_, path.substr(0, pos).c_str(), H5P_DEFAULT) <= 0) return false;
    return H5Lexists(file_, path.c_str(), H5P_DEFAULT) > 0;
  }

  Hid open_dataset(const std::string& path) const {
    if (!exists(path)) fail(fmt::format("dataset {} is missing", path));
    Hid set(H5Dopen2(file_, path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!set.valid()) fail(fmt::format("{} is not a readable dataset ({})", path, hdf5_reason()));
    return set;
  }

  std::vector<hsize_t> shape(hid_t set, const std::string& path) const {
    Hid space(H5Dget_space(set), H5Sclose);
    const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
    if (rank < 0) fail(fmt::format("dataset {}: cannot read its shape ({})", path, hdf5_reason()));
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    return dims;
  }

  H5T_class_t type_class(hid_t set) const {
    Hid type(H5Dget_type(set), H5Tclose);
    return type.valid() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
  }

  // Reads a numeric dataset of rank 1 (cols == 0) or rank 2 with `cols` columns; returns its
  // values and sets rows.
  template <class T>
  std::vector<T> numeric(const std::string& path, H5T_class_t expected, hid_t mem_type, std::size_t cols,
                         std::size_t& rows) const {
    const Hid set = open_dataset(path);
    if (type_class(set.get()) != expected)
      fail(fmt::format("dataset {} holds {} values", path,
                       expected == H5T_FLOAT ? "non-floating-point" : "non-integer"));
    const auto dims = shape(set.get(), path);
    const std::size_t rank = cols == 0 ? 1 : 2;
    if (dims.size() != rank || (cols != 0 && dims[1] != cols))
      fail(fmt::format("dataset {} has shape {}; expected {}", path, shape_text(dims),
                       cols == 0 ? std::string("[n]") : fmt::format("[n][{}]", cols)));
    rows = static_cast<std::size_t>(dims[0]);
    std::vector<T> values(rows * (cols == 0 ? 1 : cols));
    if (!values.empty() && H5Dread(set.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
      fail(fmt::format("cannot read dataset {} ({})", path, hdf5_reason()));
    return values;
  }

  // Integers are read as 64 bits so a foreign file's int64 values are range-checked here
  // instead of being clipped by HDF5's conversion.
  std::vector<std::int64_t> integers(const std::string& path, std::size_t cols, std::size_t& rows) const {
    return numeric<std::int64_t>(path, H5T_INTEGER, H5T_NATIVE_INT64, cols, rows);
  }

  std::vector<std::string> string_dataset(const std::string& path) const {
    const Hid set = open_dataset(path);
    const auto dims = shape(set.get(), path);
    if (dims.size() != 1) fail(fmt::format("dataset {} has shape {}; expected [n]", path, shape_text(dims)));
    Hid file_type(H5Dget_type(set.get()), H5Tclose);
    Hid space(H5Dget_space(set.get()), H5Sclose);
    if (file_type.valid() && H5Tis_variable_str(file_type.get()) > 0)
      check_string_heap(set.get(), path, static_cast<std::size_t>(dims[0]));
    return read_strings(path, file_type.get(), space.get(), static_cast<std::size_t>(dims[0]),
                        [&](hid_t mem, void* buf) { return H5Dread(set.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); });
  }

  // A variable-length string is stored as a descriptor in the dataset's raw data (a 4-byte length,
  // then the global heap id: an address and a 4-byte index) and its bytes in a global heap
  // collection. No checksum covers either, and HDF5 1.10.8 trusts both: a damaged length made it
  // ask for 4 GB, a damaged heap object made it read out of bounds (fuzz_hdf5). So the
  // descriptors of a contiguous dataset are checked here first against the collections they name,
  // walked as HDF5 walks them (heap_objects). Compact data lies in the checksummed object header;
  // chunked string datasets (no writer of this layout makes them) are left to HDF5.
  void check_string_heap(hid_t set, const std::string& path, std::size_t count) const {
    const haddr_t offset = H5Dget_offset(set);
    if (offset == HADDR_UNDEF || count == 0) return;
    const FileBytes file = file_bytes();
    const std::size_t stride = 4 + file.sizeof_addr + 4;
    if (offset > file.size || count > (file.size - offset) / stride)
      fail(fmt::format("dataset {}: its {} strings would lie past the end of the file", path, count));
    const std::vector<unsigned char> raw = file.read(offset, count * stride);
    std::map<std::uint64_t, std::map<std::uint64_t, std::uint64_t>> collections;
    for (std::size_t k = 0; k < count; ++k) {
      const unsigned char* d = raw.data() + k * stride;
      const std::uint64_t length = little_endian(d, 4);
      const std::uint64_t heap = little_endian(d + 4, file.sizeof_addr);
      const std::uint64_t index = little_endian(d + 4 + file.sizeof_addr, 4);
      if (length == 0) continue;
      auto it = collections.find(heap);
      if (it == collections.end()) it = collections.emplace(heap, heap_objects(file, path, heap)).first;
      const auto object = it->second.find(index);
      if (object == it->second.end() || object->second < length)
        fail(fmt::format("dataset {}: string {} ({} bytes) is not in the global heap collection at {} "
                         "(object {} {})",
                         path, k, length, heap, index, object == it->second.end() ? "missing" : "too short"));
    }
  }

  std::string string_attribute(hid_t object, const std::string& name) const {
    const std::string what = fmt::format("attribute '{}'", name);
    Hid attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) fail(fmt::format("cannot open {} ({})", what, hdf5_reason()));
    Hid space(H5Aget_space(attr.get()), H5Sclose);
    if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1)
      fail(what + " is not a single string");
    Hid file_type(H5Aget_type(attr.get()), H5Tclose);
    auto values = read_strings(what, file_type.get(), space.get(), 1,
                               [&](hid_t mem, void* buf) { return H5Aread(attr.get(), mem, buf); });
    return std::move(values.front());
  }

  std::int64_t int_attribute(hid_t object, const char* name) const {
    Hid attr(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
    if (!attr.valid()) fail(fmt::format("cannot open attribute '{}' ({})", name, hdf5_reason()));
    Hid type(H5Aget_type(attr.get()), H5Tclose);
    Hid space(H5Aget_space(attr.get()), H5Sclose);
    if (!type.valid() || H5Tget_class(type.get()) != H5T_INTEGER || !space.valid() ||
        H5Sget_simple_extent_npoints(space.get()) != 1)
      fail(fmt::format("attribute '{}' is not a single integer", name));
    std::int64_t value = 0;
    if (H5Aread(attr.get(), H5T_NATIVE_INT64, &value) < 0)
      fail(fmt::format("cannot read attribute '{}' ({})", name, hdf5_reason()));
    return value;
  }

  static std::string shape_text(const std::vector<hsize_t>& dims) {
    std::string s;
    for (hsize_t d : dims) s += fmt::format("[{}]", d);
    return s.empty() ? "scalar" : s;
  }

private:
  // The file's bytes, read past HDF5 for the checks it does not make.
  struct FileBytes {
    std::string where;
    std::uint64_t size = 0;
    std::size_t sizeof_addr = 8, sizeof_size = 8;
    std::vector<unsigned char> read(std::uint64_t at, std::size_t n) const {
      std::vector<unsigned char> out(n);
      std::ifstream in(where, std::ios::binary);
      in.seekg(static_cast<std::streamoff>(at));
      if (!in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n)))
        throw InputError(where, fmt::format("cannot read {} bytes at offset {}", n, at));
      return out;
    }
  };

  FileBytes file_bytes() const {
    FileBytes f{where_};
    Hid fcpl(H5Fget_create_plist(file_), H5Pclose);
    if (!fcpl.valid() || H5Pget_sizes(fcpl.get(), &f.sizeof_addr, &f.sizeof_size) < 0)
      fail("cannot read the file's address and length sizes (" + hdf5_reason() + ")");
    if (f.sizeof_addr > 8 || f.sizeof_size > 8) fail("address or length size above 8 bytes");
    std::error_code ec;
    f.size = std::filesystem::file_size(where_, ec);
    if (ec) fail("cannot read the file's size: " + ec.message());
    return f;
  }

  static std::uint64_t little_endian(const unsigned char* p, std::size_t n) {
    std::uint64_t v = 0;
    for (std::size_t i = n; i-- > 0;) v = v << 8 | p[i];
    return v;
  }

  // The objects (index -> size) of the global heap collection at `at`: "GCOL", version 1, three
  // reserved bytes, the collection's size, then objects of a 2-byte index, 2-byte reference
  // count, 4 reserved bytes, a size, and the data padded to 8 bytes; index 0 is the free space.
  // InputError for a collection that leaves the file or an object that leaves the collection.
  std::map<std::uint64_t, std::uint64_t> heap_objects(const FileBytes& file, const std::string& path,
                                                      std::uint64_t at) const {
    const std::size_t head = 8 + file.sizeof_size;
    const auto bad = [&](const std::string& what) {
      fail(fmt::format("dataset {}: the global heap collection at {} {}", path, at, what));
    };
    if (at > file.size || file.size - at < head) bad("lies past the end of the file");
    const std::vector<unsigned char> top = file.read(at, head);
    if (std::memcmp(top.data(), "GCOL", 4) != 0 || top[4] != 1) bad("has no collection signature");
    const std::uint64_t size = little_endian(top.data() + 8, file.sizeof_size);
    if (size < head || size > file.size - at) bad(fmt::format("has a size of {} bytes", size));
    const std::vector<unsigned char> c = file.read(at, static_cast<std::size_t>(size));
    std::map<std::uint64_t, std::uint64_t> objects;
    for (std::uint64_t p = head; size - p >= head;) {
      const std::uint64_t index = little_endian(c.data() + p, 2);
      const std::uint64_t n = little_endian(c.data() + p + 8, file.sizeof_size);
      if (n > size) bad(fmt::format("holds an object of {} bytes", n));
      // The free space (index 0) counts its own header and is not padded.
      if (index == 0 && n < head) bad(fmt::format("has a free space of {} bytes, less than its header", n));
      const std::uint64_t need = index == 0 ? n : head + ((n + 7) / 8) * 8;
      if (need > size - p) bad(fmt::format("holds object {} ({} bytes) that runs past its end", index, n));
      if (index != 0) objects[index] = n;
      p += need;
    }
    return objects;
  }

  // Variable-length strings (what we write) and fixed-length ones (what other tools may write).
  template <class ReadFn>
  std::vector<std::string> read_strings(const std::string& what, hid_t file_type, hid_t space,
                                        std::size_t count, ReadFn read) const {
    if (file_type < 0 || H5Tget_class(file_type) != H5T_STRING) fail(what + " does not hold strings");
    std::vector<std::string> out;
    out.reserve(count);
    if (count == 0) return out;
    Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_cset(mem.get(), H5Tget_cset(file_type));
    if (H5Tis_variable_str(file_type) > 0) {
      H5Tset_size(mem.get(), H5T_VARIABLE);
      std::vector<char*> ptrs(count, nullptr);
      if (read(mem.get(), ptrs.data()) < 0) fail(fmt::format("cannot read {} ({})", what, hdf5_reason()));
      for (char* p : ptrs) out.emplace_back(p != nullptr ? p : "");
      H5Dvlen_reclaim(mem.get(), space, H5P_DEFAULT, ptrs.data());
      return out;
    }
    const std::size_t size = H5Tget_size(file_type);
    if (size == 0) fail(what + " has a zero string size");
    H5Tset_size(mem.get(), size);
    H5Tset_strpad(mem.get(), H5T_STR_NULLPAD);
    std::vector<char> buf(size * count, '\0');
    if (read(mem.get(), buf.data()) < 0) fail(fmt::format("cannot read {} ({})", what, hdf5_reason()));
    const bool space_padded = H5Tget_strpad(file_type) == H5T_STR_SPACEPAD;
    for (std::size_t k = 0; k < count; ++k) {
      std::string s(buf.data() + k * size, size);
      if (const auto nul = s.find('\0'); nul != std::string::npos) s.resize(nul);
      if (space_padded)
        while (!s.empty() && s.back() == ' ') s.pop_back();
      out.push_back(std::move(s));
    }
    return out;
  }

  std::string where_;
  hid_t file_;
};

// Creation order when the file tracks it (ours do), name order otherwise.
H5_index_t iteration_index_for_links(hid_t group) {
  Hid gcpl(H5Gget_create_plist(group), H5Pclose);
  unsigned flags = 0;
  if (gcpl.valid() && H5Pget_link_creation_order(gcpl.get(), &flags) >= 0 && (flags & H5P_CRT_ORDER_TRACKED))
    return H5_INDEX_CRT_ORDER;
  return H5_INDEX_NAME;
}

H5_index_t iteration_index_for_attributes(hid_t object) {
  Hid ocpl(H5Gget_create_plist(object), H5Pclose);
  unsigned flags = 0;
  if (ocpl.valid() && H5Pget_attr_creation_order(ocpl.get(), &flags) >= 0 && (flags & H5P_CRT_ORDER_TRACKED))
    return H5_INDEX_CRT_ORDER;
  return H5_INDEX_NAME;
}

std::int32_t narrow_index(std::int64_t v, const H5Reader& r, const char* dataset, std::size_t entry) {
  if (v < std::numeric_limits<std::int32_t>::min() || v > std::numeric_limits<std::int32_t>::max())
    r.fail(fmt::format("dataset {}: entry {} = {} does not fit a 32-bit index", dataset, entry, v));
  return static_cast<std::int32_t>(v);
}

MeshData read_h5_file(const std::string& where, hid_t file) {
  const H5Reader r(where, file);
  MeshData data;
  Mesh& m = data.mesh;

  Hid root(H5Gopen2(file, "/", H5P_DEFAULT), H5Gclose);
  if (!root.valid()) r.fail("cannot open the root group (" + hdf5_reason() + ")");
  if (H5Aexists(root.get(), kVersionAttribute) <= 0)
    r.fail(fmt::format("not a hymesh mesh file (no '{}' attribute on the root group)", kVersionAttribute));
  const std::int64_t version = r.int_attribute(root.get(), kVersionAttribute);
  if (version < 1 || version > kFormatVersion)
    r.fail(fmt::format("format version {} is not one this build reads (it reads 1 to {}; a newer "
                       "hymesh wrote this file?)",
                       version, kFormatVersion));

  std::size_t np = 0;
  const auto xy = r.numeric<double>("/mesh/points", H5T_FLOAT, H5T_NATIVE_DOUBLE, 2, np);
  if (np == 0) r.fail("dataset /mesh/points is empty");
  m.points.resize(np);
  for (std::size_t p = 0; p < np; ++p) {
    m.points[p] = {xy[2 * p], xy[2 * p + 1]};
    if (!std::isfinite(xy[2 * p]) || !std::isfinite(xy[2 * p + 1]))
      r.fail(fmt::format("dataset /mesh/points: point {} has a non-finite coordinate", p));
  }

  std::size_t noff = 0;
  const auto offsets = r.integers("/mesh/cell_offsets", 0, noff);
  if (noff < 2) r.fail("dataset /mesh/cell_offsets: no cells");
  std::size_t nnodes = 0;
  const auto nodes = r.integers("/mesh/cell_nodes", 0, nnodes);
  if (offsets.front() != 0) r.fail(fmt::format("dataset /mesh/cell_offsets starts at {}, not 0", offsets.front()));
  for (std::size_t c = 0; c + 1 < noff; ++c)
    if (offsets[c + 1] - offsets[c] < 3)
      r.fail(fmt::format("dataset /mesh/cell_offsets: cell {} has {} nodes (at least 3 needed)", c,
                         offsets[c + 1] - offsets[c]));
  if (offsets.back() != static_cast<std::int64_t>(nnodes))
    r.fail(fmt::format("dataset /mesh/cell_offsets ends at {} but /mesh/cell_nodes has {} entries",
                       offsets.back(), nnodes));
  m.cell_offsets.resize(noff);
  for (std::size_t k = 0; k < noff; ++k) m.cell_offsets[k] = narrow_index(offsets[k], r, "/mesh/cell_offsets", k);
  m.cell_nodes.resize(nnodes);
  for (std::size_t k = 0; k < nnodes; ++k) {
    if (nodes[k] < 0 || nodes[k] >= static_cast<std::int64_t>(np))
      r.fail(fmt::format("dataset /mesh/cell_nodes: entry {} = {} is not a point (there are {})", k,
                         nodes[k], np));
    m.cell_nodes[k] = static_cast<Index>(nodes[k]);
  }
  const std::size_t nc = noff - 1;

  std::size_t nreg = 0;
  const auto region = r.integers("/mesh/cell_region", 0, nreg);
  if (nreg != nc) r.fail(fmt::format("dataset /mesh/cell_region has {} entries for {} cells", nreg, nc));
  m.cell_region.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    if (region[c] < 0 || region[c] >= kNumRegions)
      r.fail(fmt::format("dataset /mesh/cell_region: cell {} has unknown region code {}", c, region[c]));
    m.cell_region[c] = static_cast<Region>(region[c]);
  }

  m.markers = r.string_dataset("/mesh/markers");
  std::size_t nedges = 0;
  const auto edges = r.integers("/mesh/boundary", 3, nedges);
  m.boundary.resize(nedges);
  for (std::size_t e = 0; e < nedges; ++e) {
    const std::int64_t a = edges[3 * e], b = edges[3 * e + 1], marker = edges[3 * e + 2];
    if (a < 0 || a >= static_cast<std::int64_t>(np) || b < 0 || b >= static_cast<std::int64_t>(np))
      r.fail(fmt::format("dataset /mesh/boundary: edge {} joins {} and {} (there are {} points)", e, a, b, np));
    if (marker < kNoMarker || marker >= static_cast<std::int64_t>(m.markers.size()))
      r.fail(fmt::format("dataset /mesh/boundary: edge {} has marker id {} ({} markers)", e, marker,
                         m.markers.size()));
    m.boundary[e] = {static_cast<Index>(a), static_cast<Index>(b), static_cast<int>(marker)};
  }

  if (r.exists("/fields")) {
    Hid group(H5Gopen2(file, "/fields", H5P_DEFAULT), H5Gclose);
    if (!group.valid()) r.fail("/fields is not a group (" + hdf5_reason() + ")");
    std::vector<std::string> names;
    if (H5Literate(group.get(), iteration_index_for_links(group.get()), H5_ITER_INC, nullptr, collect_link_name,
                   &names) < 0)
      r.fail("cannot list the group /fields (" + hdf5_reason() + ")");
    for (const std::string& name : names) {
      const std::string path = "/fields/" + name;
      const Hid set = r.open_dataset(path);
      const auto dims = r.shape(set.get(), path);
      if (dims.size() != 2 || dims[0] != nc || dims[1] < 1)
        r.fail(fmt::format("dataset {} has shape {}; expected [{}][components]", path, H5Reader::shape_text(dims),
                           nc));
      std::size_t rows = 0;
      CellField f;
      f.name = name;
      f.components = static_cast<int>(dims[1]);
      f.values = r.numeric<double>(path, H5T_FLOAT, H5T_NATIVE_DOUBLE, static_cast<std::size_t>(dims[1]), rows);
      data.fields.push_back(std::move(f));
    }
  }

  std::vector<std::string> keys;
  if (H5Aiterate2(root.get(), iteration_index_for_attributes(root.get()), H5_ITER_INC, nullptr,
                  collect_attribute_name, &keys) < 0)
    r.fail("cannot list the root attributes (" + hdf5_reason() + ")");
  for (const std::string& key : keys) {
    if (key == kVersionAttribute) continue;
    data.metadata.emplace_back(key, r.string_attribute(root.get(), key));
  }
  return data;
}

// The version of the file's superblock, read before HDF5 sees the file. HDF5 looks for the
// superblock at offset 0, 512, 1024, 2048... (after a user block); InputError when there is none.
int superblock_version(const std::string& where) {
  static constexpr std::array<unsigned char, 8> kSignature = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  std::ifstream in(where, std::ios::binary);
  if (!in) throw InputError(where, fmt::format("cannot open for reading: {}", std::strerror(errno)));
  std::array<unsigned char, 9> head{};
  for (std::streamoff at = 0;; at = at == 0 ? 512 : 2 * at) {
    in.seekg(at);
    if (!in.read(reinterpret_cast<char*>(head.data()), head.size()))
      throw InputError(where, "not an HDF5 file (no HDF5 signature)");
    if (std::equal(kSignature.begin(), kSignature.end(), head.begin())) return head[8];
  }
}

// The .h5 a sidecar refers to: the file part of its reference to /mesh/points.
std::filesystem::path h5_of_sidecar(const std::filesystem::path& xdmf) {
  std::ifstream in(xdmf, std::ios::binary);
  if (!in) throw InputError(xdmf.string(), "cannot open");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find(":/mesh/points");
  if (at == std::string::npos)
    throw InputError(xdmf.string(), "not a hymesh XDMF sidecar (no reference to /mesh/points)");
  auto start = at;
  while (start > 0 && text[start - 1] != '>' && text[start - 1] != '\n' && text[start - 1] != ' ') --start;
  std::string name = text.substr(start, at - start);
  for (const auto& [entity, ch] : {std::pair<std::string_view, char>{"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'},
                                   {"&quot;", '"'}, {"&apos;", '\''}})
    for (auto pos = name.find(entity); pos != std::string::npos; pos = name.find(entity, pos + 1))
      name.replace(pos, entity.size(), 1, ch);
  if (name.empty()) throw InputError(xdmf.string(), "the reference to /mesh/points names no file");
  return xdmf.parent_path() / name;
}

}  // namespace

void write_hdf5(const std::filesystem::path& path, const MeshData& data) {
  const auto [h5_path, xdmf_path] = file_pair(path);
  const std::string where = h5_path.string();
  io_detail::check_structure(data, where);
  check_names(data, h5_path, where);
  // Said plainly here; HDF5's own message would name the temporary file and its open flags.
  std::error_code ec;
  if (const auto folder = h5_path.parent_path(); !folder.empty() && !std::filesystem::is_directory(folder, ec))
    throw InputError(where, fmt::format("cannot write: the folder {} does not exist", folder.string()));

  AtomicPath h5_out(h5_path);
  AtomicPath xdmf_out(xdmf_path);
  {
    const QuietHdf5Errors quiet;
    write_h5_file(h5_out.temp(), data, where);
  }
  {
    const std::string text = xdmf_text(data, h5_path.filename().string());
    std::ofstream os(xdmf_out.temp(), std::ios::binary);
    if (!os) throw InputError(xdmf_path.string(), "cannot open for writing");
    os.write(text.data(), static_cast<std::streamsize>(text.size()));
    os.close();
    if (!os) throw InputError(xdmf_path.string(), "write failed");
  }
  // The sidecar names the final h5, so the h5 goes into place first.
  h5_out.commit();
  xdmf_out.commit();
}

MeshData read_hdf5(const std::filesystem::path& path) {
  const auto ext = path.extension();
  const bool sidecar = ext == ".xdmf" || ext == ".xmf";
  const std::filesystem::path h5 = sidecar ? h5_of_sidecar(path) : path;
  const std::string where = h5.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(h5, ec))
    throw InputError(where, sidecar ? fmt::format("no such file (the XDMF sidecar {} refers to it)", path.string())
                                    : std::string("no such file"));
  // HDF5 1.10 trusts the metadata of the older formats (superblock 0 and 1, which carry no
  // checksums): on a damaged file it can read through a null pointer instead of failing
  // (tests/fuzz/regressions/hdf5/crash-*). With checksums it refuses the damage first.
  if (const int version = superblock_version(where); version < 2)
    throw InputError(where, fmt::format("HDF5 superblock version {}: the file's metadata has no checksums, "
                                        "so HDF5 cannot tell a damaged file from a good one (hymesh writes version "
                                        "2, the HDF5 1.8 format; `h5repack -L IN OUT` rewrites a file so)",
                                        version));
  const QuietHdf5Errors quiet;
  // Strong close: when the file closes, everything still open in it closes too.
  Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.valid() || H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG) < 0)
    throw InputError(where, "HDF5 cannot make file-access properties: " + hdf5_reason());
  Hid file(H5Fopen(where.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
  if (!file.valid()) throw InputError(where, "not a readable HDF5 file: " + hdf5_reason());
  return read_h5_file(where, file.get());
}

}  // namespace hymesh
