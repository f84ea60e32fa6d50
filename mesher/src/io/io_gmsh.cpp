// Gmsh MSH 4.1 ASCII (.msh).
//
// Written layout: every boundary marker is a physical curve group (dim 1) with its own curve
// entity; the cells of each region are one surface entity in a physical surface group named after
// the region (background, viscous, stitch), so regions survive a round trip. Node k is written with
// tag k + 1 and cell c with element tag c + 1 (boundary edges follow), and the reader orders nodes
// and cells by tag, so the order survives too. Cell fields go to $ElementData sections with an
// entry for every element in $Elements order, boundary lines included (NaN), because meshio
// assigns the entries to elements by position, not by tag.
//
// Read: files from the gmsh program itself as well: $Entities with bounding boxes, nodes with
// parametric coordinates, point elements (type 15, ignored), surfaces without physical groups
// (region background), curves without physical groups (marker "curve_<entity tag>"), physical
// groups without names (marker "physical_<tag>"), sections we do not use ($Comments, $NodeData,
// $Periodic, ...) skipped, $ElementData entries of line and point elements ignored. Boundary edges
// are turned so the domain is on their left.
#include <algorithm>
#include <fmt/format.h>
#include <map>
#include <numeric>
#include <unordered_map>
#include <unordered_set>

#include "hymesh/atomic_file.hpp"
#include "hymesh/io.hpp"
#include "io_common.hpp"
#include "core/cell_split.hpp"

namespace hymesh {

namespace {

using io_detail::parse_int;
using io_detail::TextReader;

constexpr int kGmshLine = 1;
constexpr int kGmshTriangle = 2;
constexpr int kGmshQuad = 3;
constexpr int kGmshPoint = 15;

// Node count and dimension of the element types we know, or nn = 0 for unsupported ones.
struct ElementKind {
  int nodes = 0;
  int dim = -1;
};
ElementKind element_kind(int type) {
  switch (type) {
    case kGmshLine: return {2, 1};
    case kGmshTriangle: return {3, 2};
    case kGmshQuad: return {4, 2};
    case kGmshPoint: return {1, 0};
    default: return {};
  }
}

struct RawCell {
  long tag;
  Region region;
  long line;
};

struct RawEdge {
  long tag;
  int curve;
  long line;
};

struct RawField {
  std::string name;
  int components = 1;
  long line = 0;
  std::vector<long> tags;  // element tags, one per entry
  std::vector<double> values;
  std::vector<long> lines;
};

class GmshReader {
public:
  explicit GmshReader(const std::filesystem::path& path) : in_(path, '\0') {}

  MeshData read() {
    if (in_.empty()) throw InputError(in_.where(1), "empty file (expected $MeshFormat)");
    bool format = false, nodes = false, elements = false;
    while (in_.next_line()) {
      const std::string_view t = in_.text();
      if (t.empty() || t[0] != '$')
        in_.fail(fmt::format("expected a section such as $Nodes or $Elements, found '{}'; does the "
                             "count of the section above match its entries?",
                             t));
      const std::string name(t.substr(1));
      if (!format && name != "MeshFormat") in_.fail("the file does not start with $MeshFormat");
      if (name == "MeshFormat") {
        if (format) in_.fail("second $MeshFormat section");
        read_format();
        format = true;
      } else if (name == "PhysicalNames") {
        read_physical_names();
      } else if (name == "Entities") {
        read_entities();
      } else if (name == "Nodes") {
        if (nodes) in_.fail("second $Nodes section");
        read_nodes();
        nodes = true;
      } else if (name == "Elements") {
        if (elements) in_.fail("second $Elements section");
        read_elements();
        elements = true;
      } else if (name == "ElementData") {
        read_element_data();
      } else if (name.starts_with("End")) {
        in_.fail(fmt::format("'{}' without its opening section", t));
      } else {
        skip_section(name);
      }
    }
    if (!format) throw InputError(in_.where(1), "no $MeshFormat section");
    if (!nodes) throw InputError(in_.where(), "no $Nodes section");
    if (!elements) throw InputError(in_.where(), "no $Elements section");
    return assemble();
  }

private:
  TextReader in_;
  std::map<std::pair<int, long>, std::string> physical_names_;
  std::unordered_map<long, std::vector<long>> curve_physicals_, surface_physicals_;
  std::vector<long> node_tags_;
  std::vector<long> node_lines_;
  std::vector<Vec2> node_xy_;
  bool have_z_ = false;
  double z0_ = 0.0;
  std::vector<RawCell> cells_;
  std::vector<long> cell_node_tags_;  // 4 slots per cell, -1 in the fourth for triangles
  std::vector<RawEdge> edges_;
  std::vector<long> edge_node_tags_;  // 2 per edge
  std::vector<long> point_tags_;      // point elements, kept only to recognise their data entries
  std::vector<RawField> fields_;

