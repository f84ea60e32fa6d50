// CGNS writer and reader (CGNS mid-level library, HDF5 files). docs/formats.md has the layout for
// users.
//
//   Base "hymesh"            cell dimension 2, physical dimension 2; NonTimeAccurate;
//                            DataClass NormalizedByUnknownDimensional; descriptor
//                            "HymeshMetadata" with one "key = value" line per metadata entry
//   Zone "mesh"              Unstructured, num_points vertices, num_cells cells
//     GridCoordinates        CoordinateX, CoordinateY (RealDouble)
//     Elements "Triangles"       cells with three nodes   } numbered 1..num_cells in this
//     Elements "Quadrilaterals"  cells with four nodes    } order; a shape with no cells has
//     Elements "Polygons"        cells with more nodes    } no section
//     ZoneBC / BC <marker>   one per marker with edges; BCType from the marker's flow boundary
//                            kind (metadata kMetaBoundaryKindPrefix), else from its name
//     FlowSolution           GridLocation CellCenter: "region" (Integer) and every cell field,
//                            under its SIDS name where it has one (cgns_names)
//
// Two layouts, because ParaView (5.11, and its reader since) opens an unstructured zone defined
// either by fixed-size element sections or by NGON_n sections alone, and refuses one that has
// both (any BAR_2 section included):
//   - no polygon: Triangles TRI_3, Quadrilaterals QUAD_4, and per marker an Elements <marker> of
//     BAR_2 (its edges, numbered after the cells) that its BC lists (PointList, EdgeCenter);
//   - any polygon: all three sections NGON_n (ElementStartOffset layout, as this library and
//     CGNS 4 write it), and each BC lists the marker's nodes (PointList, Vertex). NFACE_n is not
//     written: in a zone of cell dimension 2 the NGON_n elements are the cells themselves.
// The cells are grouped by shape, so cell k of the file is not cell k of the mesh; the fields are
// written in the file's order.
#include <cgnslib.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "core/cell_split.hpp"
#include "core/edge_key.hpp"
#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "io_common.hpp"
#include "io_writer_common.hpp"

namespace hymesh {
namespace {

// CGNS node names hold at most 32 characters.
constexpr std::size_t kMaxName = 32;
constexpr const char* kBaseName = "hymesh";
constexpr const char* kZoneName = "mesh";
constexpr const char* kSolutionName = "FlowSolution";

// Zone children the writer names itself; a marker's section may not take one of these names.
constexpr std::array<std::string_view, 6> kReservedNames = {
    "Triangles", "Quadrilaterals", "Polygons", "GridCoordinates", "ZoneBC", "FlowSolution"};

// Every call of the library goes through check(), which turns a failure into an InputError
// naming the output file, what was being written and the library's own message.
class CgnsFile {
 public:
  // mode CG_MODE_WRITE creates `file` (an HDF5 file), CG_MODE_READ opens it.
  CgnsFile(const std::filesystem::path& file, std::string where, int mode)
      : where_(std::move(where)) {
    if (mode == CG_MODE_WRITE)
      check(cg_set_file_type(CG_FILE_HDF5), "selecting the HDF5 file type");
    check(cg_open(file.string().c_str(), mode, &fn_),
          mode == CG_MODE_WRITE ? "creating the file" : "opening it as a CGNS file");
    open_ = true;
  }
  ~CgnsFile() {
    if (open_) cg_close(fn_);
  }
  CgnsFile(const CgnsFile&) = delete;
  CgnsFile& operator=(const CgnsFile&) = delete;

  void close() {
    open_ = false;
    check(cg_close(fn_), "closing the file");
  }
  int fn() const { return fn_; }
  void check(int status, std::string_view what) const {
    if (status != CG_OK)
      throw InputError(where_, fmt::format("CGNS: {}: {}", what, cg_get_error()));
  }

