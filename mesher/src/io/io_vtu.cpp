// VTK XML UnstructuredGrid (.vtu) writer. Points get z = 0; every cell keeps its own shape:
// VTK_TRIANGLE (5), VTK_QUAD (9) or VTK_POLYGON (7) for anything larger, so a voxel with hanging
// mid-edge nodes stays one cell. Offsets are end indices into the connectivity, as VTK XML wants.
// Cell data: "region" (0 background, 1 viscous, 2 stitch) and every field with its
// NumberOfComponents.
//
// Arrays are inline base64 binary (format="binary"): exact (10.7 characters per double), and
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

// Base64 (RFC 4648, with padding) of a byte sequence fed in pieces, so the byte-count header
// and the values form one stream. One line per array: VTK's base64 reader seeks by counting four
// characters per three bytes from the start of the data, so a line break inside would shift
// every value after it.
class Base64Writer {
public:
  explicit Base64Writer(fmt::memory_buffer& out) : out_(out) {}
  void add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    std::size_t k = 0;
    while (npending_ != 0 && k < size) {  // complete a group left by the previous piece
      pending_[npending_++] = bytes[k++];
      if (npending_ == 3) {
        char quad[4];
        encode(pending_.data(), 3, quad);
        out_.append(quad, quad + 4);
        npending_ = 0;
      }
    }
    // Whole groups go through a local chunk: appending four characters at a time to the
    // buffer costs a capacity check each.
    std::array<char, 4096> chunk{};
    std::size_t used = 0;
    for (; k + 3 <= size; k += 3) {
      encode(bytes + k, 3, chunk.data() + used);
      if ((used += 4) == chunk.size()) {
        out_.append(chunk.data(), chunk.data() + used);
        used = 0;
      }
    }
    if (used != 0) out_.append(chunk.data(), chunk.data() + used);
    for (; k < size; ++k) pending_[npending_++] = bytes[k];
  }
  template <class T>
  void add_values(const T* values, std::size_t count) {
    add(values, count * sizeof(T));
  }
  void finish() {
    if (npending_ > 0) {
      char quad[4];
      encode(pending_.data(), npending_, quad);
      out_.append(quad, quad + 4);
      npending_ = 0;
    }
    out_.push_back('\n');
  }

private:
  // Four characters for n = 1..3 bytes, padded with '='.
  static void encode(const unsigned char* in, int n, char* out) {
    static constexpr char kAlphabet[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const unsigned v = (unsigned(in[0]) << 16) | (n > 1 ? unsigned(in[1]) << 8 : 0u) | (n > 2 ? in[2] : 0u);
    out[0] = kAlphabet[(v >> 18) & 63];
    out[1] = kAlphabet[(v >> 12) & 63];
    out[2] = n > 1 ? kAlphabet[(v >> 6) & 63] : '=';
    out[3] = n > 2 ? kAlphabet[v & 63] : '=';
  }
  fmt::memory_buffer& out_;
  std::array<unsigned char, 3> pending_{};
  int npending_ = 0;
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
  const std::uint64_t bytes = count * sizeof(T);
  out.reserve(out.size() + (bytes + 8) / 3 * 4 + 256);
  Base64Writer b64(out);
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
  {
    std::vector<double> xyz;
    xyz.reserve(3 * npoints);
    for (const Vec2& p : m.points) xyz.insert(xyz.end(), {p.x, p.y, 0.0});
    data_array<double>(out, "Float64", "Points", 3, xyz.size(),
                       [&](Base64Writer& b) { b.add_values(xyz.data(), xyz.size()); });
  }
  fmt::format_to(it, "      </Points>\n      <Cells>\n");
  data_array<Index>(out, "Int32", "connectivity", 1, m.cell_nodes.size(),
                    [&](Base64Writer& b) { b.add_values(m.cell_nodes.data(), m.cell_nodes.size()); });
  // cell_offsets[c + 1] is where cell c ends: exactly VTK's offset convention.
  data_array<Index>(out, "Int32", "offsets", 1, ncells,
                    [&](Base64Writer& b) { b.add_values(m.cell_offsets.data() + 1, ncells); });
  {
    std::vector<std::uint8_t> types(ncells);
    for (Index c = 0; c < nc; ++c) types[c] = vtk_type(m.cell_size(c));
    data_array<std::uint8_t>(out, "UInt8", "types", 1, ncells,
                             [&](Base64Writer& b) { b.add_values(types.data(), ncells); });
  }
  fmt::format_to(it, "      </Cells>\n      <CellData Scalars=\"region\">\n");
  {
    std::vector<std::int32_t> region(ncells);
    for (std::size_t c = 0; c < ncells; ++c) region[c] = static_cast<std::int32_t>(m.cell_region[c]);
    data_array<std::int32_t>(out, "Int32", "region", 1, ncells,
                             [&](Base64Writer& b) { b.add_values(region.data(), ncells); });
  }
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
