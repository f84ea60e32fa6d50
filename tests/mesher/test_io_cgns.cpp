// CGNS writer: every file is read back with the CGNS library's own reading functions, and what
// it holds (zone sizes, coordinates, sections and their connectivity, boundary conditions, the
// cell-centred solution, the metadata) is compared with the MeshData written. The last tests do
// the same on what the program writes: `hymesh convert` of a meshed case and `hymesh solve`'s
// solution.cgns against its solution.h5.
#include <cgnslib.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "mixed_mesh_fixture.hpp"

using namespace hymesh;
using hymesh::testing::mixed_mesh_data;

namespace {

struct CgnsSection {
  std::string name;
  CGNS_ENUMT(ElementType_t) type;
  cgsize_t start, end;
  std::vector<std::vector<Index>> elements;  // 0-based node ids
};

struct CgnsBc {
  std::string name;
  CGNS_ENUMT(BCType_t) type;
  CGNS_ENUMT(PointSetType_t) point_set;
  CGNS_ENUMT(GridLocation_t) location;
  std::vector<cgsize_t> points;
};

struct CgnsContent {
  int cell_dim = 0, phys_dim = 0;
  CGNS_ENUMT(ZoneType_t) zone_type;
  cgsize_t size[3] = {0, 0, 0};
  std::vector<double> x, y;
  std::vector<CgnsSection> sections;
  std::vector<CgnsBc> bcs;
  CGNS_ENUMT(GridLocation_t) solution_location;
  std::vector<std::string> field_names;
  std::map<std::string, std::vector<double>> fields;
  std::vector<int> region;
  std::string metadata;