 private:
  std::string where_;
  int fn_ = -1;
  bool open_ = false;
};

// The mesh's cells in the file's order: triangles, then quads, then the larger polygons.
struct CellOrder {
  std::vector<Index> order;  // order[k] = mesh cell of file cell k
  Index triangles = 0, quads = 0, polygons = 0;
};

CellOrder group_cells_by_type(const Mesh& m) {
  CellOrder g;
  g.order.reserve(static_cast<std::size_t>(m.num_cells()));
  for (Index n : {3, 4, 0}) {
    for (Index c = 0; c < m.num_cells(); ++c) {
      const Index size = m.cell_size(c);
      if (n == 0 ? size > 4 : size == n) g.order.push_back(c);
    }
  }
  for (Index c = 0; c < m.num_cells(); ++c) {
    const Index size = m.cell_size(c);
    (size == 3 ? g.triangles : size == 4 ? g.quads : g.polygons) += 1;
  }
  return g;
}

// The flow boundary kinds (boundary_conditions.hpp) and their BCTypes; the reader maps back.
const std::vector<std::pair<std::string_view, CGNS_ENUMT(BCType_t)>>& bc_kinds() {
  static const std::vector<std::pair<std::string_view, CGNS_ENUMT(BCType_t)>> kinds = {
      {"slip_wall", CGNS_ENUMV(BCWallInviscid)},
      {"symmetry", CGNS_ENUMV(BCSymmetryPlane)},
      {"farfield", CGNS_ENUMV(BCFarfield)},
      {"supersonic_inflow", CGNS_ENUMV(BCInflowSupersonic)},
      {"supersonic_outflow", CGNS_ENUMV(BCOutflowSupersonic)},
      {"subsonic_inflow", CGNS_ENUMV(BCInflowSubsonic)},
      {"subsonic_outflow", CGNS_ENUMV(BCOutflowSubsonic)}};
  return kinds;
}

// The BCType of a marker: from the flow boundary kind that the metadata gives it (hymesh solve
// records them), else from the mesher's own marker names, else user-defined.
CGNS_ENUMT(BCType_t) bc_type(const MeshData& data, const std::string& marker) {
  static const std::unordered_map<std::string_view, CGNS_ENUMT(BCType_t)> by_marker = {
      {"wall", CGNS_ENUMV(BCWall)},
      {"farfield", CGNS_ENUMV(BCFarfield)},
      {"inflow", CGNS_ENUMV(BCInflow)},
      {"outflow", CGNS_ENUMV(BCOutflow)},
      {"symmetry", CGNS_ENUMV(BCSymmetryPlane)}};
  const std::string key = std::string(kMetaBoundaryKindPrefix) + marker;
  for (const auto& [k, value] : data.metadata) {
    if (k != key) continue;
    for (const auto& [kind, type] : bc_kinds())
      if (kind == value) return type;
    return CGNS_ENUMV(BCTypeUserDefined);
  }
  const auto it = by_marker.find(marker);
  return it != by_marker.end() ? it->second : CGNS_ENUMV(BCTypeUserDefined);
}

// One array of the FlowSolution: its CGNS name and where its values come from.
struct SolutionArray {
  std::string name;
  const CellField* field;
  int component;
};

// The SIDS names of hymesh's solution fields (solution_output.hpp), one per component.
const std::vector<std::pair<std::string_view, std::vector<std::string>>>& sids_fields() {
  static const std::vector<std::pair<std::string_view, std::vector<std::string>>> fields = {
      {"rho", {"Density"}},
      {"u", {"VelocityX"}},
      {"v", {"VelocityY"}},
      {"p", {"Pressure"}},
      {"mach", {"Mach"}},
      {"conserved", {"Density", "MomentumX", "MomentumY", "EnergyStagnationDensity"}}};
  return fields;
}

// A field's CGNS names: its SIDS names, else its own name, with "_<k>" per component when it has
// several.
std::vector<std::string> cgns_names(const CellField& f) {
  for (const auto& [name, names] : sids_fields())
    if (name == f.name && static_cast<int>(names.size()) == f.components) return names;
  if (f.components == 1) return {f.name};
  std::vector<std::string> names;
  for (int k = 0; k < f.components; ++k) names.push_back(fmt::format("{}_{}", f.name, k));
  return names;
}

bool same_values(const SolutionArray& a, const SolutionArray& b, Index num_cells) {
  for (Index c = 0; c < num_cells; ++c)
    if (a.field->values[c * a.field->components + a.component] !=
        b.field->values[c * b.field->components + b.component])
      return false;
  return true;
}

// The arrays to write, each CGNS name once. A second field that maps to a name already taken is
// left out when its values are the same (the density held both by rho and by conserved) and
// refused otherwise.
std::vector<SolutionArray> solution_arrays(const MeshData& data, const std::string& where) {
  std::vector<SolutionArray> arrays;
  for (const CellField& f : data.fields) {
    const std::vector<std::string> names = cgns_names(f);
    for (int k = 0; k < f.components; ++k) {
      const SolutionArray a{names[static_cast<std::size_t>(k)], &f, k};
      if (a.name.size() > kMaxName || a.name.find('/') != std::string::npos || a.name == "region")
        throw InputError(where,
                         fmt::format("field '{}' cannot be written as CGNS array '{}' (at most {} "
                                     "characters, no '/', not 'region')",
                                     f.name, a.name, kMaxName));
      const auto taken = std::find_if(arrays.begin(), arrays.end(),
                                      [&](const SolutionArray& b) { return b.name == a.name; });
      if (taken == arrays.end()) {
        arrays.push_back(a);
      } else if (!same_values(*taken, a, data.mesh.num_cells())) {
        throw InputError(
            where, fmt::format("fields '{}' and '{}' both map to CGNS array '{}' with different "
                               "values",
                               taken->field->name, f.name, a.name));
      }
    }
  }
  return arrays;
}

void check_cgns_writable(const MeshData& data, const std::string& where) {
  const Mesh& m = data.mesh;
  for (std::size_t k = 0; k < m.boundary.size(); ++k)
    if (m.boundary[k].marker == kNoMarker)
      throw InputError(
          where, fmt::format("boundary edge {} ({}-{}) has no marker; CGNS boundary conditions are "
                             "named by marker",
                             k, m.boundary[k].a, m.boundary[k].b));
  for (const std::string& name : m.markers) {
    if (name.empty() || name.size() > kMaxName || name.find('/') != std::string::npos)
      throw InputError(
          where,
          fmt::format("marker name '{}' is not a CGNS node name (1 to {} characters, no '/')", name,
                      kMaxName));
    if (std::find(kReservedNames.begin(), kReservedNames.end(), name) != kReservedNames.end())
      throw InputError(
          where,
          fmt::format("marker name '{}' is the name of a section the writer makes itself", name));
  }
  for (const auto& [key, value] : data.metadata)
    if (key.find(" = ") != std::string::npos || key.find('\n') != std::string::npos ||
        value.find('\n') != std::string::npos)
      throw InputError(
          where, fmt::format("metadata '{}' has a line break or its key ' = ': the HymeshMetadata "
                             "descriptor holds one 'key = value' line each",
                             key));
  // cgsize_t may be 32 bits: element numbers and connectivity sizes must fit.
  const std::size_t total =
      m.cell_nodes.size() + static_cast<std::size_t>(m.num_cells()) + 3 * m.boundary.size();
  if (total > static_cast<std::size_t>(std::numeric_limits<cgsize_t>::max()))
    throw InputError(where, "the mesh is too large for this CGNS library's index type");
}

// The cell sections, numbered 1..num_cells; fixed-size types unless `ngon`.
void write_cell_sections(const CgnsFile& f, int B, int Z, const Mesh& m, const CellOrder& g,
                         bool ngon) {
  cgsize_t next = 1;
  std::size_t k = 0;
  const std::array<std::tuple<Index, CGNS_ENUMT(ElementType_t), const char*>, 3> groups = {
      {{g.triangles, CGNS_ENUMV(TRI_3), "Triangles"},
       {g.quads, CGNS_ENUMV(QUAD_4), "Quadrilaterals"},
       {g.polygons, CGNS_ENUMV(NGON_n), "Polygons"}}};
  for (const auto& [count, fixed_type, name] : groups) {
    if (count == 0) continue;
    std::vector<cgsize_t> conn, offsets{0};
    for (Index e = 0; e < count; ++e, ++k) {
      for (Index v : m.cell(g.order[k])) conn.push_back(static_cast<cgsize_t>(v) + 1);
      offsets.push_back(static_cast<cgsize_t>(conn.size()));
    }
    int S = 0;
    const cgsize_t last = next + count - 1;
    if (ngon)
      f.check(cg_poly_section_write(f.fn(), B, Z, name, CGNS_ENUMV(NGON_n), next, last, 0,
                                    conn.data(), offsets.data(), &S),
              fmt::format("writing section {}", name));
    else
      f.check(cg_section_write(f.fn(), B, Z, name, fixed_type, next, last, 0, conn.data(), &S),
              fmt::format("writing section {}", name));
    next = last + 1;
  }
}

// One BC per marker that has edges. With fixed-size cells the marker's edges are a BAR_2 section
// after the cells and the BC lists those elements (EdgeCenter); in a zone of NGON_n cells the BC
// lists the marker's nodes (Vertex), in the order its edges reach them, since ParaView reads such a
// zone only when it holds no other section.
void write_boundaries(const CgnsFile& f, int B, int Z, const MeshData& data, bool ngon) {
  const Mesh& m = data.mesh;
  auto next = static_cast<cgsize_t>(m.num_cells()) + 1;
  for (std::size_t mk = 0; mk < m.markers.size(); ++mk) {
    std::vector<cgsize_t> conn;
    for (const BoundaryEdge& e : m.boundary)
      if (e.marker == static_cast<int>(mk)) conn.insert(conn.end(), {e.a + 1, e.b + 1});
    if (conn.empty()) continue;
    const std::string& name = m.markers[mk];
    const auto count = static_cast<cgsize_t>(conn.size() / 2);
    std::vector<cgsize_t> points;
    if (ngon) {
      std::vector<bool> seen(m.points.size() + 1, false);
      for (cgsize_t v : conn)
        if (!seen[static_cast<std::size_t>(v)]) {
          seen[static_cast<std::size_t>(v)] = true;
          points.push_back(v);
        }
    } else {
      int S = 0;
      f.check(cg_section_write(f.fn(), B, Z, name.c_str(), CGNS_ENUMV(BAR_2), next,
                               next + count - 1, 0, conn.data(), &S),
              fmt::format("writing the edges of marker {}", name));
      for (cgsize_t e = 0; e < count; ++e) points.push_back(next + e);
      next += count;
    }
    int BC = 0;
    f.check(cg_boco_write(f.fn(), B, Z, name.c_str(), bc_type(data, name), CGNS_ENUMV(PointList),
                          static_cast<cgsize_t>(points.size()), points.data(), &BC),
            fmt::format("writing the boundary condition of marker {}", name));
    f.check(cg_boco_gridlocation_write(f.fn(), B, Z, BC,
                                       ngon ? CGNS_ENUMV(Vertex) : CGNS_ENUMV(EdgeCenter)),
            fmt::format("writing the grid location of marker {}", name));
  }
}

// The data are normalized by an unknown reference (the base's DataClass), for which SIDS asks the
// dimensions of each quantity: exponents of mass, length, time, temperature and angle. Mach is a
// nondimensional parameter; other arrays (region, fields of no SIDS name) get neither.
// `parent` is the array's node under the zone (GridCoordinates or FlowSolution).
void write_dimensions(const CgnsFile& f, const char* parent, const std::string& array) {
  static const std::unordered_map<std::string_view, std::array<float, 5>> exponents = {
      {"CoordinateX", {0, 1, 0, 0, 0}},
      {"CoordinateY", {0, 1, 0, 0, 0}},
      {"Density", {1, -3, 0, 0, 0}},
      {"VelocityX", {0, 1, -1, 0, 0}},
      {"VelocityY", {0, 1, -1, 0, 0}},
      {"Pressure", {1, -1, -2, 0, 0}},
      {"MomentumX", {1, -2, -1, 0, 0}},
      {"MomentumY", {1, -2, -1, 0, 0}},
      {"EnergyStagnationDensity", {1, -1, -2, 0, 0}}};
  const auto it = exponents.find(array);
  if (it == exponents.end() && array != "Mach") return;
  const std::string path = fmt::format("/{}/{}/{}/{}", kBaseName, kZoneName, parent, array);
  f.check(cg_gopath(f.fn(), path.c_str()), fmt::format("moving to {}", path));
  if (it == exponents.end()) {
    f.check(cg_dataclass_write(CGNS_ENUMV(NondimensionalParameter)),
            fmt::format("writing the data class of {}", array));
    return;
  }
  f.check(cg_exponents_write(CGNS_ENUMV(RealSingle), it->second.data()),
          fmt::format("writing the dimensions of {}", array));
}

void write_solution(const CgnsFile& f, int B, int Z, const MeshData& data, const CellOrder& g,
                    const std::vector<SolutionArray>& arrays) {
  int S = 0;
  f.check(cg_sol_write(f.fn(), B, Z, kSolutionName, CGNS_ENUMV(CellCenter), &S),
          "writing FlowSolution");
  const std::size_t nc = g.order.size();
  int F = 0;
  {
    std::vector<int> region(nc);
    for (std::size_t k = 0; k < nc; ++k)
      region[k] = static_cast<int>(data.mesh.cell_region[g.order[k]]);
    f.check(cg_field_write(f.fn(), B, Z, S, CGNS_ENUMV(Integer), "region", region.data(), &F),
            "writing region");
  }
  std::vector<double> values(nc);
  for (const SolutionArray& a : arrays) {
    for (std::size_t k = 0; k < nc; ++k)
      values[k] =
          a.field->values[static_cast<std::size_t>(g.order[k] * a.field->components + a.component)];
    f.check(
        cg_field_write(f.fn(), B, Z, S, CGNS_ENUMV(RealDouble), a.name.c_str(), values.data(), &F),
        fmt::format("writing {}", a.name));
    write_dimensions(f, kSolutionName, a.name);
  }
}

void write_base_metadata(const CgnsFile& f, int B, const MeshData& data) {
  f.check(cg_simulation_type_write(f.fn(), B, CGNS_ENUMV(NonTimeAccurate)),
          "writing the simulation type");
  f.check(cg_goto(f.fn(), B, "end"), "moving to the base");
  // Lengths are in the case's units and the flow is scaled by the free stream: no dimensions.
  f.check(cg_dataclass_write(CGNS_ENUMV(NormalizedByUnknownDimensional)), "writing the data class");
  if (data.metadata.empty()) return;
  std::string text;
  for (const auto& [key, value] : data.metadata) text += fmt::format("{} = {}\n", key, value);
  f.check(cg_descriptor_write("HymeshMetadata", text.c_str()), "writing the metadata");
}

}  // namespace

void write_cgns(const std::filesystem::path& path, const MeshData& data) {
  const std::string where = path.string();
  io_detail::check_structure(data, where);
  check_cgns_writable(data, where);
  const std::vector<SolutionArray> arrays = solution_arrays(data, where);
  const Mesh& m = data.mesh;
  const CellOrder g = group_cells_by_type(m);

  AtomicPath out(path);
  {
    CgnsFile f(out.temp(), where, CG_MODE_WRITE);
    int B = 0, Z = 0, C = 0;
    f.check(cg_base_write(f.fn(), kBaseName, 2, 2, &B), "writing the base");
    write_base_metadata(f, B, data);
    cgsize_t size[3] = {static_cast<cgsize_t>(m.num_points()), static_cast<cgsize_t>(m.num_cells()),
                        0};
    f.check(cg_zone_write(f.fn(), B, kZoneName, size, CGNS_ENUMV(Unstructured), &Z),
            "writing the zone");
    std::vector<double> coord(m.points.size());
    for (std::size_t p = 0; p < m.points.size(); ++p) coord[p] = m.points[p].x;
    f.check(cg_coord_write(f.fn(), B, Z, CGNS_ENUMV(RealDouble), "CoordinateX", coord.data(), &C),
            "writing CoordinateX");
    for (std::size_t p = 0; p < m.points.size(); ++p) coord[p] = m.points[p].y;
    f.check(cg_coord_write(f.fn(), B, Z, CGNS_ENUMV(RealDouble), "CoordinateY", coord.data(), &C),
            "writing CoordinateY");
    for (const char* axis : {"CoordinateX", "CoordinateY"})
      write_dimensions(f, "GridCoordinates", axis);
    // ParaView (5.11 and later) reads a zone either by fixed-size element sections or by NGON_n
    // sections alone, so one polygon puts every cell into NGON_n.
    const bool ngon = g.polygons > 0;
    write_cell_sections(f, B, Z, m, g, ngon);
    write_boundaries(f, B, Z, data, ngon);
    write_solution(f, B, Z, data, g, arrays);
    f.close();
  }
  out.commit();
}

// ---- reading -------------------------------------------------------------------------------
// The reader takes what the writer writes and the same shapes from elsewhere: one base of cell
// and physical dimension 2, one unstructured zone, cells in TRI_3, QUAD_4 or NGON_n sections
// numbered 1..num_cells, boundary edges in BAR_2 sections, BCs listing BAR_2 elements
// (EdgeCenter, or the older ElementList/ElementRange) or nodes (Vertex), a cell-centred solution.

namespace {

struct ReadSection {
  std::string name;
  CGNS_ENUMT(ElementType_t) type;
  cgsize_t start = 0, end = 0;
};

// The cells (into m) and the BAR_2 edges by element number.
void read_elements(const CgnsFile& f, const std::string& where, cgsize_t np, cgsize_t nc, Mesh& m,
                   std::unordered_map<cgsize_t, std::array<Index, 2>>& bars) {
  int ns = 0;
  f.check(cg_nsections(f.fn(), 1, 1, &ns), "counting the sections");
  std::vector<std::vector<Index>> cells(static_cast<std::size_t>(nc));
  for (int S = 1; S <= ns; ++S) {
    char name[33];
    ReadSection sec;
    int nbndry = 0, parent = 0;
    f.check(
        cg_section_read(f.fn(), 1, 1, S, name, &sec.type, &sec.start, &sec.end, &nbndry, &parent),
        "reading a section");
    sec.name = name;
    const bool cell_type = sec.type == CGNS_ENUMV(TRI_3) || sec.type == CGNS_ENUMV(QUAD_4) ||
                           sec.type == CGNS_ENUMV(NGON_n);
    if (!cell_type && sec.type != CGNS_ENUMV(BAR_2))
      throw InputError(
          where,
          fmt::format("section {}: element type {} is not read (TRI_3, QUAD_4, NGON_n and BAR_2 "
                      "are)",
                      sec.name, cg_ElementTypeName(sec.type)));
    cgsize_t size = 0;
    f.check(cg_ElementDataSize(f.fn(), 1, 1, S, &size),
            fmt::format("reading section {}", sec.name));
    const auto count = static_cast<std::size_t>(sec.end - sec.start + 1);
    std::vector<cgsize_t> conn(static_cast<std::size_t>(size)), offsets(count + 1);
    if (sec.type == CGNS_ENUMV(NGON_n)) {
      f.check(cg_poly_elements_read(f.fn(), 1, 1, S, conn.data(), offsets.data(), nullptr),
              fmt::format("reading section {}", sec.name));
    } else {
      int npe = 0;
      f.check(cg_npe(sec.type, &npe), "element size");
      for (std::size_t k = 0; k <= count; ++k) offsets[k] = static_cast<cgsize_t>(k) * npe;
      f.check(cg_elements_read(f.fn(), 1, 1, S, conn.data(), nullptr),
              fmt::format("reading section {}", sec.name));
    }
    for (std::size_t k = 0; k < count; ++k) {
      const cgsize_t e = sec.start + static_cast<cgsize_t>(k);
      std::vector<Index> nodes;
      for (cgsize_t i = offsets[k]; i < offsets[k + 1]; ++i) {
        const cgsize_t v = conn[static_cast<std::size_t>(i)];
        if (v < 1 || v > np)
          throw InputError(where, fmt::format("section {}: element {} refers to node {} ({} nodes)",
                                              sec.name, e, v, np));
        nodes.push_back(static_cast<Index>(v - 1));
      }
      if (!cell_type) {
        bars[e] = {nodes[0], nodes[1]};
        continue;
      }
      if (e > nc || nodes.size() < 3 || !cells[static_cast<std::size_t>(e - 1)].empty())
        throw InputError(
            where,
            fmt::format("section {}: element {} is not one of the zone's cells 1..{} (beyond them, "
                        "a second time, or with fewer than three nodes)",
                        sec.name, e, nc));
      cells[static_cast<std::size_t>(e - 1)] = std::move(nodes);
    }
  }
  for (cgsize_t c = 0; c < nc; ++c) {
    if (cells[static_cast<std::size_t>(c)].empty())
      throw InputError(where, fmt::format("no section holds cell {} of the zone's {}", c + 1, nc));
    m.add_cell(cells[static_cast<std::size_t>(c)]);
  }
}

// The boundary edges of the cells whose two nodes are both in `nodes` (1-based), each once.
std::vector<std::array<Index, 2>> edges_on_nodes(const Mesh& m,
                                                 const std::vector<cgsize_t>& nodes) {
  std::vector<char> in(m.points.size(), 0);
  for (cgsize_t v : nodes) in[static_cast<std::size_t>(v - 1)] = 1;
  std::unordered_map<std::uint64_t, int> uses;
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto cell = m.cell(c);
    for (std::size_t i = 0; i < cell.size(); ++i)
      ++uses[detail::undirected_key(cell[i], cell[(i + 1) % cell.size()])];
  }
  std::vector<std::array<Index, 2>> edges;
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto cell = m.cell(c);
    for (std::size_t i = 0; i < cell.size(); ++i) {
      const Index a = cell[i], b = cell[(i + 1) % cell.size()];
      if (in[static_cast<std::size_t>(a)] && in[static_cast<std::size_t>(b)] &&
          uses[detail::undirected_key(a, b)] == 1)
        edges.push_back({a, b});
    }
  }
  return edges;
}