  void expect_end(std::string_view section) {
    if (!in_.next_line()) in_.fail_truncated(fmt::format("$End{}", section));
    if (in_.text() != fmt::format("$End{}", section))
      in_.fail(fmt::format("expected $End{}, found '{}'; does the count of the section match its "
                           "entries?",
                           section, in_.text()));
  }

  // The next line of a section, failing on end of file or on a '$' line that comes early.
  const std::vector<std::string_view>& data_line(std::string_view section, std::string_view what) {
    if (!in_.next_line())
      in_.fail_truncated(fmt::format("{} in ${} (the section is cut off)", what, section));
    if (in_.text()[0] == '$')
      in_.fail(fmt::format("${} ends early: expected {}, found '{}'", section, what, in_.text()));
    return in_.tokens();
  }

  void need_tokens(std::size_t n, std::string_view what) {
    if (in_.tokens().size() != n)
      in_.fail(fmt::format("{}: expected {} values, found {}", what, n, in_.tokens().size()));
  }

  long count(std::string_view token, std::string_view what) {
    const long n = parse_int<long>(in_, token, what);
    if (n < 0) in_.fail(fmt::format("{} is negative ({})", what, n));
    if (n > std::numeric_limits<Index>::max() / 4) in_.fail(fmt::format("{} is too large ({})", what, n));
    return n;
  }

  void read_format() {
    const auto& t = data_line("MeshFormat", "'version file-type data-size'");
    if (t.size() < 3) in_.fail("expected 'version file-type data-size'");
    if (t[0] != "4.1")
      in_.fail(fmt::format("only ASCII MSH 4.1 is supported; this file is MSH version {} (write it "
                           "with gmsh -format msh41)",
                           t[0]));
    if (t[1] != "0")
      in_.fail("only ASCII MSH 4.1 is supported; this file is binary (write it without -bin)");
    expect_end("MeshFormat");
  }

  void read_physical_names() {
    const auto& head = data_line("PhysicalNames", "the number of names");
    need_tokens(1, "$PhysicalNames count");
    const long n = count(head[0], "number of physical names");
    for (long k = 0; k < n; ++k) {
      const auto& t = data_line("PhysicalNames", "'dimension tag \"name\"'");
      if (t.size() < 3) in_.fail("expected 'dimension tag \"name\"'");
      const int dim = parse_int<int>(in_, t[0], "physical group dimension");
      const long tag = parse_int<long>(in_, t[1], "physical group tag");
      const std::string_view text = in_.text();
      const auto open = text.find('"');
      const auto close = text.rfind('"');
      if (open == std::string_view::npos || close == open)
        in_.fail("physical name must be in double quotes");
      physical_names_[{dim, tag}] = std::string(text.substr(open + 1, close - open - 1));
    }
    expect_end("PhysicalNames");
  }

  // "tag [bounding box] numPhysicalTags tags... [numBounding tags...]": the physical tags.
  std::vector<long> entity_physicals(std::size_t coords, std::string_view what) {
    const auto& t = in_.tokens();
    if (t.size() < coords + 2) in_.fail(fmt::format("{} entity line is too short", what));
    const long np = count(t[coords + 1], "number of physical tags");
    if (t.size() < coords + 2 + static_cast<std::size_t>(np))
      in_.fail(fmt::format("{} entity lists {} physical tags but the line ends early", what, np));
    std::vector<long> phys;
    for (long k = 0; k < np; ++k)
      phys.push_back(parse_int<long>(in_, t[coords + 2 + static_cast<std::size_t>(k)], "physical tag"));
    for (std::size_t k = 1; k <= coords; ++k) (void)io_detail::parse_real(in_, t[k], "entity coordinate");
    return phys;
  }