  const CgnsSection* section(const std::string& name) const {
    for (const auto& s : sections)
      if (s.name == name) return &s;
    return nullptr;
  }
  // Every element of the cell sections (dimension 2), in element-number order.
  std::vector<std::vector<Index>> cells() const {
    std::vector<std::vector<Index>> out;
    for (const auto& s : sections)
      if (s.type == CGNS_ENUMV(TRI_3) || s.type == CGNS_ENUMV(QUAD_4) ||
          s.type == CGNS_ENUMV(NGON_n))
        out.insert(out.end(), s.elements.begin(), s.elements.end());
    return out;
  }
  // The nodes of element number e, whichever section holds it.
  std::vector<Index> element(cgsize_t e) const {
    for (const auto& s : sections)
      if (e >= s.start && e <= s.end) return s.elements[static_cast<std::size_t>(e - s.start)];
    ADD_FAILURE() << "no section holds element " << e;
    return {};
  }
};

#define CG(call) ASSERT_EQ((call), CG_OK) << cg_get_error()

void read_sections(int fn, CgnsContent& c) {
  int ns = 0;
  CG(cg_nsections(fn, 1, 1, &ns));
  for (int s = 1; s <= ns; ++s) {
    char name[33];
    CgnsSection sec;
    int nbndry = 0, parent = 0;
    CG(cg_section_read(fn, 1, 1, s, name, &sec.type, &sec.start, &sec.end, &nbndry, &parent));
    sec.name = name;
    cgsize_t data_size = 0;
    CG(cg_ElementDataSize(fn, 1, 1, s, &data_size));
    std::vector<cgsize_t> conn(static_cast<std::size_t>(data_size));
    const auto count = static_cast<std::size_t>(sec.end - sec.start + 1);
    std::vector<cgsize_t> offsets;
    if (sec.type == CGNS_ENUMV(NGON_n)) {
      offsets.resize(count + 1);
      CG(cg_poly_elements_read(fn, 1, 1, s, conn.data(), offsets.data(), nullptr));
    } else {
      int npe = 0;
      CG(cg_npe(sec.type, &npe));
      for (std::size_t k = 0; k <= count; ++k) offsets.push_back(static_cast<cgsize_t>(k) * npe);
      CG(cg_elements_read(fn, 1, 1, s, conn.data(), nullptr));
    }
    ASSERT_EQ(static_cast<std::size_t>(offsets.back()), conn.size()) << sec.name;
    for (std::size_t k = 0; k < count; ++k) {
      std::vector<Index> nodes;
      for (auto i = offsets[k]; i < offsets[k + 1]; ++i)
        nodes.push_back(static_cast<Index>(conn[static_cast<std::size_t>(i)] - 1));
      sec.elements.push_back(nodes);
    }
    c.sections.push_back(std::move(sec));
  }
}

void read_bcs(int fn, CgnsContent& c) {
  int nb = 0;
  CG(cg_nbocos(fn, 1, 1, &nb));
  for (int b = 1; b <= nb; ++b) {
    char name[33];
    CgnsBc bc;
    cgsize_t npnts = 0, normal_size = 0;
    int normal_index[2] = {0, 0}, ndataset = 0;
    CGNS_ENUMT(DataType_t) normal_type;
    CG(cg_boco_info(fn, 1, 1, b, name, &bc.type, &bc.point_set, &npnts, normal_index, &normal_size,
                    &normal_type, &ndataset));
    bc.name = name;
    bc.points.resize(static_cast<std::size_t>(npnts));
    CG(cg_boco_read(fn, 1, 1, b, bc.points.data(), nullptr));
    CG(cg_boco_gridlocation_read(fn, 1, 1, b, &bc.location));
    c.bcs.push_back(std::move(bc));
  }
}

void read_solution(int fn, CgnsContent& c) {
  int nsols = 0;
  CG(cg_nsols(fn, 1, 1, &nsols));
  ASSERT_EQ(nsols, 1);
  char name[33];
  CG(cg_sol_info(fn, 1, 1, 1, name, &c.solution_location));
  EXPECT_STREQ(name, "FlowSolution");
  int nf = 0;
  CG(cg_nfields(fn, 1, 1, 1, &nf));
  const cgsize_t rmin = 1, rmax = c.size[1];
  for (int f = 1; f <= nf; ++f) {
    CGNS_ENUMT(DataType_t) type;
    CG(cg_field_info(fn, 1, 1, 1, f, &type, name));
    c.field_names.push_back(name);
    if (std::string(name) == "region") {
      EXPECT_EQ(type, CGNS_ENUMV(Integer));
      c.region.resize(static_cast<std::size_t>(rmax));
      CG(cg_field_read(fn, 1, 1, 1, name, CGNS_ENUMV(Integer), &rmin, &rmax, c.region.data()));
    } else {
      EXPECT_EQ(type, CGNS_ENUMV(RealDouble)) << name;
      auto& v = c.fields[name];
      v.resize(static_cast<std::size_t>(rmax));
      CG(cg_field_read(fn, 1, 1, 1, name, CGNS_ENUMV(RealDouble), &rmin, &rmax, v.data()));
    }
  }
}

void read_cgns_into(const std::filesystem::path& path, CgnsContent& c) {
  int fn = 0;
  CG(cg_open(path.string().c_str(), CG_MODE_READ, &fn));
  int nbases = 0, nzones = 0;
  CG(cg_nbases(fn, &nbases));
  ASSERT_EQ(nbases, 1);
  char name[33];
  CG(cg_base_read(fn, 1, name, &c.cell_dim, &c.phys_dim));
  CG(cg_nzones(fn, 1, &nzones));
  ASSERT_EQ(nzones, 1);
  CG(cg_zone_read(fn, 1, 1, name, c.size));
  CG(cg_zone_type(fn, 1, 1, &c.zone_type));
  const cgsize_t rmin = 1, rmax = c.size[0];
  c.x.resize(static_cast<std::size_t>(rmax));
  c.y.resize(static_cast<std::size_t>(rmax));
  CG(cg_coord_read(fn, 1, 1, "CoordinateX", CGNS_ENUMV(RealDouble), &rmin, &rmax, c.x.data()));
  CG(cg_coord_read(fn, 1, 1, "CoordinateY", CGNS_ENUMV(RealDouble), &rmin, &rmax, c.y.data()));
  read_sections(fn, c);
  read_bcs(fn, c);
  read_solution(fn, c);
  CG(cg_goto(fn, 1, "end"));
  int nd = 0;
  CG(cg_ndescriptors(&nd));
  for (int d = 1; d <= nd; ++d) {
    char* text = nullptr;
    CG(cg_descriptor_read(d, name, &text));
    if (std::string(name) == "HymeshMetadata") c.metadata = text;
    cg_free(text);
  }
  CG(cg_close(fn));
}

CgnsContent read_cgns(const std::filesystem::path& path) {
  CgnsContent c;
  read_cgns_into(path, c);
  return c;
}

// For each cell of the file, the mesh cell with the same node sequence; every mesh cell once.
std::vector<Index> match_cells(const CgnsContent& c, const Mesh& m) {
  std::map<std::vector<Index>, Index> by_nodes;
  for (Index k = 0; k < m.num_cells(); ++k) {
    const auto cell = m.cell(k);
    by_nodes[std::vector<Index>(cell.begin(), cell.end())] = k;
  }
  std::vector<Index> match;
  std::vector<bool> seen(static_cast<std::size_t>(m.num_cells()), false);
  for (const auto& cell : c.cells()) {
    const auto it = by_nodes.find(cell);
    if (it == by_nodes.end()) {
      ADD_FAILURE() << "a file cell is no mesh cell";
      return {};
    }
    EXPECT_FALSE(seen[static_cast<std::size_t>(it->second)])
        << "mesh cell " << it->second << " written twice";
    seen[static_cast<std::size_t>(it->second)] = true;
    match.push_back(it->second);
  }
  EXPECT_EQ(match.size(), static_cast<std::size_t>(m.num_cells()));
  return match;
}

// Bit-exact comparison (keeps -0 and denormals apart from 0).
void expect_field(const CgnsContent& c, const std::string& name, const CellField& f, int component,
                  const std::vector<Index>& match) {
  ASSERT_TRUE(c.fields.count(name)) << name;
  const auto& v = c.fields.at(name);
  ASSERT_EQ(v.size(), match.size()) << name;
  for (std::size_t k = 0; k < match.size(); ++k)
    ASSERT_EQ(std::bit_cast<std::uint64_t>(v[k]),
              std::bit_cast<std::uint64_t>(
                  f.values[static_cast<std::size_t>(match[k] * f.components + component)]))
        << name << " file cell " << k;
}

// The mesh, sections, boundary conditions and region of `c` against `d` (fields are the caller's);
// returns the cell match.
std::vector<Index> expect_mesh(const CgnsContent& c, const MeshData& d) {
  const Mesh& m = d.mesh;
  EXPECT_EQ(c.cell_dim, 2);
  EXPECT_EQ(c.phys_dim, 2);
  EXPECT_EQ(c.zone_type, CGNS_ENUMV(Unstructured));
  EXPECT_EQ(c.size[0], m.num_points());
  EXPECT_EQ(c.size[1], m.num_cells());
  for (Index p = 0; p < m.num_points(); ++p) {
    EXPECT_EQ(c.x[static_cast<std::size_t>(p)], m.points[static_cast<std::size_t>(p)].x);
    EXPECT_EQ(c.y[static_cast<std::size_t>(p)], m.points[static_cast<std::size_t>(p)].y);
  }
  Index tri = 0, quad = 0, poly = 0;
  for (Index k = 0; k < m.num_cells(); ++k)
    (m.cell_size(k) == 3 ? tri : m.cell_size(k) == 4 ? quad : poly) += 1;
  // One polygon makes every cell section NGON_n, boundaries then being listed by vertex.
  const bool ngon = poly > 0;
  const std::vector<std::tuple<const char*, Index, CGNS_ENUMT(ElementType_t)>> expected = {
      {"Triangles", tri, ngon ? CGNS_ENUMV(NGON_n) : CGNS_ENUMV(TRI_3)},
      {"Quadrilaterals", quad, ngon ? CGNS_ENUMV(NGON_n) : CGNS_ENUMV(QUAD_4)},
      {"Polygons", poly, CGNS_ENUMV(NGON_n)}};
  cgsize_t next = 1;
  for (const auto& [name, count, type] : expected) {
    const CgnsSection* s = c.section(name);
    if (count == 0) {
      EXPECT_EQ(s, nullptr) << name;
      continue;
    }
    if (s == nullptr) {
      ADD_FAILURE() << "no section " << name;
      continue;
    }
    EXPECT_EQ(s->type, type) << name;
    EXPECT_EQ(s->start, next) << name;
    EXPECT_EQ(s->end - s->start + 1, count) << name;
    next = s->end + 1;
  }
  const std::vector<Index> match = match_cells(c, m);
  if (match.empty()) return match;
  for (std::size_t k = 0; k < match.size(); ++k)
    EXPECT_EQ(c.region[k], static_cast<int>(m.cell_region[static_cast<std::size_t>(match[k])]));
  EXPECT_EQ(c.solution_location, CGNS_ENUMV(CellCenter));

  // One BC per marker that has edges, its point list the marker's edges in order.
  std::size_t used = 0;
  for (std::size_t mk = 0; mk < m.markers.size(); ++mk) {
    std::vector<std::vector<Index>> edges;
    for (const BoundaryEdge& e : m.boundary)
      if (e.marker == static_cast<int>(mk)) edges.push_back({e.a, e.b});
    const auto bc = std::find_if(c.bcs.begin(), c.bcs.end(),
                                 [&](const CgnsBc& b) { return b.name == m.markers[mk]; });
    if (edges.empty()) {
      EXPECT_EQ(bc, c.bcs.end()) << m.markers[mk] << " has no edges but a BC";
      continue;
    }
    ++used;
    if (bc == c.bcs.end()) {
      ADD_FAILURE() << "no BC for marker " << m.markers[mk];
      continue;
    }
    EXPECT_EQ(bc->point_set, CGNS_ENUMV(PointList));
    if (ngon) {
      // The marker's nodes in the order its edges reach them, no section of its own.
      std::vector<cgsize_t> nodes;
      for (const auto& e : edges)
        for (Index v : e)
          if (std::find(nodes.begin(), nodes.end(), v + 1) == nodes.end()) nodes.push_back(v + 1);
      EXPECT_EQ(bc->location, CGNS_ENUMV(Vertex)) << bc->name;
      EXPECT_EQ(bc->points, nodes) << bc->name;
      EXPECT_EQ(c.section(bc->name), nullptr) << bc->name;
      continue;
    }
    EXPECT_EQ(bc->location, CGNS_ENUMV(EdgeCenter));
    const CgnsSection* s = c.section(bc->name);
    if (bc->points.size() != edges.size() || s == nullptr) {
      ADD_FAILURE() << bc->name << ": " << bc->points.size() << " points for " << edges.size()
                    << " edges, section " << (s ? "present" : "missing");
      continue;
    }
    EXPECT_EQ(s->type, CGNS_ENUMV(BAR_2));
    for (std::size_t k = 0; k < edges.size(); ++k)
      EXPECT_EQ(c.element(bc->points[k]), edges[k]) << bc->name << " " << k;
  }
  EXPECT_EQ(c.bcs.size(), used);
  return match;
}

class CgnsWriter : public hymesh::testing::ScratchDir {};

// The mixed fixture with its pentagon cut into a quad and a triangle (the hanging node 4 made a
// corner of both): triangles and quads only, so fixed-size sections. The new triangle's field
// values are the pentagon's plus one half.
MeshData tri_quad_mesh_data() {
  MeshData d = mixed_mesh_data();
  Mesh& m = d.mesh;
  const std::vector<Region> region = m.cell_region;
  m.cell_offsets = {0};
  m.cell_nodes.clear();
  m.cell_region.clear();
  m.add_cell({0, 1, 7}, region[0]);
  m.add_cell({0, 7, 6}, region[1]);
  m.add_cell({1, 2, 4, 7}, region[2]);
  m.add_cell({7, 4, 8}, region[2]);
  m.add_cell({2, 3, 5, 4}, region[3]);
  m.add_cell({4, 5, 9, 8}, region[4]);
  for (CellField& f : d.fields) {
    const auto at = f.values.begin() + 3 * f.components;
    std::vector<double> copy(f.values.begin() + 2 * f.components, at);
    for (double& v : copy) v += 0.5;
    f.values.insert(at, copy.begin(), copy.end());
  }
  return d;
}

TEST_F(CgnsWriter, TrianglesAndQuadsAsFixedSizeSectionsWithBar2Boundaries) {
  const MeshData d = tri_quad_mesh_data();
  write_mesh_file(path("tq.cgns"), d);
  const CgnsContent c = read_cgns(path("tq.cgns"));
  const std::vector<Index> match = expect_mesh(c, d);
  ASSERT_FALSE(match.empty());
  EXPECT_EQ(c.section("Triangles")->elements.size(), 3u);
  EXPECT_EQ(c.section("Quadrilaterals")->elements.size(), 3u);
  EXPECT_EQ(c.section("Polygons"), nullptr);
  // Cells 1..6, then the markers' edges: wall 7..9, outflow 10..11, farfield 12..15.
  EXPECT_EQ(c.section("wall")->start, 7);
  EXPECT_EQ(c.section("farfield")->end, 15);
  expect_field(c, "pressure", d.fields[0], 0, match);
  for (int k = 0; k < 4; ++k) expect_field(c, fmt::format("state_{}", k), d.fields[1], k, match);
}

TEST_F(CgnsWriter, MixedMeshReadBackByTheCgnsLibrary) {
  const MeshData d = mixed_mesh_data();
  write_mesh_file(path("m.cgns"), d);
  EXPECT_EQ(files(), std::vector<std::string>{"m.cgns"});
  const CgnsContent c = read_cgns(path("m.cgns"));
  const std::vector<Index> match = expect_mesh(c, d);
  ASSERT_FALSE(match.empty());
  // Two triangles, two quads and the pentagon, grouped in that order, all NGON_n.
  EXPECT_EQ(c.section("Triangles")->elements.size(), 2u);
  EXPECT_EQ(c.section("Quadrilaterals")->elements.size(), 2u);
  ASSERT_EQ(c.section("Polygons")->elements.size(), 1u);
  EXPECT_EQ(c.section("Polygons")->type, CGNS_ENUMV(NGON_n));
  EXPECT_EQ(c.section("Polygons")->elements[0], (std::vector<Index>{1, 2, 4, 8, 7}));
  // Fields without a SIDS name keep theirs, one array per component.
  EXPECT_EQ(c.field_names, (std::vector<std::string>{"region", "pressure", "state_0", "state_1",
                                                     "state_2", "state_3"}));
  expect_field(c, "pressure", d.fields[0], 0, match);
  for (int k = 0; k < 4; ++k) expect_field(c, fmt::format("state_{}", k), d.fields[1], k, match);
  // Without flow kinds the BCType comes from the mesher's marker names.
  std::map<std::string, CGNS_ENUMT(BCType_t)> types;
  for (const auto& b : c.bcs) types[b.name] = b.type;
  EXPECT_EQ(types.at("wall"), CGNS_ENUMV(BCWall));
  EXPECT_EQ(types.at("farfield"), CGNS_ENUMV(BCFarfield));
  EXPECT_EQ(types.at("outflow \xc3\xbc"), CGNS_ENUMV(BCTypeUserDefined));
  EXPECT_EQ(c.metadata, "case = mixed \xc3\xbcnicode\nnote = <&\"'> in xml\na_last = order kept\n");
}

TEST_F(CgnsWriter, BoundaryTypesFromTheFlowKinds) {
  const std::vector<std::pair<std::string, CGNS_ENUMT(BCType_t)>> kinds = {
      {"slip_wall", CGNS_ENUMV(BCWallInviscid)},
      {"symmetry", CGNS_ENUMV(BCSymmetryPlane)},
      {"farfield", CGNS_ENUMV(BCFarfield)},
      {"supersonic_inflow", CGNS_ENUMV(BCInflowSupersonic)},
      {"supersonic_outflow", CGNS_ENUMV(BCOutflowSupersonic)},
      {"subsonic_inflow", CGNS_ENUMV(BCInflowSubsonic)},
      {"subsonic_outflow", CGNS_ENUMV(BCOutflowSubsonic)},
      {"dirichlet", CGNS_ENUMV(BCTypeUserDefined)}};
  for (const auto& [kind, type] : kinds) {
    MeshData d = mixed_mesh_data();
    // The kind overrides the marker's name: "farfield" is given each kind in turn.
    d.metadata.emplace_back(std::string(kMetaBoundaryKindPrefix) + "farfield", kind);
    d.metadata.emplace_back(std::string(kMetaBoundaryKindPrefix) + "wall", "slip_wall");
    write_mesh_file(path("k.cgns"), d);
    const CgnsContent c = read_cgns(path("k.cgns"));
    for (const auto& b : c.bcs) {
      if (b.name == "farfield") {
        EXPECT_EQ(b.type, type) << kind;
      } else if (b.name == "wall") {
        EXPECT_EQ(b.type, CGNS_ENUMV(BCWallInviscid));
      }
    }
  }
}

// A solution's fields as hymesh solve names them, with conserved's density equal to rho.
MeshData solution_like() {
  MeshData d = mixed_mesh_data();
  d.fields.clear();
  const std::size_t nc = 5;
  for (const char* name : {"rho", "u", "v", "p", "mach"}) {
    CellField f{name, 1, {}};
    for (std::size_t k = 0; k < nc; ++k)
      f.values.push_back(static_cast<double>(d.fields.size()) + 0.125 * static_cast<double>(k) +
                         1.0);
    d.fields.push_back(f);
  }
  CellField cons{"conserved", 4, {}};
  for (std::size_t k = 0; k < nc; ++k)
    for (int j = 0; j < 4; ++j)
      cons.values.push_back(j == 0 ? d.fields[0].values[k] : 10.0 * j + static_cast<double>(k));
  d.fields.push_back(cons);
  return d;
}

TEST_F(CgnsWriter, SolutionFieldsUnderTheirSidsNames) {
  const MeshData d = solution_like();
  write_mesh_file(path("s.cgns"), d);
  const CgnsContent c = read_cgns(path("s.cgns"));
  const std::vector<Index> match = expect_mesh(c, d);
  ASSERT_FALSE(match.empty());
  EXPECT_EQ(c.field_names, (std::vector<std::string>{"region", "Density", "VelocityX", "VelocityY",
                                                     "Pressure", "Mach", "MomentumX", "MomentumY",
                                                     "EnergyStagnationDensity"}));
  expect_field(c, "Density", d.fields[0], 0, match);
  expect_field(c, "VelocityX", d.fields[1], 0, match);
  expect_field(c, "VelocityY", d.fields[2], 0, match);
  expect_field(c, "Pressure", d.fields[3], 0, match);
  expect_field(c, "Mach", d.fields[4], 0, match);
  expect_field(c, "Density", d.fields[5], 0, match);
  expect_field(c, "MomentumX", d.fields[5], 1, match);
  expect_field(c, "MomentumY", d.fields[5], 2, match);
  expect_field(c, "EnergyStagnationDensity", d.fields[5], 3, match);
}

// Refused writes name the file and leave nothing under its name (nor a temporary), and an
// earlier file of that name stays as it was.
void expect_refused(const std::filesystem::path& p, const MeshData& d, const std::string& reason) {
  try {
    write_mesh_file(p, d);
    ADD_FAILURE() << "no error for: " << reason;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p.string()), std::string::npos) << what;
    EXPECT_NE(what.find(reason), std::string::npos) << what;
  }
}

