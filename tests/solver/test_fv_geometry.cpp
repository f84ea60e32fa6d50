#include <gtest/gtest.h>

#include <cmath>

#include "hymesh/error.hpp"
#include "hymesh/fv_geometry.hpp"
#include "solver_test_meshes.hpp"

using namespace hymesh;

namespace {
void check_closed_cells(const Mesh& mesh) {
  const FvGeometry g = build_fv_geometry(mesh);
  double total = 0.0;
  for (Index c = 0; c < g.num_cells(); ++c) {
    total += g.area[c];
    Vec2 s{};
    for (Index k = g.cell_face_offsets[c]; k < g.cell_face_offsets[c + 1]; ++k) {
      const Index f = g.cell_faces[k];
      s += g.cell_face_sign[k] * g.length[f] * g.normal[f];
      // Outward normals: the face midpoint lies on the normal's side of the centroid.
      EXPECT_GT(g.cell_face_sign[k] * dot(g.face_center[f] - g.centroid[c], g.normal[f]), 0.0);
    }
    EXPECT_NEAR(s.x, 0.0, 1e-15);
    EXPECT_NEAR(s.y, 0.0, 1e-15);
  }
  EXPECT_NEAR(total, 1.0, 1e-13);
}
}  // namespace

TEST(FvGeometry, CellsAreClosedOnEveryMeshType) {
  check_closed_cells(test::quad_mesh());
  check_closed_cells(test::triangle_mesh());
  check_closed_cells(test::polygon_mesh());
  check_closed_cells(test::hybrid_mesh());
}

TEST(FvGeometry, PolygonMeshHasHangingNodes) {
  const Mesh m = test::polygon_mesh(8);
  int max_nodes = 0;
  for (Index c = 0; c < m.num_cells(); ++c) max_nodes = std::max<int>(max_nodes, m.cell_size(c));
  EXPECT_GE(max_nodes, 5);
}

TEST(FvGeometry, InvertedCellIsNamed) {
  Mesh m;
  for (Vec2 p : {Vec2{0, 0}, Vec2{1, 0}, Vec2{1, 1}, Vec2{0, 1}}) m.add_point(p);
  m.add_cell({0, 3, 2, 1});  // clockwise
  mark_open_edges(m, "wall");
  try {
    build_fv_geometry(m);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cell 0"), std::string::npos) << e.what();
  }
}