std::optional<std::string_view> kind_of(CGNS_ENUMT(BCType_t) type) {
  for (const auto& [kind, t] : bc_kinds())
    if (t == type) return kind;
  return std::nullopt;
}

void read_boundaries(const CgnsFile& f, const std::string& where, MeshData& data,
                     const std::unordered_map<cgsize_t, std::array<Index, 2>>& bars) {
  Mesh& m = data.mesh;
  int nb = 0;
  f.check(cg_nbocos(f.fn(), 1, 1, &nb), "counting the boundary conditions");
  std::unordered_map<std::uint64_t, std::string> owner;  // a Vertex BC's edges, to find overlaps
  for (int BC = 1; BC <= nb; ++BC) {
    char name[33];
    CGNS_ENUMT(BCType_t) type;
    CGNS_ENUMT(PointSetType_t) set;
    CGNS_ENUMT(DataType_t) normal_type;
    cgsize_t npnts = 0, normal_size = 0;
    int normal_index[2] = {0, 0}, ndataset = 0;
    CGNS_ENUMT(GridLocation_t) location;
    f.check(cg_boco_info(f.fn(), 1, 1, BC, name, &type, &set, &npnts, normal_index, &normal_size,
                         &normal_type, &ndataset),
            "reading a boundary condition");
    f.check(cg_boco_gridlocation_read(f.fn(), 1, 1, BC, &location),
            fmt::format("reading BC {}", name));
    std::vector<cgsize_t> points(static_cast<std::size_t>(npnts));
    f.check(cg_boco_read(f.fn(), 1, 1, BC, points.data(), nullptr),
            fmt::format("reading BC {}", name));
    const bool range = set == CGNS_ENUMV(PointRange) || set == CGNS_ENUMV(ElementRange);
    if (range && npnts == 2) {
      const cgsize_t first = points[0], last = points[1];
      points.clear();
      for (cgsize_t p = first; p <= last; ++p) points.push_back(p);
    }
    const int marker = m.marker_id(name);
    // The metadata (read first) may already say it; a file from elsewhere has only the BCType.
    const std::string key = std::string(kMetaBoundaryKindPrefix) + name;
    const bool known = std::any_of(data.metadata.begin(), data.metadata.end(),
                                   [&](const auto& kv) { return kv.first == key; });
    if (const auto kind = kind_of(type); kind && !known)
      data.metadata.emplace_back(key, std::string(*kind));
    const bool by_element = set == CGNS_ENUMV(ElementList) || set == CGNS_ENUMV(ElementRange) ||
                            location == CGNS_ENUMV(EdgeCenter) ||
                            location == CGNS_ENUMV(FaceCenter);
    if (by_element) {
      for (cgsize_t e : points) {
        const auto it = bars.find(e);
        if (it == bars.end())
          throw InputError(
              where, fmt::format("BC {} lists element {}, which is no BAR_2 element", name, e));
        m.add_boundary_edge(it->second[0], it->second[1], marker);
      }
    } else if (location == CGNS_ENUMV(Vertex)) {
      for (cgsize_t v : points)
        if (v < 1 || v > m.num_points())
          throw InputError(where,
                           fmt::format("BC {} lists node {} ({} nodes)", name, v, m.num_points()));
      for (const auto& [a, b] : edges_on_nodes(m, points)) {
        const auto [it, fresh] = owner.try_emplace(detail::undirected_key(a, b), name);
        if (!fresh)
          throw InputError(
              where,
              fmt::format("boundary edge {}-{} has both its nodes in BC {} and in BC {}: by node "
                          "the edge is not told to one",
                          a + 1, b + 1, it->second, name));
        m.add_boundary_edge(a, b, marker);
      }
    } else {
      throw InputError(
          where, fmt::format("BC {}: grid location {} is not read (EdgeCenter or Vertex are)", name,
                             cg_GridLocationName(location)));
    }
  }
}