TEST_F(CgnsWriter, RefusesWhatItCannotWriteAndLeavesNoFile) {
  MeshData unmarked = mixed_mesh_data();
  unmarked.mesh.boundary[2].marker = kNoMarker;
  expect_refused(path("a.cgns"), unmarked, "boundary edge 2 (2-3) has no marker");
  MeshData long_name = mixed_mesh_data();
  long_name.mesh.markers[0] = std::string(33, 'w');
  expect_refused(path("a.cgns"), long_name, "is not a CGNS node name");
  MeshData reserved = mixed_mesh_data();
  reserved.mesh.markers[0] = "Polygons";
  expect_refused(path("a.cgns"), reserved, "the name of a section the writer makes itself");
  MeshData clash = solution_like();
  clash.fields[5].values[4] += 1.0;  // conserved density no longer rho in cell 1
  expect_refused(path("a.cgns"), clash,
                 "fields 'rho' and 'conserved' both map to CGNS array 'Density'");
  MeshData lines = mixed_mesh_data();
  lines.metadata.emplace_back("note2", "two\nlines");
  expect_refused(path("a.cgns"), lines, "metadata 'note2' has a line break");
  MeshData region = mixed_mesh_data();
  region.fields[0].name = "region";
  expect_refused(path("a.cgns"), region, "cannot be written as CGNS array 'region'");
  EXPECT_TRUE(files().empty());

  write_mesh_file(path("a.cgns"), mixed_mesh_data());
  std::ifstream in(path("a.cgns"), std::ios::binary);
  std::stringstream before;
  before << in.rdbuf();
  expect_refused(path("a.cgns"), unmarked, "has no marker");
  std::ifstream again(path("a.cgns"), std::ios::binary);
  std::stringstream after;
  after << again.rdbuf();
  EXPECT_EQ(before.str(), after.str());
  EXPECT_EQ(files(), std::vector<std::string>{"a.cgns"});
}

