#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/validity.hpp"
#include "io_test_support.hpp"

namespace hymesh {
namespace {

using test::TempDir;

const std::filesystem::path kNaca = std::filesystem::path(HYMESH_TEST_DATA) / "mesh_NACA0012_inv.su2";

// Shoelace area enclosed by the boundary edges of one marker (positive when they run
// counter-clockwise).
double marker_area(const Mesh& m, const std::string& name) {
  const int id = m.find_marker(name);
  double twice = 0.0;
  for (const auto& e : m.boundary)
    if (e.marker == id) twice += cross(m.points[e.a], m.points[e.b]);
  return 0.5 * twice;
}

TEST(IoSu2, ReadsSu2sOwnNaca0012Mesh) {
  const MeshData d = read_su2(kNaca);
  const Mesh& m = d.mesh;
  EXPECT_EQ(m.num_points(), 5233);
  EXPECT_EQ(m.num_cells(), 10216);
  EXPECT_EQ(test::count_cells_of_size(m, 3), 10216);
  ASSERT_EQ(m.markers, (std::vector<std::string>{"airfoil", "farfield"}));
  EXPECT_EQ(test::edges_of_marker(m, "airfoil"), 200);
  EXPECT_EQ(test::edges_of_marker(m, "farfield"), 50);
  for (Index c = 0; c < m.num_cells(); ++c) ASSERT_GT(cell_area(m, c), 0.0) << "cell " << c;

  const Faces f = build_faces(m);
  EXPECT_EQ(f.num_faces() - f.num_interior, 250);
  // Each boundary face runs counter-clockwise around its cell; the marker edge must agree.
  std::size_t agree = 0;
  for (Index k = f.num_interior; k < f.num_faces(); ++k)
    for (const auto& e : m.boundary)
      if (e.a == f.nodes[k][0] && e.b == f.nodes[k][1]) ++agree;
  EXPECT_EQ(agree, 250u);

  // Domain on the left: the far-field circle (r = 20, 50 sides) runs counter-clockwise, the
  // airfoil (a hole) clockwise.
  const double circle = 0.5 * 50 * 400.0 * std::sin(2.0 * std::numbers::pi / 50);
  EXPECT_NEAR(marker_area(m, "farfield"), circle, 1e-6 * circle);
  EXPECT_LT(marker_area(m, "airfoil"), -0.05);
  EXPECT_GT(marker_area(m, "airfoil"), -0.1);  // NACA0012 area is about 0.0822 c^2

  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok()) << v.summary();
  EXPECT_EQ(d.find_field("anything"), nullptr);
}

TEST(IoSu2, Naca0012RoundTripsThroughSu2AndGmshExactly) {
  const TempDir dir;
  const MeshData d = read_su2(kNaca);
  write_su2(dir / "again.su2", d);
  const MeshData back = read_su2(dir / "again.su2");
  test::expect_same_mesh(d.mesh, back.mesh);
  write_gmsh(dir / "again.msh", back);
  const MeshData via_gmsh = read_gmsh(dir / "again.msh");
  test::expect_same_mesh(d.mesh, via_gmsh.mesh);
  // read_mesh_file / write_mesh_file pick the same functions by extension.
  write_mesh_file(dir / "third.su2", via_gmsh);
  test::expect_same_mesh(d.mesh, read_mesh_file(dir / "third.su2").mesh);
}

TEST(IoSu2, MixedMeshKeepsQuadsSplitsPolygonsAndKeepsArea) {
  const TempDir dir;
  const MeshData d = test::mixed_mesh();
  write_su2(dir / "mixed.su2", d);
  const MeshData back = read_su2(dir / "mixed.su2");
  const Mesh& m = back.mesh;
  EXPECT_EQ(test::count_cells_of_size(m, 4), 3);  // quads stay quads
  EXPECT_EQ(test::count_cells_of_size(m, 3), 5 + 3);  // the pentagon became three triangles
  EXPECT_EQ(m.num_cells(), 11);
  EXPECT_DOUBLE_EQ(test::total_area(m), 6.0);
  for (Index c = 0; c < m.num_cells(); ++c) EXPECT_GT(cell_area(m, c), 0.0) << "cell " << c;
  EXPECT_EQ(m.points, d.mesh.points);
  EXPECT_EQ(m.markers, d.mesh.markers);  // including "symmetry", which has no edges
  for (const auto& name : d.mesh.markers)
    EXPECT_EQ(test::edges_of_marker(m, name), test::edges_of_marker(d.mesh, name)) << name;
  // SU2 carries no regions or fields.
  EXPECT_TRUE(back.fields.empty());
  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok()) << v.summary();
}