  void read_entities() {
    const auto& head = data_line("Entities", "'numPoints numCurves numSurfaces numVolumes'");
    need_tokens(4, "$Entities counts");
    const long np = count(head[0], "number of point entities");
    const long nc = count(head[1], "number of curve entities");
    const long ns = count(head[2], "number of surface entities");
    const long nv = count(head[3], "number of volume entities");
    for (long k = 0; k < np; ++k) {
      data_line("Entities", "a point entity");
      (void)entity_physicals(3, "point");
    }
    for (long k = 0; k < nc; ++k) {
      const auto& t = data_line("Entities", "a curve entity");
      const long tag = parse_int<long>(in_, t[0], "curve tag");
      curve_physicals_[tag] = entity_physicals(6, "curve");
    }
    for (long k = 0; k < ns; ++k) {
      const auto& t = data_line("Entities", "a surface entity");
      const long tag = parse_int<long>(in_, t[0], "surface tag");
      surface_physicals_[tag] = entity_physicals(6, "surface");
    }
    for (long k = 0; k < nv; ++k) {
      data_line("Entities", "a volume entity");
      (void)entity_physicals(6, "volume");
    }
    expect_end("Entities");
  }

  void read_nodes() {
    const auto& head = data_line("Nodes", "'numEntityBlocks numNodes minNodeTag maxNodeTag'");
    need_tokens(4, "$Nodes header");
    const long blocks = count(head[0], "number of node blocks");
    const long total = count(head[1], "number of nodes");
    const std::size_t room = io_detail::reserve_count(in_, total);
    node_tags_.reserve(room);
    node_xy_.reserve(room);
    node_lines_.reserve(room);
    long seen = 0;
    for (long b = 0; b < blocks; ++b) {
      const auto& t = data_line("Nodes", "a node block header 'dim tag parametric numNodes'");
      need_tokens(4, "node block header");
      const int dim = parse_int<int>(in_, t[0], "entity dimension");
      const int parametric = parse_int<int>(in_, t[2], "parametric flag");
      const long n = count(t[3], "number of nodes in the block");
      if (dim < 0 || dim > 3) in_.fail(fmt::format("entity dimension {} is not 0..3", dim));
      if (parametric != 0 && parametric != 1) in_.fail(fmt::format("parametric flag {} is not 0 or 1", parametric));
      if (seen + n > total)
        in_.fail(fmt::format("node blocks hold more than the {} nodes of the $Nodes header", total));
      seen += n;
      const std::size_t first = node_tags_.size();
      for (long k = 0; k < n; ++k) {
        const auto& tt = data_line("Nodes", "a node tag");
        need_tokens(1, "node tag line");
        const long tag = parse_int<long>(in_, tt[0], "node tag");
        if (tag < 1) in_.fail(fmt::format("node tag {} is not positive", tag));
        node_tags_.push_back(tag);
      }
      // x y z, then one parametric coordinate per dimension of the entity when flagged.
      const std::size_t ncoord = 3 + (parametric ? static_cast<std::size_t>(dim) : 0);
      for (long k = 0; k < n; ++k) {
        const auto& tt = data_line("Nodes", "node coordinates");
        if (tt.size() != ncoord)
          in_.fail(fmt::format("node {} needs {} coordinates, found {}", node_tags_[first + k], ncoord,
                               tt.size()));
        const double x = io_detail::parse_real(in_, tt[0], "x coordinate");
        const double y = io_detail::parse_real(in_, tt[1], "y coordinate");
        const double z = io_detail::parse_real(in_, tt[2], "z coordinate");
        for (std::size_t i = 3; i < ncoord; ++i) (void)io_detail::parse_real(in_, tt[i], "parametric coordinate");
        if (!have_z_) {
          have_z_ = true;
          z0_ = z;
        } else if (z != z0_) {
          in_.fail(fmt::format("node {} has z = {} but earlier nodes z = {}: only planar meshes in a "
                               "plane z = constant are supported",
                               node_tags_[first + k], z, z0_));
        }
        node_xy_.push_back({x, y});
        node_lines_.push_back(in_.line());
      }
    }
    if (seen != total)
      in_.fail(fmt::format("the $Nodes header announced {} nodes, its blocks hold {}", total, seen));
    expect_end("Nodes");
  }