// What read_cgns gives back against what was written: the same points, the same cells (in the
// file's order), regions, fields bit for bit, markers with edges and their directed edges, and
// the metadata with the boundary kinds that the BCTypes name.
void expect_read_back(const MeshData& r, const MeshData& d,
                      const std::vector<std::pair<std::string, std::string>>& kinds) {
  const Mesh& a = r.mesh;
  const Mesh& m = d.mesh;
  ASSERT_EQ(a.points.size(), m.points.size());
  for (std::size_t p = 0; p < m.points.size(); ++p) {
    EXPECT_EQ(a.points[p].x, m.points[p].x);
    EXPECT_EQ(a.points[p].y, m.points[p].y);
  }
  std::map<std::vector<Index>, Index> by_nodes;
  for (Index k = 0; k < m.num_cells(); ++k)
    by_nodes[std::vector<Index>(m.cell(k).begin(), m.cell(k).end())] = k;
  ASSERT_EQ(a.num_cells(), m.num_cells());
  std::vector<Index> match;
  for (Index k = 0; k < a.num_cells(); ++k) {
    const auto it = by_nodes.find(std::vector<Index>(a.cell(k).begin(), a.cell(k).end()));
    ASSERT_NE(it, by_nodes.end()) << "read cell " << k << " is no written cell";
    match.push_back(it->second);
    EXPECT_EQ(a.cell_region[static_cast<std::size_t>(k)],
              m.cell_region[static_cast<std::size_t>(it->second)]);
  }
  ASSERT_EQ(r.fields.size(), d.fields.size());
  for (std::size_t f = 0; f < d.fields.size(); ++f) {
    EXPECT_EQ(r.fields[f].name, d.fields[f].name);
    ASSERT_EQ(r.fields[f].components, d.fields[f].components) << d.fields[f].name;
    const int nk = d.fields[f].components;
    for (std::size_t k = 0; k < match.size(); ++k)
      for (int j = 0; j < nk; ++j)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(r.fields[f].values[k * nk + j]),
                  std::bit_cast<std::uint64_t>(
                      d.fields[f].values[static_cast<std::size_t>(match[k] * nk + j)]))
            << d.fields[f].name << " cell " << k;
  }
  std::map<std::string, std::vector<std::array<Index, 2>>> written, read;
  for (const BoundaryEdge& e : m.boundary)
    written[m.markers[static_cast<std::size_t>(e.marker)]].push_back({e.a, e.b});
  for (const BoundaryEdge& e : a.boundary)
    read[a.markers[static_cast<std::size_t>(e.marker)]].push_back({e.a, e.b});
  for (auto& [name, edges] : written) std::sort(edges.begin(), edges.end());
  for (auto& [name, edges] : read) std::sort(edges.begin(), edges.end());
  EXPECT_EQ(read, written);
  auto metadata = d.metadata;
  for (const auto& [marker, kind] : kinds)
    if (std::find(metadata.begin(), metadata.end(),
                  std::pair{std::string(kMetaBoundaryKindPrefix) + marker, kind}) == metadata.end())
      metadata.emplace_back(std::string(kMetaBoundaryKindPrefix) + marker, kind);
  auto sorted = [](auto v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(sorted(r.metadata), sorted(metadata));
}

