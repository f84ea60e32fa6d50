#include <gtest/gtest.h>

#include <array>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/validity.hpp"
#include "io_test_support.hpp"

namespace hymesh {
namespace {

using test::TempDir;

std::array<double, kNumRegions> area_by_region(const Mesh& m) {
  std::array<double, kNumRegions> a{};
  for (Index c = 0; c < m.num_cells(); ++c) a[static_cast<std::size_t>(m.cell_region[c])] += cell_area(m, c);
  return a;
}

TEST(IoGmsh, MixedMeshKeepsRegionsMarkersFieldsAndArea) {
  const TempDir dir;
  const MeshData d = test::mixed_mesh();
  write_gmsh(dir / "mixed.msh", d);
  const MeshData back = read_gmsh(dir / "mixed.msh");
  const Mesh& m = back.mesh;
  EXPECT_EQ(m.points, d.mesh.points);
  EXPECT_EQ(m.num_cells(), 11);
  EXPECT_EQ(test::count_cells_of_size(m, 4), 3);
  EXPECT_EQ(test::count_cells_of_size(m, 3), 8);
  EXPECT_DOUBLE_EQ(test::total_area(m), 6.0);
  const auto before = area_by_region(d.mesh), after = area_by_region(m);
  for (int r = 0; r < kNumRegions; ++r) EXPECT_DOUBLE_EQ(after[r], before[r]) << region_name(static_cast<Region>(r));
  EXPECT_EQ(m.markers, d.mesh.markers);
  for (const auto& name : d.mesh.markers)
    EXPECT_EQ(test::edges_of_marker(m, name), test::edges_of_marker(d.mesh, name)) << name;
  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok()) << v.summary();

  // Each piece of the pentagon carries the pentagon's field values; other cells keep theirs.
  ASSERT_EQ(back.fields.size(), 2u);
  const CellField* rho = back.find_field("density");
  const CellField* vel = back.find_field("velocity");
  ASSERT_NE(rho, nullptr);
  ASSERT_NE(vel, nullptr);
  EXPECT_EQ(vel->components, 2);
  // Cells keep their order, the pentagon's pieces in its place (cells 2, 3, 4).
  const std::vector<Index> parent{0, 1, 2, 2, 2, 3, 4, 5, 6, 7, 8};
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto p = static_cast<std::size_t>(parent[static_cast<std::size_t>(c)]);
    EXPECT_EQ(rho->values[static_cast<std::size_t>(c)], d.fields[0].values[p]) << "cell " << c;
    EXPECT_EQ(vel->values[2 * static_cast<std::size_t>(c) + 1], d.fields[1].values[2 * p + 1]) << "cell " << c;
    EXPECT_EQ(m.cell_region[c], d.mesh.cell_region[parent[static_cast<std::size_t>(c)]]) << "cell " << c;
  }
}

TEST(IoGmsh, MeshWithoutPolygonsRoundTripsExactly) {
  const TempDir dir;
  MeshData d = triangulate_cells(test::mixed_mesh());
  d.fields[0].values[3] = std::nan("");  // undefined values (a triangle's skew) survive too
  write_gmsh(dir / "tri.msh", d);
  const MeshData back = read_gmsh(dir / "tri.msh");
  test::expect_same_mesh(d.mesh, back.mesh);
  ASSERT_EQ(back.fields.size(), d.fields.size());
  for (std::size_t k = 0; k < d.fields.size(); ++k) {
    EXPECT_EQ(back.fields[k].name, d.fields[k].name);
    ASSERT_EQ(back.fields[k].values.size(), d.fields[k].values.size());
    for (std::size_t i = 0; i < d.fields[k].values.size(); ++i) {
      if (std::isnan(d.fields[k].values[i])) EXPECT_TRUE(std::isnan(back.fields[k].values[i]));
      else EXPECT_EQ(back.fields[k].values[i], d.fields[k].values[i]) << d.fields[k].name << " " << i;
    }
  }
}

// The lines of `text` between `begin` (exclusive) and the next `end`, starting at `from`.
std::vector<std::string> section_lines(const std::string& text, const std::string& begin, const std::string& end,
                                       std::size_t& from) {
  std::vector<std::string> out;
  std::istringstream in(text.substr(from));
  std::string line;
  bool inside = false;
  std::size_t used = 0;
  while (std::getline(in, line)) {
    used += line.size() + 1;
    if (!inside) {
      inside = line == begin;
      continue;
    }
    if (line == end) break;
    out.push_back(line);
  }
  from += used;
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> t;
  for (std::string w; in >> w;) t.push_back(w);
  return t;
}