  Region region_of_surface(long tag) const {
    const auto it = surface_physicals_.find(tag);
    if (it == surface_physicals_.end()) return Region::background;
    for (long p : it->second) {
      const auto name = physical_names_.find({2, p});
      if (name == physical_names_.end()) continue;
      if (const auto r = region_from_name(name->second)) return *r;
    }
    return Region::background;
  }

  void read_elements() {
    const auto& head = data_line("Elements", "'numEntityBlocks numElements minTag maxTag'");
    need_tokens(4, "$Elements header");
    const long blocks = count(head[0], "number of element blocks");
    const long total = count(head[1], "number of elements");
    const std::size_t room = io_detail::reserve_count(in_, total);
    cells_.reserve(room);
    cell_node_tags_.reserve(4 * room);
    long seen = 0;
    for (long b = 0; b < blocks; ++b) {
      const auto& t = data_line("Elements", "an element block header 'dim tag type numElements'");
      need_tokens(4, "element block header");
      const int dim = parse_int<int>(in_, t[0], "entity dimension");
      const long entity = parse_int<long>(in_, t[1], "entity tag");
      const int type = parse_int<int>(in_, t[2], "element type");
      const long n = count(t[3], "number of elements in the block");
      const ElementKind kind = element_kind(type);
      if (kind.nodes == 0) {
        if (type == 4 || type == 5 || type == 6 || type == 7)
          in_.fail(fmt::format("3D element type {} in a 2D mesh", type));
        if (type == 8 || type == 9 || type == 10 || type == 16 || (type >= 20 && type <= 28))
          in_.fail(fmt::format("element type {} is of second or higher order; only first-order lines, "
                               "triangles and quadrilaterals are supported (mesh with -order 1)",
                               type));
        in_.fail(fmt::format("unknown element type code {} (expected 1 line, 2 triangle, 3 quadrangle "
                             "or 15 point)",
                             type));
      }
      if (kind.dim != dim)
        in_.fail(fmt::format("element type {} has dimension {} but its block is on a dimension-{} entity",
                             type, kind.dim, dim));
      if (seen + n > total)
        in_.fail(fmt::format("element blocks hold more than the {} elements of the $Elements header", total));
      seen += n;
      const Region region = dim == 2 ? region_of_surface(entity) : Region::background;
      const std::size_t expect = static_cast<std::size_t>(kind.nodes) + 1;
      for (long k = 0; k < n; ++k) {
        const auto& e = data_line("Elements", "an element 'tag node...'");
        if (e.size() != expect)
          in_.fail(fmt::format("element of type {} needs its tag and {} node tags, found {} values", type,
                               kind.nodes, e.size()));
        const long tag = parse_int<long>(in_, e[0], "element tag");
        if (dim == 0) {
          point_tags_.push_back(tag);
          continue;
        }
        long v[4] = {-1, -1, -1, -1};
        for (int i = 0; i < kind.nodes; ++i) {
          v[i] = parse_int<long>(in_, e[static_cast<std::size_t>(i) + 1], "node tag");
          if (v[i] < 1) in_.fail(fmt::format("node tag {} is not positive", v[i]));
        }
        if (dim == 2) {
          cells_.push_back({tag, region, in_.line()});
          cell_node_tags_.insert(cell_node_tags_.end(), v, v + 4);
        } else {
          edges_.push_back({tag, static_cast<int>(entity), in_.line()});
          edge_node_tags_.insert(edge_node_tags_.end(), v, v + 2);
        }
      }
    }
    if (seen != total)
      in_.fail(fmt::format("the $Elements header announced {} elements, its blocks hold {}", total, seen));
    expect_end("Elements");
  }