TEST_F(CgnsWriter, ReadBackGivesWhatWasWritten) {
  for (const MeshData& d : {mixed_mesh_data(), tri_quad_mesh_data(), solution_like()}) {
    write_mesh_file(path("r.cgns"), d);
    // farfield's BCFarfield is the farfield kind; BCWall and the user-defined type name none.
    expect_read_back(read_mesh_file(path("r.cgns")), d, {{"farfield", "farfield"}});
  }
}

TEST_F(CgnsWriter, ReadRefusesWhatItDoesNotReadNamingTheFile) {
  { std::ofstream(path("text.cgns")) << "not a CGNS file\n"; }
  for (const char* name : {"text.cgns", "absent.cgns"}) {
    try {
      read_mesh_file(path(name));
      ADD_FAILURE() << name;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path(name).string()), std::string::npos) << e.what();
    }
  }
  // A 3D base, written with the library itself.
  int fn = 0, B = 0;
  ASSERT_EQ(cg_open(path("volume.cgns").string().c_str(), CG_MODE_WRITE, &fn), CG_OK);
  ASSERT_EQ(cg_base_write(fn, "b", 3, 3, &B), CG_OK);
  ASSERT_EQ(cg_close(fn), CG_OK);
  try {
    read_mesh_file(path("volume.cgns"));
    ADD_FAILURE() << "3D base read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cell dimension 3"), std::string::npos) << e.what();
  }
}

