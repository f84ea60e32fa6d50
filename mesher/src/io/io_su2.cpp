// SU2 native mesh format (.su2), 2D, single zone:
//   NDIME= 2
//   NELEM= n      then n lines "type node node ... [element index]", type 5 triangle, 9 quad
//   NPOIN= n      then n lines "x y [point index]"
//   NMARK= m      then per marker: MARKER_TAG= name, MARKER_ELEMS= k, k lines "3 a b"
// Node ids are 0-based. '%' starts a comment. SU2 has no polygon type, so polygons are split into
// triangles on export; it has no regions or cell fields either, so those are not written.
#include <fmt/format.h>

#include "hymesh/atomic_file.hpp"
#include "hymesh/io.hpp"
#include "io_common.hpp"
#include "core/cell_split.hpp"

namespace hymesh {

namespace {

using io_detail::parse_int;
using io_detail::TextReader;

constexpr int kSu2Line = 3;
constexpr int kSu2Triangle = 5;
constexpr int kSu2Quad = 9;

struct Keyword {
  std::string_view key;
  std::string_view value;
};

// "KEY= value" (blanks allowed around '='), or nullopt for a line that is not a keyword line.
std::optional<Keyword> keyword_of(std::string_view line) {
  const auto eq = line.find('=');
  if (eq == std::string_view::npos) return std::nullopt;
  return Keyword{io_detail::trim(line.substr(0, eq)), io_detail::trim(line.substr(eq + 1))};
}

// Where an element or point was read, for checks that can only run once NPOIN is known.
struct Su2Reader {
  TextReader in;
  MeshData data;
  std::vector<long> cell_line;
  std::vector<long> edge_line;
  long npoin = -1;
  long ndime_line = 0, nelem_line = 0, npoin_line = 0, nmark_line = 0;

  explicit Su2Reader(const std::filesystem::path& path) : in(path, '%') {}

  long count_value(const Keyword& kw, std::string_view name) {
    std::vector<std::string_view> t;
    io_detail::split_blanks(kw.value, t);
    // "NPOIN= n m" (points, of which m owned by this rank) appears in partitioned SU2 files.
    if (t.empty() || t.size() > (name == "NPOIN" ? 2u : 1u))
      in.fail(fmt::format("{}= needs one count, found '{}'", name, kw.value));
    const long n = parse_int<long>(in, t[0], fmt::format("{} count", name));
    if (n < 0) in.fail(fmt::format("{}= {} is negative", name, n));
    if (n > std::numeric_limits<Index>::max() / 4) in.fail(fmt::format("{}= {} is too large", name, n));
    return n;
  }

  // Moves to the next data line of a section of `count` items; fails on end of file or on a
  // keyword line (the count said more than the section holds).
  void next_data_line(std::string_view section, long header_line, long k, long count) {
    if (!in.next_line())
      in.fail_truncated(fmt::format("{}= at line {} announced {} entries, the file ends after {}",
                                    section, header_line, count, k));
    if (keyword_of(in.text()))
      in.fail(fmt::format("{}= at line {} announced {} entries, found '{}' after {}", section,
                          header_line, count, in.text(), k));
  }

  void read_elements(long count) {
    Mesh& m = data.mesh;
    const std::size_t room = io_detail::reserve_count(in, count);
    m.cell_offsets.reserve(room + 1);
    m.cell_nodes.reserve(room * 3);
    m.cell_region.reserve(room);
    cell_line.reserve(room);
    for (long k = 0; k < count; ++k) {
      next_data_line("NELEM", nelem_line, k, count);
      const auto& t = in.tokens();
      const int type = parse_int<int>(in, t[0], "element type");
      std::size_t nn = 0;
      if (type == kSu2Triangle) nn = 3;
      else if (type == kSu2Quad) nn = 4;
      else if (type == kSu2Line)
        in.fail("line element (type 3) among the cells: lines belong in MARKER_ELEMS");
      else if (type == 10 || type == 12 || type == 13 || type == 14)
        in.fail(fmt::format("3D element type {} in a 2D mesh", type));
      else
        in.fail(fmt::format("unknown element type code {} (expected 5 triangle or 9 quadrilateral)", type));
      if (t.size() != nn + 1 && t.size() != nn + 2)
        in.fail(fmt::format("element of type {} needs {} node ids (and optionally its index), found {} "
                            "values after the type",
                            type, nn, t.size() - 1));
      for (std::size_t i = 1; i <= nn; ++i) {
        const long v = parse_int<long>(in, t[i], "node id");
        if (v < 0) in.fail(fmt::format("node id {} is negative", v));
        if (v > std::numeric_limits<Index>::max()) in.fail(fmt::format("node id {} is too large", v));
        m.cell_nodes.push_back(static_cast<Index>(v));
      }
      if (t.size() == nn + 2) (void)parse_int<long>(in, t[nn + 1], "element index");
      m.cell_offsets.push_back(static_cast<Index>(m.cell_nodes.size()));
      m.cell_region.push_back(Region::background);
      cell_line.push_back(in.line());
    }
  }