  void read_element_data() {
    RawField f;
    f.line = in_.line();
    const auto& ns = data_line("ElementData", "the number of string tags");
    need_tokens(1, "number of string tags");
    const long nstr = count(ns[0], "number of string tags");
    for (long k = 0; k < nstr; ++k) {
      data_line("ElementData", "a string tag");
      if (k == 0) {
        std::string_view s = in_.text();
        if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
        f.name = std::string(s);
      }
    }
    if (f.name.empty()) f.name = fmt::format("element_data_line_{}", f.line);
    const auto& nr = data_line("ElementData", "the number of real tags");
    need_tokens(1, "number of real tags");
    const long nreal = count(nr[0], "number of real tags");
    for (long k = 0; k < nreal; ++k) {
      data_line("ElementData", "a real tag");
      need_tokens(1, "real tag");
    }
    const auto& ni = data_line("ElementData", "the number of integer tags");
    need_tokens(1, "number of integer tags");
    const long nint = count(ni[0], "number of integer tags");
    if (nint < 3) in_.fail("element data needs at least 3 integer tags (step, components, count)");
    long entries = 0;
    for (long k = 0; k < nint; ++k) {
      const auto& t = data_line("ElementData", "an integer tag");
      need_tokens(1, "integer tag");
      const long v = parse_int<long>(in_, t[0], "integer tag");
      if (k == 1) {
        if (v < 1 || v > 1000) in_.fail(fmt::format("element data has {} components", v));
        f.components = static_cast<int>(v);
      }
      if (k == 2) entries = count(t[0], "number of element data entries");
    }
    const std::size_t width = 1 + static_cast<std::size_t>(f.components);
    const std::size_t room = io_detail::reserve_count(in_, entries);
    f.tags.reserve(room);
    f.values.reserve(room * (width - 1));
    for (long k = 0; k < entries; ++k) {
      const auto& t = data_line("ElementData", "an entry 'element-tag values...'");
      if (t.size() != width)
        in_.fail(fmt::format("element data entry needs the element tag and {} values, found {} values",
                             f.components, t.size()));
      f.tags.push_back(parse_int<long>(in_, t[0], "element tag"));
      for (std::size_t i = 1; i < width; ++i) {
        // Field values may legitimately be NaN (undefined metrics), unlike coordinates.
        double v = 0.0;
        const auto tok = t[i];
        if (tok == "nan" || tok == "NaN" || tok == "-nan" || tok == "-NaN")
          v = std::numeric_limits<double>::quiet_NaN();
        else if (tok == "inf" || tok == "Inf" || tok == "-inf" || tok == "-Inf")
          v = tok[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
        else
          v = io_detail::parse_real(in_, tok, "element data value");
        f.values.push_back(v);
      }
      f.lines.push_back(in_.line());
    }
    expect_end("ElementData");
    fields_.push_back(std::move(f));
  }

  void skip_section(const std::string& name) {
    const std::string end = "$End" + name;
    const long start = in_.line();
    while (in_.next_line())
      if (in_.text() == end) return;
    throw InputError(in_.where(start), fmt::format("section ${} has no {}", name, end));
  }

  std::string marker_name_of_curve(int curve) const {
    const auto it = curve_physicals_.find(curve);
    if (it == curve_physicals_.end() || it->second.empty()) return fmt::format("curve_{}", curve);
    const long p = it->second.front();
    const auto name = physical_names_.find({1, p});
    return name != physical_names_.end() ? name->second : fmt::format("physical_{}", p);
  }

  // Order of ascending tag; the identity when the tags already ascend (the usual case).
  template <class TagOf>
  static std::vector<std::size_t> order_by_tag(std::size_t n, TagOf tag_of) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    bool sorted = true;
    for (std::size_t i = 1; i < n && sorted; ++i) sorted = tag_of(i - 1) < tag_of(i);
    if (!sorted) std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return tag_of(a) < tag_of(b); });
    return order;
  }