TEST(IoGmsh, ElementDataListsEveryElementInElementsOrder) {
  // meshio (5.0.0) drops the tags of $ElementData entries and cuts the list into the $Elements
  // blocks in file order: each section must hold one entry per element, boundary lines included,
  // in exactly the order $Elements lists them.
  const TempDir dir;
  const MeshData d = test::mixed_mesh();
  write_gmsh(dir / "mixed.msh", d);
  std::ifstream file(dir / "mixed.msh");
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  std::size_t pos = 0;
  const auto elements = section_lines(text, "$Elements", "$EndElements", pos);
  ASSERT_FALSE(elements.empty());
  std::vector<long> order;
  std::vector<int> dim_of;
  for (std::size_t i = 1; i < elements.size();) {
    const auto head = split(elements[i]);
    ASSERT_EQ(head.size(), 4u) << elements[i];
    const int dim = std::stoi(head[0]);
    const long n = std::stol(head[3]);
    for (long k = 1; k <= n; ++k) {
      order.push_back(std::stol(split(elements[i + static_cast<std::size_t>(k)])[0]));
      dim_of.push_back(dim);
    }
    i += static_cast<std::size_t>(n) + 1;
  }
  const std::size_t cells = 11, edges = d.mesh.boundary.size();  // the pentagon is 3 triangles
  ASSERT_EQ(order.size(), cells + edges);
  // Regions are interleaved in the mesh, so file order is not tag order: the test has teeth.
  EXPECT_FALSE(std::is_sorted(order.begin(), order.end()));

  const std::vector<std::size_t> parent{0, 1, 2, 2, 2, 3, 4, 5, 6, 7, 8};  // the written cells' origins
  for (const CellField& f : d.fields) {
    const auto data = section_lines(text, "$ElementData", "$EndElementData", pos);
    ASSERT_GE(data.size(), 9u);
    EXPECT_EQ(data[1], "\"" + f.name + "\"");
    EXPECT_EQ(std::stol(data[7]), static_cast<long>(cells + edges)) << f.name;  // entry count tag
    ASSERT_EQ(data.size() - 8, order.size()) << f.name;
    const auto k = static_cast<std::size_t>(f.components);
    for (std::size_t e = 0; e < order.size(); ++e) {
      const auto t = split(data[8 + e]);
      ASSERT_EQ(t.size(), 1 + k) << data[8 + e];
      EXPECT_EQ(std::stol(t[0]), order[e]) << f.name << " entry " << e;
      for (std::size_t j = 0; j < k; ++j) {
        const double v = std::stod(t[1 + j]);
        if (dim_of[e] == 1) {
          EXPECT_TRUE(std::isnan(v)) << "line element " << order[e] << ": " << t[1 + j];
        } else {
          // Position e holds the exact value of the cell with tag order[e].
          const std::size_t c = parent.at(static_cast<std::size_t>(order[e] - 1));
          EXPECT_EQ(v, f.values[c * k + j]) << f.name << " element " << order[e];
        }
      }
    }
  }
}

TEST(IoGmsh, IgnoresElementDataOfLinesAndPointsAndRefusesUnknownElements) {
  const TempDir dir;
  // The unit square as two triangles (tags 1, 2), a point element (3) and boundary lines (4-7).
  const std::string mesh =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
      "$Nodes\n1 4 1 4\n2 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n$EndNodes\n"
      "$Elements\n3 7 1 7\n2 1 2 2\n1 1 2 3\n2 1 3 4\n0 1 15 1\n3 1\n"
      "1 1 1 4\n4 1 2\n5 2 3\n6 3 4\n7 4 1\n$EndElements\n";
  const std::string head = "$ElementData\n1\n\"rho\"\n1\n0\n3\n0\n1\n";
  // Lines and the point carry values (not NaN): they must not leak into the cells.
  const auto path = dir.write("lines.msh", mesh + head + "7\n4 9\n2 0.25\n3 8\n1 -0.5\n5 9\n6 9\n7 9\n$EndElementData\n");
  const MeshData d = read_gmsh(path);
  ASSERT_EQ(d.mesh.num_cells(), 2);
  ASSERT_EQ(d.fields.size(), 1u);
  EXPECT_EQ(d.fields[0].values, (std::vector<double>{-0.5, 0.25}));

  const auto bad = dir.write("unknown.msh", mesh + head + "2\n1 1\n8 2\n$EndElementData\n");
  try {
    read_gmsh(bad);
    ADD_FAILURE() << "element data for an undefined element accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown.msh:39"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("element 8"), std::string::npos) << e.what();
  }
}

TEST(IoGmsh, RecordsReversedClockwiseCellsUnderThePublicMetadataKey) {
  const TempDir dir;
  // One counter-clockwise and one clockwise triangle of the unit square.
  const auto path = dir.write("cw.msh",
                              "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                              "$Nodes\n1 4 1 4\n2 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n$EndNodes\n"
                              "$Elements\n1 2 1 2\n2 1 2 2\n1 1 2 3\n2 1 4 3\n$EndElements\n");
  const MeshData d = read_gmsh(path);
  ASSERT_EQ(d.metadata.size(), 1u);
  EXPECT_EQ(d.metadata[0].first, kMetaReorientedCells);
  EXPECT_EQ(d.metadata[0].second, "1");
  EXPECT_GT(cell_area(d.mesh, 1), 0.0);
}