// The FlowSolution's arrays back into fields: SIDS names to hymesh's (conserved when its four
// arrays are there), "<name>_0", "<name>_1", ... into one field of that many components, any
// other array as a field of its own name; "region" into the cells' regions.
void read_solution(const CgnsFile& f, const std::string& where, MeshData& data) {
  int nsols = 0;
  f.check(cg_nsols(f.fn(), 1, 1, &nsols), "counting the solutions");
  if (nsols == 0) return;
  if (nsols > 1)
    throw InputError(where, fmt::format("the zone has {} FlowSolution nodes; one is read", nsols));
  char name[33];
  CGNS_ENUMT(GridLocation_t) location;
  f.check(cg_sol_info(f.fn(), 1, 1, 1, name, &location), "reading the solution");
  if (location != CGNS_ENUMV(CellCenter))
    throw InputError(
        where, fmt::format("FlowSolution {} is at {}; only cell-centred solutions are read", name,
                           cg_GridLocationName(location)));
  const auto nc = static_cast<std::size_t>(data.mesh.num_cells());
  int nf = 0;
  f.check(cg_nfields(f.fn(), 1, 1, 1, &nf), "counting the solution arrays");
  std::vector<std::pair<std::string, std::vector<double>>> arrays;
  const cgsize_t rmin = 1, rmax = static_cast<cgsize_t>(nc);
  for (int F = 1; F <= nf; ++F) {
    CGNS_ENUMT(DataType_t) type;
    f.check(cg_field_info(f.fn(), 1, 1, 1, F, &type, name), "reading a solution array");
    std::vector<double> values(nc);
    f.check(
        cg_field_read(f.fn(), 1, 1, 1, name, CGNS_ENUMV(RealDouble), &rmin, &rmax, values.data()),
        fmt::format("reading {}", name));
    if (std::string_view(name) != "region") {
      arrays.emplace_back(name, std::move(values));
      continue;
    }
    for (std::size_t c = 0; c < nc; ++c) {
      const double r = values[c];
      if (r != 0.0 && r != 1.0 && r != 2.0)
        throw InputError(
            where,
            fmt::format("cell {} has region {} (0 background, 1 viscous, 2 stitch)", c + 1, r));
      data.mesh.cell_region[c] = static_cast<Region>(static_cast<int>(r));
    }
  }
  auto find = [&](std::string_view array) {
    return std::find_if(arrays.begin(), arrays.end(),
                        [&](const auto& a) { return a.first == array; });
  };
  std::vector<bool> used(arrays.size(), false);
  for (const auto& [field, names] : sids_fields()) {
    std::vector<std::size_t> at;
    for (const std::string& n : names)
      if (const auto it = find(n); it != arrays.end())
        at.push_back(static_cast<std::size_t>(it - arrays.begin()));
    if (at.size() != names.size()) continue;
    CellField out{std::string(field), static_cast<int>(names.size()),
                  std::vector<double>(nc * names.size())};
    for (std::size_t k = 0; k < at.size(); ++k) {
      used[at[k]] = true;
      for (std::size_t c = 0; c < nc; ++c) out.values[c * at.size() + k] = arrays[at[k]].second[c];
    }
    data.fields.push_back(std::move(out));
  }
  for (std::size_t a = 0; a < arrays.size(); ++a) {
    if (used[a]) continue;
    const std::string& n = arrays[a].first;
    // A run "<stem>_0", "<stem>_1", ... is one field of several components.
    std::size_t run = 0;
    const std::string stem =
        n.size() > 2 && n.ends_with("_0") ? n.substr(0, n.size() - 2) : std::string();
    while (!stem.empty() && a + run < arrays.size() && !used[a + run] &&
           arrays[a + run].first == fmt::format("{}_{}", stem, run))
      ++run;
    const std::size_t comps = run > 1 ? run : 1;
    CellField out{run > 1 ? stem : n, static_cast<int>(comps), std::vector<double>(nc * comps)};
    for (std::size_t k = 0; k < comps; ++k) {
      used[a + k] = true;
      for (std::size_t c = 0; c < nc; ++c) out.values[c * comps + k] = arrays[a + k].second[c];
    }
    data.fields.push_back(std::move(out));
  }
}

