// VTK XML UnstructuredGrid (.vtu) writer. Points get z = 0; every cell keeps its own shape:
// VTK_TRIANGLE (5), VTK_QUAD (9) or VTK_POLYGON (7) for anything larger, so a voxel with hanging
// mid-edge nodes stays one cell. Offsets are end indices into the connectivity, as VTK XML wants.
// Cell data: "region" (0 background, 1 viscous, 2 stitch) and every field with its
// NumberOfComponents.
//
// Arrays are inline base64 binary (format="binary"): exact, about half the size of ASCII, and
// NaN/infinity survive (quality metrics that are undefined for a cell type are NaN, and VTK's
// ASCII parser stops at the first "nan"). As VTK's uncompressed binary layout prescribes, each
// array is one base64 stream of a UInt64 byte count followed by the raw values in native byte
// order (declared in byte_order). The text is assembled in one memory buffer.
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <iterator>
#include <ostream>

#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "io_writer_common.hpp"

namespace hymesh {
namespace {

using io_detail::append_xml_escaped;

constexpr std::uint8_t kVtkTriangle = 5;
constexpr std::uint8_t kVtkPolygon = 7;
constexpr std::uint8_t kVtkQuad = 9;
// Base64 characters per line: VTK and meshio ignore the line breaks; editors like them.
constexpr int kBase64Line = 76;

// Base64 (RFC 4648, with padding) of a byte sequence fed in pieces, so the byte-count header
// and the values form one stream.
class Base64Writer {
public:
  explicit Base64Writer(fmt::memory_buffer& out) : out_(out) {}
  void add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    std::size_t k = 0;
    while (npending_ != 0 && k < size) {  // complete a group left by the previous piece
      pending_[npending_++] = bytes[k++];
      if (npending_ == 3) emit(3);
    }
    for (; k + 3 <= size; k += 3) {
      std::memcpy(pending_.data(), bytes + k, 3);
      emit(3);
    }
    for (; k < size; ++k) pending_[npending_++] = bytes[k];
  }
  template <class T>
  void add_values(const T* values, std::size_t count) {
    add(values, count * sizeof(T));
  }
  void finish() {
    if (npending_ > 0) emit(npending_);
    if (on_line_ != 0) out_.push_back('\n');
  }

private:
  void emit(int n) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    if (n < 3) std::fill(pending_.begin() + n, pending_.end(), 0);
    const unsigned v = (unsigned(pending_[0]) << 16) | (unsigned(pending_[1]) << 8) | pending_[2];
    const char quad[4] = {kAlphabet[(v >> 18) & 63], kAlphabet[(v >> 12) & 63],
                          n > 1 ? kAlphabet[(v >> 6) & 63] : '=', n > 2 ? kAlphabet[v & 63] : '='};
    out_.append(quad, quad + 4);
    npending_ = 0;
    if ((on_line_ += 4) >= kBase64Line) {
      out_.push_back('\n');
      on_line_ = 0;
    }
  }
  fmt::memory_buffer& out_;
  std::array<unsigned char, 3> pending_{};
  int npending_ = 0;
  int on_line_ = 0;
};

// One DataArray element: `type` and `count` values of T from `fill(Base64Writer&)`.
template <class T, class Fill>
void data_array(fmt::memory_buffer& out, const char* type, std::string_view name, int components,
                std::size_t count, Fill fill) {
  fmt::format_to(std::back_inserter(out), "        <DataArray type=\"{}\" Name=\"", type);
  append_xml_escaped(out, name);
  fmt::format_to(std::back_inserter(out), "\"");
  if (components > 1) fmt::format_to(std::back_inserter(out), " NumberOfComponents=\"{}\"", components);
  fmt::format_to(std::back_inserter(out), " format=\"binary\">\n");
  Base64Writer b64(out);
  const std::uint64_t bytes = count * sizeof(T);
  b64.add(&bytes, sizeof bytes);
  fill(b64);
  b64.finish();
  fmt::format_to(std::back_inserter(out), "        </DataArray>\n");
}

std::uint8_t vtk_type(Index nodes) {
  return nodes == 3 ? kVtkTriangle : nodes == 4 ? kVtkQuad : kVtkPolygon;
}

}  // namespace

void write_vtu(const std::filesystem::path& path, const MeshData& data) {
  const std::string where = path.string();
  io_detail::check_structure(data, where);
  for (const CellField& f : data.fields)
    if (f.name == "region")
      throw InputError(where, "a cell field may not be named 'region': the region tag is written "
                              "under that name");
  const Mesh& m = data.mesh;
  const Index nc = m.num_cells();
  const auto ncells = static_cast<std::size_t>(nc);
  const auto npoints = m.points.size();

  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  fmt::format_to(it,
                 "<?xml version=\"1.0\"?>\n"
                 "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"{}\" "
                 "header_type=\"UInt64\">\n"
                 "  <UnstructuredGrid>\n"
                 "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n"
                 "      <Points>\n",
                 std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian", npoints, nc);
  data_array<double>(out, "Float64", "Points", 3, 3 * npoints, [&](Base64Writer& b) {
    for (const Vec2& p : m.points) {
      const double xyz[3] = {p.x, p.y, 0.0};
      b.add_values(xyz, 3);
    }
  });
  fmt::format_to(it, "      </Points>\n      <Cells>\n");
  data_array<Index>(out, "Int32", "connectivity", 1, m.cell_nodes.size(),
                    [&](Base64Writer& b) { b.add_values(m.cell_nodes.data(), m.cell_nodes.size()); });
  // cell_offsets[c + 1] is where cell c ends: exactly VTK's offset convention.
  data_array<Index>(out, "Int32", "offsets", 1, ncells,
                    [&](Base64Writer& b) { b.add_values(m.cell_offsets.data() + 1, ncells); });
  data_array<std::uint8_t>(out, "UInt8", "types", 1, ncells, [&](Base64Writer& b) {
    for (Index c = 0; c < nc; ++c) {
      const std::uint8_t t = vtk_type(m.cell_size(c));
      b.add(&t, 1);
    }
  });
  fmt::format_to(it, "      </Cells>\n      <CellData Scalars=\"region\">\n");
  data_array<std::int32_t>(out, "Int32", "region", 1, ncells, [&](Base64Writer& b) {
    for (const Region r : m.cell_region) {
      const auto v = static_cast<std::int32_t>(r);
      b.add(&v, sizeof v);
    }
  });
  for (const CellField& f : data.fields)
    data_array<double>(out, "Float64", f.name, f.components, f.values.size(),
                       [&](Base64Writer& b) { b.add_values(f.values.data(), f.values.size()); });
  fmt::format_to(it,
                 "      </CellData>\n"
                 "    </Piece>\n"
                 "  </UnstructuredGrid>\n"
                 "</VTKFile>\n");

  write_file_atomically(path, [&](std::ostream& os) {
    os.write(out.data(), static_cast<std::streamsize>(out.size()));
  });
}

}  // namespace hymesh