  MeshData assemble() {
    MeshData data;
    Mesh& m = data.mesh;
    // Nodes by tag: points in tag order, and a lookup from tag to index.
    const std::size_t nn = node_tags_.size();
    const auto node_order = order_by_tag(nn, [&](std::size_t i) { return node_tags_[i]; });
    m.points.reserve(nn);
    for (std::size_t i = 0; i < nn; ++i) {
      const std::size_t j = node_order[i];
      if (i > 0 && node_tags_[j] == node_tags_[node_order[i - 1]])
        throw InputError(in_.where(node_lines_[j]), fmt::format("node tag {} appears twice", node_tags_[j]));
      m.points.push_back(node_xy_[j]);
    }
    const long max_tag = nn ? node_tags_[node_order.back()] : 0;
    const bool dense = max_tag <= 2 * static_cast<long>(nn) + 1024;
    std::vector<Index> dense_index(dense ? static_cast<std::size_t>(max_tag) + 1 : 0, -1);
    std::unordered_map<long, Index> sparse_index;
    for (std::size_t i = 0; i < nn; ++i) {
      const long tag = node_tags_[node_order[i]];
      if (dense) dense_index[static_cast<std::size_t>(tag)] = static_cast<Index>(i);
      else sparse_index.emplace(tag, static_cast<Index>(i));
    }
    auto index_of = [&](long tag, long line) -> Index {
      Index v = -1;
      if (dense) {
        if (tag <= max_tag) v = dense_index[static_cast<std::size_t>(tag)];
      } else if (const auto it = sparse_index.find(tag); it != sparse_index.end()) {
        v = it->second;
      }
      if (v < 0) throw InputError(in_.where(line), fmt::format("element references node tag {}, which $Nodes does not define", tag));
      return v;
    };

    // Cells by element tag.
    const auto cell_order = order_by_tag(cells_.size(), [&](std::size_t i) { return cells_[i].tag; });
    m.cell_offsets.reserve(cells_.size() + 1);
    m.cell_nodes.reserve(cell_node_tags_.size());
    m.cell_region.reserve(cells_.size());
    std::unordered_map<long, Index> cell_of_tag;
    cell_of_tag.reserve(fields_.empty() ? 0 : 2 * cells_.size());
    for (std::size_t i = 0; i < cells_.size(); ++i) {
      const std::size_t j = cell_order[i];
      const RawCell& rc = cells_[j];
      if (i > 0 && rc.tag == cells_[cell_order[i - 1]].tag)
        throw InputError(in_.where(rc.line), fmt::format("element tag {} appears twice", rc.tag));
      Index v[4];
      int n = 0;
      for (int k = 0; k < 4; ++k) {
        const long tag = cell_node_tags_[4 * j + static_cast<std::size_t>(k)];
        if (tag < 0) break;
        v[n] = index_of(tag, rc.line);
        for (int q = 0; q < n; ++q)
          if (v[q] == v[n]) throw InputError(in_.where(rc.line), fmt::format("element {} repeats node tag {}", rc.tag, tag));
        ++n;
      }
      m.add_cell(std::span<const Index>(v, static_cast<std::size_t>(n)), rc.region);
      if (!fields_.empty()) cell_of_tag.emplace(rc.tag, static_cast<Index>(i));
    }

    // Markers: named physical curve groups first, in tag order, so that markers without edges and
    // the marker order survive a round trip; then whatever the line elements name.
    for (const auto& [key, name] : physical_names_)
      if (key.first == 1) m.marker_id(name);
    const auto edge_order = order_by_tag(edges_.size(), [&](std::size_t i) { return edges_[i].tag; });
    std::unordered_map<int, int> marker_of_curve;
    std::vector<long> edge_lines;
    edge_lines.reserve(edges_.size());
    for (std::size_t i = 0; i < edges_.size(); ++i) {
      const std::size_t j = edge_order[i];
      const RawEdge& re = edges_[j];
      auto it = marker_of_curve.find(re.curve);
      if (it == marker_of_curve.end()) it = marker_of_curve.emplace(re.curve, m.marker_id(marker_name_of_curve(re.curve))).first;
      const Index a = index_of(edge_node_tags_[2 * j], re.line);
      const Index b = index_of(edge_node_tags_[2 * j + 1], re.line);
      if (a == b) throw InputError(in_.where(re.line), fmt::format("line element {} joins a node to itself", re.tag));
      m.add_boundary_edge(a, b, it->second);
      edge_lines.push_back(re.line);
    }

    // Entries for line and point elements are legitimate (our writer lists every element, as
    // meshio needs; Gmsh views may cover lines) but a cell field has no place for them.
    std::unordered_set<long> non_cell_tags;
    if (!fields_.empty()) {
      non_cell_tags.reserve(2 * (edges_.size() + point_tags_.size()));
      for (const RawEdge& re : edges_) non_cell_tags.insert(re.tag);
      non_cell_tags.insert(point_tags_.begin(), point_tags_.end());
    }
    for (RawField& rf : fields_) {
      CellField f{rf.name, rf.components, {}};
      const auto k = static_cast<std::size_t>(rf.components);
      // Cells the section does not list have no value: NaN, as in Gmsh's own views.
      f.values.assign(cells_.size() * k, std::numeric_limits<double>::quiet_NaN());
      for (std::size_t e = 0; e < rf.tags.size(); ++e) {
        const auto it = cell_of_tag.find(rf.tags[e]);
        if (it == cell_of_tag.end()) {
          if (non_cell_tags.count(rf.tags[e])) continue;
          throw InputError(in_.where(rf.lines[e]),
                           fmt::format("element data for element {}, which $Elements does not define", rf.tags[e]));
        }
        std::copy_n(rf.values.begin() + static_cast<std::ptrdiff_t>(e * k), k,
                    f.values.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(it->second) * k));
      }
      // A later section of the same name (a later time step) replaces the earlier one.
      auto same = std::find_if(data.fields.begin(), data.fields.end(), [&](const CellField& g) { return g.name == f.name; });
      if (same != data.fields.end()) *same = std::move(f);
      else data.fields.push_back(std::move(f));
    }