TEST(IoSu2, ReadsCommentsBlanksSpacedKeywordsAndOptionalIndices) {
  const TempDir dir;
  const auto path = dir.write("square.su2",
                              "% a unit square as two triangles\n"
                              "\n"
                              "NDIME = 2   % trailing comment\n"
                              "NPOIN=4\n"
                              "0 0 0\n"
                              "1.0 0.0\n"
                              "  1e0\t1   2\r\n"
                              "0 1\n"
                              "NELEM =2\n"
                              "5 0 1 2 0\n"
                              "\n"
                              "% between elements\n"
                              "5 0 2 3\n"
                              "NMARK= 1\n"
                              "MARKER_TAG = outer\n"
                              "MARKER_ELEMS= 4\n"
                              "3 0 1\n3 1 2\n3 2 3\n3 3 0\n");
  const MeshData d = read_su2(path);
  EXPECT_EQ(d.mesh.num_points(), 4);
  EXPECT_EQ(d.mesh.num_cells(), 2);
  EXPECT_EQ(d.mesh.points[2], (Vec2{1.0, 1.0}));
  EXPECT_EQ(d.mesh.markers, std::vector<std::string>{"outer"});
  EXPECT_DOUBLE_EQ(test::total_area(d.mesh), 1.0);
  EXPECT_TRUE(check_mesh(d.mesh).ok()) << check_mesh(d.mesh).summary();
}

TEST(IoSu2, ReversesClockwiseCellsAndTurnsBoundaryEdgesDomainLeft) {
  const TempDir dir;
  // The square [0,2] x [0,1] as a clockwise quad and a clockwise triangle pair, boundary lines in
  // both directions.
  const auto path = dir.write("cw.su2",
                              "NDIME= 2\nNELEM= 3\n"
                              "9 0 4 5 1\n"   // clockwise quad [0,1] x [0,1]
                              "5 1 5 2\n"     // clockwise
                              "5 1 2 3\n"     // clockwise (2 = (2,1), 3 = (2,0))
                              "NPOIN= 6\n0 0\n1 0\n2 1\n2 0\n0 1\n1 1\n"
                              "NMARK= 2\nMARKER_TAG= bottom\nMARKER_ELEMS= 2\n3 0 1\n3 3 1\n"
                              "MARKER_TAG= rest\nMARKER_ELEMS= 4\n3 2 3\n3 5 2\n3 4 5\n3 0 4\n");
  const MeshData d = read_su2(path);
  const Mesh& m = d.mesh;
  for (Index c = 0; c < m.num_cells(); ++c) EXPECT_GT(cell_area(m, c), 0.0) << "cell " << c;
  ASSERT_EQ(d.metadata.size(), 1u);
  EXPECT_EQ(d.metadata[0].second, "3");
  EXPECT_DOUBLE_EQ(test::total_area(m), 2.0);
  // Every boundary edge now has the domain on its left, so the loop encloses +2.
  double twice = 0.0;
  for (const auto& e : m.boundary) twice += cross(m.points[e.a], m.points[e.b]);
  EXPECT_DOUBLE_EQ(0.5 * twice, 2.0);
  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok()) << v.summary();
}

TEST(IoSu2, CounterClockwiseInputIsNotReported) {
  const MeshData d = read_su2(kNaca);
  EXPECT_TRUE(d.metadata.empty());
}

}  // namespace
}  // namespace hymesh
