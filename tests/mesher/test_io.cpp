// triangulate_cells and the format dispatch of io.hpp.
#include <gtest/gtest.h>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/validity.hpp"
#include "io_test_support.hpp"

namespace hymesh {
namespace {

MeshData single_cell(std::initializer_list<Vec2> pts) {
  MeshData d;
  std::vector<Index> ids;
  for (Vec2 p : pts) ids.push_back(d.mesh.add_point(p));
  d.mesh.add_cell(ids, Region::viscous);
  mark_open_edges(d.mesh, "wall");
  d.fields.push_back({"value", 2, {4.5, -1.0}});
  return d;
}

void expect_valid_triangulation(const MeshData& in, const MeshData& out) {
  const Mesh& m = out.mesh;
  for (Index c = 0; c < m.num_cells(); ++c) {
    ASSERT_EQ(m.cell_size(c), 3);
    EXPECT_GT(cell_area(m, c), 0.0) << "triangle " << c;
  }
  EXPECT_NEAR(test::total_area(m), test::total_area(in.mesh), 1e-14 * test::total_area(in.mesh));
  EXPECT_EQ(m.points, in.mesh.points);
  EXPECT_EQ(m.boundary.size(), in.mesh.boundary.size());
  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok()) << v.summary();
}

TEST(Io, TriangulatesConvexPolygonAsAFanAndCopiesFields) {
  const MeshData d = single_cell({{0, 0}, {2, 0}, {3, 1}, {2, 2}, {0, 2}, {-1, 1}});
  const MeshData t = triangulate_cells(d);
  ASSERT_EQ(t.mesh.num_cells(), 4);
  for (Index c = 0; c < 4; ++c) {
    EXPECT_EQ(t.mesh.cell(c)[0], 0);  // fan from the first node
    EXPECT_EQ(t.mesh.cell_region[c], Region::viscous);
  }
  ASSERT_EQ(t.fields.size(), 1u);
  EXPECT_EQ(t.fields[0].values, (std::vector<double>{4.5, -1, 4.5, -1, 4.5, -1, 4.5, -1}));
  expect_valid_triangulation(d, t);
}

TEST(Io, TriangulatesNonConvexPolygonWithoutLeavingIt) {
  // An L-shape and a comb: a fan from the first node would cross the outline.
  for (const MeshData& d : {single_cell({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}),
                            single_cell({{1, 1}, {0, 2}, {0, 0}, {3, 0}, {3, 2}, {2, 1}, {1.5, 2}})}) {
    const MeshData t = triangulate_cells(d);
    EXPECT_EQ(t.mesh.num_cells(), d.mesh.cell_size(0) - 2);
    expect_valid_triangulation(d, t);
  }
}

TEST(Io, TriangulatesVoxelsWithHangingNodesWithoutSlivers) {
  // A square with two hanging nodes on one side and one on each other side: no fan apex avoids a
  // zero-area triangle, so this needs the ear clipping.
  const MeshData d = single_cell({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1.5}, {3, 3}, {1.5, 3}, {0, 3}, {0, 1.5}});
  const MeshData t = triangulate_cells(d);
  EXPECT_EQ(t.mesh.num_cells(), 7);
  expect_valid_triangulation(d, t);
}

TEST(Io, TriangulatesTheMixedMeshConformingly) {
  const MeshData d = test::mixed_mesh();
  const MeshData t = triangulate_cells(d);
  EXPECT_EQ(t.mesh.num_cells(), 3 * 2 + 3 + 5);  // 3 quads, the pentagon, 5 triangles
  expect_valid_triangulation(d, t);
  EXPECT_NO_THROW(build_faces(t.mesh));
}

TEST(Io, RefusesToTriangulateASelfCrossingCell) {
  const MeshData d = single_cell({{0, 0}, {2, 2}, {2, 0}, {0, 2}, {-1, 1}});
  EXPECT_THROW(triangulate_cells(d), InputError);
}

TEST(Io, XdmfReadWithoutItsHdf5FileNamesTheMissingFile) {
  const test::TempDir dir;
  const auto xdmf = dir.write("lonely.xdmf", "<Xdmf/>");
  try {
    read_mesh_file(xdmf);
    ADD_FAILURE() << "read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lonely.h5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_mesh_file(dir.write("out.vtu", "<VTKFile/>")), InputError);
}

}  // namespace
}  // namespace hymesh