    const Index reversed = detail::orient_cells_counter_clockwise(m);
    if (reversed > 0) data.metadata.emplace_back(kMetaReorientedCells, std::to_string(reversed));
    io_detail::orient_boundary_by_cells(m, edge_lines, in_.file());
    return data;
  }
};

struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty = true;
  void add(Vec2 p) {
    if (empty) {
      x0 = x1 = p.x;
      y0 = y1 = p.y;
      empty = false;
      return;
    }
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
};

}  // namespace

MeshData read_gmsh(const std::filesystem::path& path) { return GmshReader(path).read(); }

void write_gmsh(const std::filesystem::path& path, const MeshData& data) {
  io_detail::check_writable(data, path);
  const MeshData split = detail::split_cells_larger_than(data, 4);
  const Mesh& m = split.mesh;
  const std::size_t nmark = m.markers.size();

  // Regions present, each a surface entity with a physical group after the markers' tags.
  std::array<std::vector<Index>, kNumRegions> cells_of{};
  for (Index c = 0; c < m.num_cells(); ++c) cells_of[static_cast<std::size_t>(m.cell_region[c])].push_back(c);
  std::vector<int> regions;
  for (int r = 0; r < kNumRegions; ++r)
    if (!cells_of[static_cast<std::size_t>(r)].empty()) regions.push_back(r);
  std::vector<std::vector<Index>> edges_of(nmark);
  for (std::size_t k = 0; k < m.boundary.size(); ++k)
    edges_of[static_cast<std::size_t>(m.boundary[k].marker)].push_back(static_cast<Index>(k));

  write_file_atomically(path, [&](std::ostream& os) {
    io_detail::ChunkedWriter w(os);
    w.print("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
    w.print("$PhysicalNames\n{}\n", nmark + regions.size());
    for (std::size_t k = 0; k < nmark; ++k) w.print("1 {} \"{}\"\n", k + 1, m.markers[k]);
    for (std::size_t i = 0; i < regions.size(); ++i)
      w.print("2 {} \"{}\"\n", nmark + 1 + i, region_name(static_cast<Region>(regions[i])));
    w.print("$EndPhysicalNames\n");

    w.print("$Entities\n0 {} {} 0\n", nmark, regions.size());
    for (std::size_t k = 0; k < nmark; ++k) {
      Box box;
      for (Index e : edges_of[k]) {
        box.add(m.points[m.boundary[e].a]);
        box.add(m.points[m.boundary[e].b]);
      }
      w.print("{} {} {} 0 {} {} 0 1 {} 0\n", k + 1, box.x0, box.y0, box.x1, box.y1, k + 1);
    }
    for (std::size_t i = 0; i < regions.size(); ++i) {
      Box box;
      for (Index c : cells_of[static_cast<std::size_t>(regions[i])])
        for (Index v : m.cell(c)) box.add(m.points[v]);
      w.print("{} {} {} 0 {} {} 0 1 {} 0\n", i + 1, box.x0, box.y0, box.x1, box.y1, nmark + 1 + i);
    }
    w.print("$EndEntities\n");

    // All nodes in one block of the first surface: Gmsh resolves element nodes by tag.
    const Index np = m.num_points();
    w.print("$Nodes\n1 {} {} {}\n2 1 0 {}\n", np, np > 0 ? 1 : 0, np, np);
    for (Index p = 0; p < np; ++p) w.print("{}\n", p + 1);
    // Shortest representation that reads back to the same double: the round trip is exact.
    for (Index p = 0; p < np; ++p) w.print("{} {} 0\n", m.points[p].x, m.points[p].y);
    w.print("$EndNodes\n");

    const Index nc = m.num_cells();
    const auto nb = static_cast<Index>(m.boundary.size());
    std::size_t blocks = 0;
    for (int r : regions) {
      bool tri = false, quad = false;
      for (Index c : cells_of[static_cast<std::size_t>(r)]) (m.cell_size(c) == 3 ? tri : quad) = true;
      blocks += static_cast<std::size_t>(tri) + static_cast<std::size_t>(quad);
    }
    for (const auto& e : edges_of) blocks += e.empty() ? 0 : 1;
    // Element tags in the order $Elements lists them (cells by region and size, then boundary
    // edges by marker), for $ElementData below.
    std::vector<Index> file_order;
    file_order.reserve(static_cast<std::size_t>(nc + nb));
    w.print("$Elements\n{} {} {} {}\n", blocks, nc + nb, nc + nb > 0 ? 1 : 0, nc + nb);
    for (std::size_t i = 0; i < regions.size(); ++i) {
      const auto& cells = cells_of[static_cast<std::size_t>(regions[i])];
      for (const Index size : {3, 4}) {
        const auto count = std::count_if(cells.begin(), cells.end(), [&](Index c) { return m.cell_size(c) == size; });
        if (count == 0) continue;
        w.print("2 {} {} {}\n", i + 1, size == 3 ? kGmshTriangle : kGmshQuad, count);
        for (Index c : cells) {
          if (m.cell_size(c) != size) continue;
          const auto n = m.cell(c);
          if (size == 3) w.print("{} {} {} {}\n", c + 1, n[0] + 1, n[1] + 1, n[2] + 1);
          else w.print("{} {} {} {} {}\n", c + 1, n[0] + 1, n[1] + 1, n[2] + 1, n[3] + 1);
          file_order.push_back(c + 1);
        }
      }
    }
    for (std::size_t k = 0; k < nmark; ++k) {
      if (edges_of[k].empty()) continue;
      w.print("1 {} {} {}\n", k + 1, kGmshLine, edges_of[k].size());
      for (Index e : edges_of[k]) {
        w.print("{} {} {}\n", nc + 1 + e, m.boundary[e].a + 1, m.boundary[e].b + 1);
        file_order.push_back(nc + 1 + e);
      }
    }
    w.print("$EndElements\n");

    // Every element gets an entry, in $Elements order: Gmsh matches entries by tag, but meshio
    // ignores the tags and cuts the list into the element blocks in file order, so a section that
    // skips the boundary lines or lists cells in tag order is refused or misread there. Lines
    // carry NaN (a value that reads back as itself, and Gmsh's own "no value").
    for (const CellField& f : split.fields) {
      w.print("$ElementData\n1\n\"{}\"\n1\n0\n3\n0\n{}\n{}\n", f.name, f.components, nc + nb);
      const auto k = static_cast<std::size_t>(f.components);
      for (const Index tag : file_order) {
        w.print("{}", tag);
        if (tag <= nc) {
          const auto c = static_cast<std::size_t>(tag - 1);
          for (std::size_t j = 0; j < k; ++j) w.print(" {}", f.values[c * k + j]);
        } else {
          for (std::size_t j = 0; j < k; ++j) w.print(" nan");
        }
        w.print("\n");
      }
      w.print("$EndElementData\n");
    }
    w.flush();
  });
}

}  // namespace hymesh