TEST_F(CgnsWriter, UnwritableFolderIsAnErrorNamingTheFile) {
  expect_refused(path("missing/m.cgns"), mixed_mesh_data(), "CGNS: creating the file");
  // The final name is a non-empty folder: the file is written under its temporary name, the
  // rename fails, and the temporary goes.
  std::filesystem::create_directories(path("busy.cgns") / "inside");
  expect_refused(path("busy.cgns"), mixed_mesh_data(), "cannot rename temporary file into place");
  EXPECT_EQ(files(), std::vector<std::string>{"busy.cgns"});
}

int run(const std::string& args) {
  const std::string cmd = std::string(HYMESH_BINARY) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The program's own output: a meshed case (triangles, quads and polygons) through hymesh convert.
TEST_F(CgnsWriter, ConvertOfAMeshedCase) {
  const std::string src = HYMESH_SOURCE_DIR;
  ASSERT_EQ(run(fmt::format("mesh {}/cases/naca0012 -o {}", src, path("mesh").string())), 0);
  ASSERT_EQ(
      run(fmt::format("convert {} {}", path("mesh/mesh.h5").string(), path("mesh.cgns").string())),
      0);
  const MeshData d = read_hdf5(path("mesh/mesh.h5"));
  const CgnsContent c = read_cgns(path("mesh.cgns"));
  ASSERT_NE(c.section("Triangles"), nullptr);
  ASSERT_NE(c.section("Quadrilaterals"), nullptr);
  ASSERT_NE(c.section("Polygons"), nullptr);
  EXPECT_FALSE(expect_mesh(c, d).empty());
  EXPECT_EQ(c.field_names, std::vector<std::string>{"region"});
  for (const auto& b : c.bcs)
    EXPECT_EQ(b.type, b.name == "wall" ? CGNS_ENUMV(BCWall) : CGNS_ENUMV(BCFarfield)) << b.name;
}

// hymesh solve writes solution.cgns beside solution.h5: the same mesh and values, the markers'
// BCTypes from the case's [flow.boundary] kinds. Two iterations suffice (exit 3: not converged).
TEST_F(CgnsWriter, SolveWritesTheSolutionAsTheH5HasIt) {
  const std::string src = HYMESH_SOURCE_DIR;
  const int rc =
      run(fmt::format("solve {}/cases/step_m2 -o {} --iterations 2 --threads 1 --no-plots", src,
                      path("run").string()));
  ASSERT_TRUE(rc == 0 || rc == 3) << rc;
  const MeshData d = read_hdf5(path("run/solution.h5"));
  const CgnsContent c = read_cgns(path("run/solution.cgns"));
  ASSERT_NE(c.section("Polygons"), nullptr);
  const std::vector<Index> match = expect_mesh(c, d);
  ASSERT_FALSE(match.empty());
  const std::map<std::string, std::pair<std::string, int>> from = {
      {"Density", {"rho", 0}},         {"VelocityX", {"u", 0}},
      {"VelocityY", {"v", 0}},         {"Pressure", {"p", 0}},
      {"Mach", {"mach", 0}},           {"MomentumX", {"conserved", 1}},
      {"MomentumY", {"conserved", 2}}, {"EnergyStagnationDensity", {"conserved", 3}}};
  EXPECT_EQ(c.fields.size(), from.size());
  for (const auto& [name, source] : from) {
    const CellField* f = d.find_field(source.first);
    ASSERT_NE(f, nullptr) << source.first;
    expect_field(c, name, *f, source.second, match);
  }
  std::map<std::string, CGNS_ENUMT(BCType_t)> types;
  for (const auto& b : c.bcs) types[b.name] = b.type;
  EXPECT_EQ(types, (std::map<std::string, CGNS_ENUMT(BCType_t)>{
                       {"inflow", CGNS_ENUMV(BCInflowSupersonic)},
                       {"outflow", CGNS_ENUMV(BCOutflowSupersonic)},
                       {"wall", CGNS_ENUMV(BCWallInviscid)},
                       {"top", CGNS_ENUMV(BCWallInviscid)}}));
  EXPECT_NE(c.metadata.find("boundary_kind.inflow = supersonic_inflow\n"), std::string::npos)
      << c.metadata;
  // Read back by hymesh: the .h5's mesh and fields, and a solve on it from --mesh.
  expect_read_back(read_mesh_file(path("run/solution.cgns")), d, {});
  const int again = run(
      fmt::format("solve {}/cases/step_m2 --mesh {} -o {} --iterations 1 --threads 1 --no-plots",
                  src, path("run/solution.cgns").string(), path("again").string()));
  ASSERT_TRUE(again == 0 || again == 3) << again;
  EXPECT_EQ(read_hdf5(path("again/solution.h5")).mesh.num_cells(), d.mesh.num_cells());
}

}  // namespace