  void read_points(long count) {
    auto& pts = data.mesh.points;
    pts.reserve(io_detail::reserve_count(in, count));
    for (long k = 0; k < count; ++k) {
      next_data_line("NPOIN", npoin_line, k, count);
      const auto& t = in.tokens();
      if (t.size() != 2 && t.size() != 3)
        in.fail(fmt::format("point needs 'x y' and optionally its index, found {} values", t.size()));
      const double x = io_detail::parse_real(in, t[0], "x coordinate");
      const double y = io_detail::parse_real(in, t[1], "y coordinate");
      if (t.size() == 3) (void)parse_int<long>(in, t[2], "point index");
      pts.push_back({x, y});
    }
  }

  void read_markers(long count) {
    Mesh& m = data.mesh;
    for (long k = 0; k < count; ++k) {
      if (!in.next_line())
        in.fail_truncated(fmt::format("NMARK= at line {} announced {} markers, the file ends after {}",
                                      nmark_line, count, k));
      auto tag = keyword_of(in.text());
      if (!tag || tag->key != "MARKER_TAG")
        in.fail(fmt::format("expected MARKER_TAG= for marker {} of {} announced at line {}, found '{}'",
                            k + 1, count, nmark_line, in.text()));
      if (tag->value.empty()) in.fail("MARKER_TAG= has no name");
      const std::string name(tag->value);
      if (!in.next_line()) in.fail_truncated(fmt::format("MARKER_ELEMS= for marker '{}'", name));
      auto elems = keyword_of(in.text());
      if (!elems || elems->key != "MARKER_ELEMS")
        in.fail(fmt::format("expected MARKER_ELEMS= for marker '{}', found '{}'", name, in.text()));
      const long header = in.line();
      const long n = count_value(*elems, "MARKER_ELEMS");
      const int marker = m.marker_id(name);
      for (long e = 0; e < n; ++e) {
        next_data_line("MARKER_ELEMS", header, e, n);
        const auto& t = in.tokens();
        const int type = parse_int<int>(in, t[0], "marker element type");
        if (type != kSu2Line)
          in.fail(fmt::format("marker '{}' has element type {}; a 2D marker holds lines (type 3)", name, type));
        if (t.size() != 3)
          in.fail(fmt::format("line element needs 2 node ids, found {} values after the type", t.size() - 1));
        const long a = parse_int<long>(in, t[1], "node id");
        const long b = parse_int<long>(in, t[2], "node id");
        if (a < 0 || b < 0) in.fail("negative node id");
        if (a > std::numeric_limits<Index>::max() || b > std::numeric_limits<Index>::max())
          in.fail("node id too large");
        if (a == b) in.fail(fmt::format("line element joins node {} to itself", a));
        m.add_boundary_edge(static_cast<Index>(a), static_cast<Index>(b), marker);
        edge_line.push_back(in.line());
      }
    }
  }

