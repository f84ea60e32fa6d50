// CGNS writer (CGNS mid-level library, HDF5 files). docs/formats.md has the layout for users.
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

#include <algorithm>
#include <array>
#include <fmt/format.h>
#include <limits>
#include <string>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "io_writer_common.hpp"

namespace hymesh {
namespace {

// CGNS node names hold at most 32 characters.
constexpr std::size_t kMaxName = 32;
constexpr const char* kBaseName = "hymesh";
constexpr const char* kZoneName = "mesh";
constexpr const char* kSolutionName = "FlowSolution";

// Zone children the writer names itself; a marker's section may not take one of these names.
constexpr std::array<std::string_view, 6> kReservedNames = {"Triangles", "Quadrilaterals", "Polygons",
                                                            "GridCoordinates", "ZoneBC", "FlowSolution"};

// Every call of the library goes through check(), which turns a failure into an InputError
// naming the output file, what was being written and the library's own message.
class CgnsFile {
public:
  CgnsFile(const std::filesystem::path& temp, std::string where) : where_(std::move(where)) {
    check(cg_set_file_type(CG_FILE_HDF5), "selecting the HDF5 file type");
    check(cg_open(temp.string().c_str(), CG_MODE_WRITE, &fn_), "creating the file");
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
    if (status != CG_OK) throw InputError(where_, fmt::format("CGNS: {}: {}", what, cg_get_error()));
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

// The BCType of a marker: from the flow boundary kind that the metadata gives it (hymesh solve
// records them), else from the mesher's own marker names, else user-defined.
CGNS_ENUMT(BCType_t) bc_type(const MeshData& data, const std::string& marker) {
  static const std::unordered_map<std::string_view, CGNS_ENUMT(BCType_t)> by_kind = {
      {"slip_wall", CGNS_ENUMV(BCWallInviscid)},
      {"symmetry", CGNS_ENUMV(BCSymmetryPlane)},
      {"farfield", CGNS_ENUMV(BCFarfield)},
      {"supersonic_inflow", CGNS_ENUMV(BCInflowSupersonic)},
      {"supersonic_outflow", CGNS_ENUMV(BCOutflowSupersonic)},
      {"subsonic_inflow", CGNS_ENUMV(BCInflowSubsonic)},
      {"subsonic_outflow", CGNS_ENUMV(BCOutflowSubsonic)}};
  static const std::unordered_map<std::string_view, CGNS_ENUMT(BCType_t)> by_marker = {
      {"wall", CGNS_ENUMV(BCWall)},       {"farfield", CGNS_ENUMV(BCFarfield)},
      {"inflow", CGNS_ENUMV(BCInflow)},   {"outflow", CGNS_ENUMV(BCOutflow)},
      {"symmetry", CGNS_ENUMV(BCSymmetryPlane)}};
  const std::string key = std::string(kMetaBoundaryKindPrefix) + marker;
  for (const auto& [k, value] : data.metadata) {
    if (k != key) continue;
    const auto it = by_kind.find(value);
    return it != by_kind.end() ? it->second : CGNS_ENUMV(BCTypeUserDefined);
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

// The SIDS names of hymesh's solution fields (solution_output.hpp); any other field keeps its
// own name, with "_<k>" per component when it has several.
std::vector<std::string> cgns_names(const CellField& f) {
  static const std::unordered_map<std::string_view, std::vector<std::string>> sids = {
      {"rho", {"Density"}},
      {"u", {"VelocityX"}},
      {"v", {"VelocityY"}},
      {"p", {"Pressure"}},
      {"mach", {"Mach"}},
      {"conserved", {"Density", "MomentumX", "MomentumY", "EnergyStagnationDensity"}}};
  const auto it = sids.find(f.name);
  if (it != sids.end() && static_cast<int>(it->second.size()) == f.components) return it->second;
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
        throw InputError(where, fmt::format("field '{}' cannot be written as CGNS array '{}' (at most {} "
                                            "characters, no '/', not 'region')",
                                            f.name, a.name, kMaxName));
      const auto taken = std::find_if(arrays.begin(), arrays.end(), [&](const SolutionArray& b) { return b.name == a.name; });
      if (taken == arrays.end()) {
        arrays.push_back(a);
      } else if (!same_values(*taken, a, data.mesh.num_cells())) {
        throw InputError(where, fmt::format("fields '{}' and '{}' both map to CGNS array '{}' with different "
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
      throw InputError(where, fmt::format("boundary edge {} ({}-{}) has no marker; CGNS boundary conditions are "
                                          "named by marker",
                                          k, m.boundary[k].a, m.boundary[k].b));
  for (const std::string& name : m.markers) {
    if (name.empty() || name.size() > kMaxName || name.find('/') != std::string::npos)
      throw InputError(where, fmt::format("marker name '{}' is not a CGNS node name (1 to {} characters, no '/')",
                                          name, kMaxName));
    if (std::find(kReservedNames.begin(), kReservedNames.end(), name) != kReservedNames.end())
      throw InputError(where, fmt::format("marker name '{}' is the name of a section the writer makes itself",
                                          name));
  }
  // cgsize_t may be 32 bits: element numbers and connectivity sizes must fit.
  const std::size_t total = m.cell_nodes.size() + static_cast<std::size_t>(m.num_cells()) + 3 * m.boundary.size();
  if (total > static_cast<std::size_t>(std::numeric_limits<cgsize_t>::max()))
    throw InputError(where, "the mesh is too large for this CGNS library's index type");
}

// The cell sections, numbered 1..num_cells; fixed-size types unless `ngon`.
void write_cell_sections(const CgnsFile& f, int B, int Z, const Mesh& m, const CellOrder& g, bool ngon) {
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
      f.check(cg_poly_section_write(f.fn(), B, Z, name, CGNS_ENUMV(NGON_n), next, last, 0, conn.data(), offsets.data(), &S),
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
      f.check(cg_section_write(f.fn(), B, Z, name.c_str(), CGNS_ENUMV(BAR_2), next, next + count - 1, 0, conn.data(), &S),
              fmt::format("writing the edges of marker {}", name));
      for (cgsize_t e = 0; e < count; ++e) points.push_back(next + e);
      next += count;
    }
    int BC = 0;
    f.check(cg_boco_write(f.fn(), B, Z, name.c_str(), bc_type(data, name), CGNS_ENUMV(PointList),
                          static_cast<cgsize_t>(points.size()), points.data(), &BC),
            fmt::format("writing the boundary condition of marker {}", name));
    f.check(cg_boco_gridlocation_write(f.fn(), B, Z, BC, ngon ? CGNS_ENUMV(Vertex) : CGNS_ENUMV(EdgeCenter)),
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
    f.check(cg_dataclass_write(CGNS_ENUMV(NondimensionalParameter)), fmt::format("writing the data class of {}", array));
    return;
  }
  f.check(cg_exponents_write(CGNS_ENUMV(RealSingle), it->second.data()), fmt::format("writing the dimensions of {}", array));
}

void write_solution(const CgnsFile& f, int B, int Z, const MeshData& data, const CellOrder& g,
                    const std::vector<SolutionArray>& arrays) {
  int S = 0;
  f.check(cg_sol_write(f.fn(), B, Z, kSolutionName, CGNS_ENUMV(CellCenter), &S), "writing FlowSolution");
  const std::size_t nc = g.order.size();
  int F = 0;
  {
    std::vector<int> region(nc);
    for (std::size_t k = 0; k < nc; ++k) region[k] = static_cast<int>(data.mesh.cell_region[g.order[k]]);
    f.check(cg_field_write(f.fn(), B, Z, S, CGNS_ENUMV(Integer), "region", region.data(), &F), "writing region");
  }
  std::vector<double> values(nc);
  for (const SolutionArray& a : arrays) {
    for (std::size_t k = 0; k < nc; ++k)
      values[k] = a.field->values[static_cast<std::size_t>(g.order[k] * a.field->components + a.component)];
    f.check(cg_field_write(f.fn(), B, Z, S, CGNS_ENUMV(RealDouble), a.name.c_str(), values.data(), &F),
            fmt::format("writing {}", a.name));
    write_dimensions(f, kSolutionName, a.name);
  }
}

void write_base_metadata(const CgnsFile& f, int B, const MeshData& data) {
  f.check(cg_simulation_type_write(f.fn(), B, CGNS_ENUMV(NonTimeAccurate)), "writing the simulation type");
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
    CgnsFile f(out.temp(), where);
    int B = 0, Z = 0, C = 0;
    f.check(cg_base_write(f.fn(), kBaseName, 2, 2, &B), "writing the base");
    write_base_metadata(f, B, data);
    cgsize_t size[3] = {static_cast<cgsize_t>(m.num_points()), static_cast<cgsize_t>(m.num_cells()), 0};
    f.check(cg_zone_write(f.fn(), B, kZoneName, size, CGNS_ENUMV(Unstructured), &Z), "writing the zone");
    std::vector<double> coord(m.points.size());
    for (std::size_t p = 0; p < m.points.size(); ++p) coord[p] = m.points[p].x;
    f.check(cg_coord_write(f.fn(), B, Z, CGNS_ENUMV(RealDouble), "CoordinateX", coord.data(), &C), "writing CoordinateX");
    for (std::size_t p = 0; p < m.points.size(); ++p) coord[p] = m.points[p].y;
    f.check(cg_coord_write(f.fn(), B, Z, CGNS_ENUMV(RealDouble), "CoordinateY", coord.data(), &C), "writing CoordinateY");
    for (const char* axis : {"CoordinateX", "CoordinateY"}) write_dimensions(f, "GridCoordinates", axis);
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

}  // namespace hymesh