// triangulate_cells, which write_gmsh applies to polygons, does what io.hpp says it does.
TEST(IoGmsh, TriangulationFansStrictlyConvexCellsAndEarClipsTheRest) {
  auto triangles = [](const MeshData& t) {
    std::vector<std::vector<Index>> out;
    for (Index c = 0; c < t.mesh.num_cells(); ++c) out.emplace_back(t.mesh.cell(c).begin(), t.mesh.cell(c).end());
    return out;
  };
  auto one_cell = [](std::initializer_list<Vec2> pts) {
    MeshData d;
    std::vector<Index> ids;
    for (Vec2 p : pts) ids.push_back(d.mesh.add_point(p));
    d.mesh.add_cell(ids, Region::background);
    return d;
  };
  // Strictly convex: the fan from the first node.
  EXPECT_EQ(triangles(triangulate_cells(one_cell({{0, 0}, {2, 0}, {3, 2}, {0, 1}}))),
            (std::vector<std::vector<Index>>{{0, 1, 2}, {0, 2, 3}}));
  // Node 1 hangs straight on the bottom side, so the fan from node 0 would start with the
  // zero-area (0, 1, 2). Ear clipping: the ears at 3 and 4 have the largest minimum angle (45
  // degrees, the first wins the tie), then the ear at 0 (26.6) beats (1, 2, 4) (18.4).
  EXPECT_EQ(triangles(triangulate_cells(one_cell({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}}))),
            (std::vector<std::vector<Index>>{{2, 3, 4}, {4, 0, 1}, {1, 2, 4}}));
  // Not simple counter-clockwise polygons: clockwise, self-crossing, a side folding back.
  for (const MeshData& d : {one_cell({{0, 0}, {0, 2}, {1, 2}, {2, 2}, {2, 0}}),
                            one_cell({{0, 0}, {2, 2}, {2, 0}, {0, 2}, {-1, 1}}),
                            one_cell({{0, 0}, {2, 0}, {1, 0}, {1, 1}, {0, 1}})})
    EXPECT_THROW(triangulate_cells(d), InputError);
}

TEST(IoGmsh, ReadsAFileWrittenByGmsh484) {
  // Point elements, parametric coordinates, no physical surface, an unnamed physical curve.
  const MeshData d = read_gmsh(std::filesystem::path(HYMESH_TEST_DATA) / "gmsh484_hole_quads.msh");
  const Mesh& m = d.mesh;
  EXPECT_EQ(m.num_points(), 175);
  EXPECT_EQ(m.num_cells(), 150);
  EXPECT_EQ(test::count_cells_of_size(m, 4), 150);
  EXPECT_EQ(test::edges_of_marker(m, "farfield"), 24);
  EXPECT_EQ(test::edges_of_marker(m, "physical_7"), 8);
  EXPECT_EQ(test::edges_of_marker(m, "wall"), 16);
  for (Index c = 0; c < m.num_cells(); ++c) {
    EXPECT_EQ(m.cell_region[c], Region::background);
    EXPECT_GT(cell_area(m, c), 0.0);
  }
  // The square minus the 16-gon inscribed in the hole of radius 0.5.
  const double hole = 0.5 * 16 * 0.25 * std::sin(2.0 * M_PI / 16);
  EXPECT_NEAR(test::total_area(m), 16.0 - hole, 1e-9);
  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok()) << v.summary();
  EXPECT_NO_THROW(build_faces(m));
}

TEST(IoGmsh, ReadsNodesAndElementsInAnyTagOrder) {
  const TempDir dir;
  // Sparse node tags listed out of order, cells listed out of tag order, no $Entities.
  const auto path = dir.write("order.msh",
                              "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                              "$Comments\nanything at all\n$EndComments\n"
                              "$Nodes\n2 4 10 40\n"
                              "2 1 0 2\n40\n10\n0 1 0\n0 0 0\n"
                              "2 1 0 2\n30\n20\n1 1 0\n1 0 0\n$EndNodes\n"
                              "$Elements\n2 6 1 6\n"
                              "2 1 2 2\n6 10 30 40\n5 10 20 30\n"
                              "1 9 1 4\n1 10 20\n2 20 30\n3 30 40\n4 40 10\n$EndElements\n");
  const MeshData d = read_gmsh(path);
  const Mesh& m = d.mesh;
  ASSERT_EQ(m.num_points(), 4);
  EXPECT_EQ(m.points[0], (Vec2{0, 0}));  // tag 10
  EXPECT_EQ(m.points[1], (Vec2{1, 0}));  // tag 20
  EXPECT_EQ(m.points[3], (Vec2{0, 1}));  // tag 40
  ASSERT_EQ(m.num_cells(), 2);
  EXPECT_EQ(std::vector<Index>(m.cell(0).begin(), m.cell(0).end()), (std::vector<Index>{0, 1, 2}));  // tag 5
  EXPECT_EQ(m.markers, std::vector<std::string>{"curve_9"});
  EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
}

TEST(IoGmsh, RefusesOtherVersionsAndBinary) {
  const TempDir dir;
  for (const char* header : {"2.2 0 8", "4.1 1 8", "4 0 8"}) {
    const auto path = dir.write("old.msh", std::string("$MeshFormat\n") + header + "\n$EndMeshFormat\n");
    try {
      read_gmsh(path);
      ADD_FAILURE() << header << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("only ASCII MSH 4.1 is supported"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("old.msh:2"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace hymesh