  MeshData read() {
    if (in.empty()) throw InputError(in.where(1), "empty file (expected NDIME= 2)");
    bool ndime = false, nelem = false, npoin_seen = false, nmark = false;
    while (in.next_line()) {
      const auto kw = keyword_of(in.text());
      if (!kw)
        in.fail(fmt::format("expected a keyword (NDIME=, NELEM=, NPOIN=, NMARK=), found '{}'; does the "
                            "count of the section above match its entries?",
                            in.text()));
      auto once = [&](bool& seen, std::string_view name) {
        if (seen) in.fail(fmt::format("second {}= section", name));
        seen = true;
      };
      if (kw->key == "NDIME") {
        once(ndime, "NDIME");
        ndime_line = in.line();
        const int d = parse_int<int>(in, kw->value, "NDIME");
        if (d != 2) in.fail(fmt::format("only 2D meshes (NDIME= 2) are supported, found NDIME= {}", d));
      } else if (kw->key == "NELEM") {
        once(nelem, "NELEM");
        nelem_line = in.line();
        read_elements(count_value(*kw, "NELEM"));
      } else if (kw->key == "NPOIN") {
        once(npoin_seen, "NPOIN");
        npoin_line = in.line();
        npoin = count_value(*kw, "NPOIN");
        read_points(npoin);
      } else if (kw->key == "NMARK") {
        once(nmark, "NMARK");
        nmark_line = in.line();
        read_markers(count_value(*kw, "NMARK"));
      } else if (kw->key == "NZONE" || kw->key == "IZONE") {
        if (parse_int<int>(in, kw->value, kw->key) != 1)
          in.fail("multi-zone SU2 meshes are not supported");
      } else if (kw->key == "FFD_NBOX" || kw->key == "FFD_NLEVEL") {
        break;  // free-form deformation boxes for SU2's shape design follow; not mesh data
      } else {
        in.fail(fmt::format("unknown keyword '{}='", kw->key));
      }
    }
    if (!ndime) throw InputError(in.where(1), "no NDIME= line (expected NDIME= 2 first)");
    if (!nelem) throw InputError(in.where(), "no NELEM= section");
    if (!npoin_seen) throw InputError(in.where(), "no NPOIN= section");

    Mesh& m = data.mesh;
    for (Index c = 0; c < m.num_cells(); ++c) {
      const auto nodes = m.cell(c);
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        if (nodes[i] >= npoin)
          throw InputError(in.where(cell_line[c]),
                           fmt::format("element {} references point {} but NPOIN= {} (line {})", c,
                                       nodes[i], npoin, npoin_line));
        for (std::size_t j = 0; j < i; ++j)
          if (nodes[j] == nodes[i])
            throw InputError(in.where(cell_line[c]), fmt::format("element {} repeats node {}", c, nodes[i]));
      }
    }
    for (std::size_t k = 0; k < m.boundary.size(); ++k) {
      const auto& e = m.boundary[k];
      if (e.a >= npoin || e.b >= npoin)
        throw InputError(in.where(edge_line[k]),
                         fmt::format("line element {}-{} references a point beyond NPOIN= {} (line {})",
                                     e.a, e.b, npoin, npoin_line));
    }
    const Index reversed = detail::orient_cells_counter_clockwise(m);
    if (reversed > 0) data.metadata.emplace_back(kMetaReorientedCells, std::to_string(reversed));
    io_detail::orient_boundary_by_cells(m, edge_line, in.file());
    return std::move(data);
  }
};

}  // namespace

MeshData read_su2(const std::filesystem::path& path) { return Su2Reader(path).read(); }

void write_su2(const std::filesystem::path& path, const MeshData& data) {
  io_detail::check_writable(data, path);
  const MeshData split = detail::split_cells_larger_than(data, 4);
  const Mesh& m = split.mesh;
  write_file_atomically(path, [&](std::ostream& os) {
    io_detail::ChunkedWriter w(os);
    w.print("% SU2 mesh written by hymesh: {} cells, {} points, {} markers\n", m.num_cells(),
            m.num_points(), m.markers.size());
    w.print("NDIME= 2\nNELEM= {}\n", m.num_cells());
    for (Index c = 0; c < m.num_cells(); ++c) {
      const auto n = m.cell(c);
      if (n.size() == 3)
        w.print("{}\t{}\t{}\t{}\t{}\n", kSu2Triangle, n[0], n[1], n[2], c);
      else
        w.print("{}\t{}\t{}\t{}\t{}\t{}\n", kSu2Quad, n[0], n[1], n[2], n[3], c);
    }
    // Shortest representation that reads back to the same double: the round trip is exact.
    w.print("NPOIN= {}\n", m.num_points());
    for (Index p = 0; p < m.num_points(); ++p) w.print("\t{}\t{}\t{}\n", m.points[p].x, m.points[p].y, p);
    std::vector<std::vector<Index>> edges_of(m.markers.size());
    for (std::size_t k = 0; k < m.boundary.size(); ++k)
      edges_of[static_cast<std::size_t>(m.boundary[k].marker)].push_back(static_cast<Index>(k));
    w.print("NMARK= {}\n", m.markers.size());
    for (std::size_t mk = 0; mk < m.markers.size(); ++mk) {
      w.print("MARKER_TAG= {}\nMARKER_ELEMS= {}\n", m.markers[mk], edges_of[mk].size());
      for (Index k : edges_of[mk]) w.print("{}\t{}\t{}\n", kSu2Line, m.boundary[k].a, m.boundary[k].b);
    }
    w.flush();
  });
}

}  // namespace hymesh
