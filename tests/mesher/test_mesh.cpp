#include <gtest/gtest.h>

#include "hymesh/error.hpp"
#include "hymesh/mesh.hpp"

using namespace hymesh;

namespace {
// Two unit squares side by side: 0-1-4-3 and 1-2-5-4.
Mesh two_squares() {
  Mesh m;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i) m.add_point({double(i), double(j)});
  m.add_cell({0, 1, 4, 3});
  m.add_cell({1, 2, 5, 4});
  return m;
}
}  // namespace

TEST(Mesh, CsrAccessAndArea) {
  Mesh m = two_squares();
  ASSERT_EQ(m.num_cells(), 2);
  EXPECT_EQ(m.cell_size(1), 4);
  EXPECT_EQ(m.cell(1)[0], 1);
  EXPECT_DOUBLE_EQ(cell_area(m, 0), 1.0);
  const Vec2 c = cell_centroid(m, 1);
  EXPECT_DOUBLE_EQ(c.x, 1.5);
  EXPECT_DOUBLE_EQ(c.y, 0.5);
}

TEST(Mesh, FacesInteriorFirstAndOriented) {
  Mesh m = two_squares();
  EXPECT_THROW(build_faces(m), InputError);  // no markers on the open boundary yet
  EXPECT_EQ(mark_open_edges(m, "wall"), 6);
  EXPECT_EQ(mark_open_edges(m, "wall"), 0);
  const Faces f = build_faces(m);
  ASSERT_EQ(f.num_faces(), 7);
  ASSERT_EQ(f.num_interior, 1);
  EXPECT_EQ(f.left[0], 0);
  EXPECT_EQ(f.right[0], 1);
  // The shared edge runs 1 -> 4 counter-clockwise around cell 0.
  EXPECT_EQ(f.nodes[0][0], 1);
  EXPECT_EQ(f.nodes[0][1], 4);
  for (Index k = f.num_interior; k < f.num_faces(); ++k) {
    EXPECT_EQ(f.right[k], kNoCell);
    EXPECT_EQ(m.markers[f.marker[k]], "wall");
  }
}

TEST(Mesh, FacesRejectInconsistentOrientation) {
  Mesh m = two_squares();
  m.cell_nodes = {0, 1, 4, 3, 1, 4, 5, 2};  // second cell clockwise
  mark_open_edges(m, "wall");
  EXPECT_THROW(build_faces(m), InputError);
}