// The writer's "key = value" lines of the base's HymeshMetadata descriptor.
void read_metadata(const CgnsFile& f, MeshData& data) {
  f.check(cg_goto(f.fn(), 1, "end"), "moving to the base");
  int nd = 0;
  f.check(cg_ndescriptors(&nd), "counting the descriptors");
  for (int d = 1; d <= nd; ++d) {
    char name[33];
    char* text = nullptr;
    f.check(cg_descriptor_read(d, name, &text), "reading a descriptor");
    const std::string body = text ? text : "";
    cg_free(text);
    if (std::string_view(name) != "HymeshMetadata") continue;
    std::size_t from = 0;
    while (from < body.size()) {
      const std::size_t end = std::min(body.find('\n', from), body.size());
      const std::string line = body.substr(from, end - from);
      const std::size_t eq = line.find(" = ");
      if (eq != std::string::npos)
        data.metadata.emplace_back(line.substr(0, eq), line.substr(eq + 3));
      from = end + 1;
    }
  }
}

}  // namespace

MeshData read_cgns(const std::filesystem::path& path) {
  const std::string where = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(where, "no such file");
  const CgnsFile f(path, where, CG_MODE_READ);
  int nbases = 0, nzones = 0, cell_dim = 0, phys_dim = 0;
  f.check(cg_nbases(f.fn(), &nbases), "counting the bases");
  if (nbases != 1) throw InputError(where, fmt::format("{} bases; one is read", nbases));
  char name[33];
  f.check(cg_base_read(f.fn(), 1, name, &cell_dim, &phys_dim), "reading the base");
  if (cell_dim != 2 || phys_dim != 2)
    throw InputError(
        where,
        fmt::format("base {} has cell dimension {} and physical dimension {}; 2 and 2 are read",
                    name, cell_dim, phys_dim));
  f.check(cg_nzones(f.fn(), 1, &nzones), "counting the zones");
  if (nzones != 1) throw InputError(where, fmt::format("{} zones; one is read", nzones));
  cgsize_t size[3] = {0, 0, 0};
  CGNS_ENUMT(ZoneType_t) zone_type;
  f.check(cg_zone_read(f.fn(), 1, 1, name, size), "reading the zone");
  f.check(cg_zone_type(f.fn(), 1, 1, &zone_type), "reading the zone type");
  if (zone_type != CGNS_ENUMV(Unstructured))
    throw InputError(where, fmt::format("zone {} is not unstructured", name));
  if (size[0] < 3 || size[1] < 1)
    throw InputError(where,
                     fmt::format("zone {} has {} nodes and {} cells", name, size[0], size[1]));

  MeshData data;
  Mesh& m = data.mesh;
  std::vector<double> x(static_cast<std::size_t>(size[0])), y(x.size());
  const cgsize_t rmin = 1, rmax = size[0];
  f.check(
      cg_coord_read(f.fn(), 1, 1, "CoordinateX", CGNS_ENUMV(RealDouble), &rmin, &rmax, x.data()),
      "reading CoordinateX");
  f.check(
      cg_coord_read(f.fn(), 1, 1, "CoordinateY", CGNS_ENUMV(RealDouble), &rmin, &rmax, y.data()),
      "reading CoordinateY");
  for (std::size_t p = 0; p < x.size(); ++p) {
    if (!std::isfinite(x[p]) || !std::isfinite(y[p]))
      throw InputError(
          where, fmt::format("node {} has a non-finite coordinate ({}, {})", p + 1, x[p], y[p]));
    m.add_point({x[p], y[p]});
  }
  std::unordered_map<cgsize_t, std::array<Index, 2>> bars;
  read_elements(f, where, size[0], size[1], m, bars);
  read_metadata(f, data);
  read_boundaries(f, where, data, bars);
  read_solution(f, where, data);
  const Index reversed = detail::orient_cells_counter_clockwise(m);
  if (reversed > 0) data.metadata.emplace_back(kMetaReorientedCells, std::to_string(reversed));
  io_detail::orient_boundary_by_cells(m, {}, where);
  return data;
}

}  // namespace hymesh
