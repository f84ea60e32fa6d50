#include <gtest/gtest.h>

#include <cmath>

#include "hymesh/background_mesh.hpp"
#include "hymesh/validity.hpp"

#include <omp.h>

using namespace hymesh;

namespace {

SplitTree airfoil_like_tree(double limit) {
  Geometry g;
  Loop l;
  const int n = 120;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / n;
    l.points.push_back({0.5 + 0.3 * std::cos(t), 0.5 + 0.05 * std::sin(t)});
  }
  g.loops.push_back(l);
  SplitTreeOptions o;
  o.aspect_ratio_limit = limit;
  return build_split_tree({{0, 0}, {1, 1}}, sources_from_geometry(g), o);
}

Index count_hanging(const SplitTree& t) {
  Index h = 0;
  for (Index n = 0; n < t.num_nodes(); ++n)
    if (t.is_leaf(n)) h += static_cast<Index>(leaf_outline(t, n).size()) - 4;
  return h;
}

}  // namespace

TEST(BackgroundMesh, AllThreeFormsAreValid) {
  for (double limit : {1.0, 4.0}) {
    const SplitTree t = airfoil_like_tree(limit);
    const Index hanging = count_hanging(t);
    ASSERT_GT(hanging, 0);
    for (OutputForm f : {OutputForm::polygon, OutputForm::mixed, OutputForm::triangles}) {
      SCOPED_TRACE(std::string(output_form_name(f)) + " limit " + std::to_string(limit));
      const Mesh m = background_mesh(t, {f, "farfield"});
      const ValidityReport v = check_mesh(m);
      EXPECT_TRUE(v.ok()) << v.summary();
      EXPECT_NEAR(v.cell_area, 1.0, 1e-12);
      Index tri = 0, quad = 0, poly = 0;
      for (Index c = 0; c < m.num_cells(); ++c) {
        EXPECT_EQ(m.cell_region[c], Region::background);
        (m.cell_size(c) == 3 ? tri : m.cell_size(c) == 4 ? quad : poly) += 1;
      }
      if (f == OutputForm::polygon) {
        EXPECT_EQ(m.num_cells(), t.num_leaves());
        EXPECT_GT(poly, 0);
        EXPECT_EQ(tri, 0);
      } else if (f == OutputForm::triangles) {
        EXPECT_EQ(quad + poly, 0);
        EXPECT_GT(tri, 2 * t.num_leaves());
      } else {
        EXPECT_EQ(poly, 0);
        EXPECT_GT(quad, 0);
        EXPECT_GT(tri, 0);
      }
      // The root box's four sides, and nothing else, are marked.
      double perimeter = 0.0;
      for (const BoundaryEdge& e : m.boundary) perimeter += norm(m.points[e.b] - m.points[e.a]);
      EXPECT_NEAR(perimeter, 4.0, 1e-12);
      EXPECT_EQ(m.markers.at(0), "farfield");
    }
  }
}

TEST(BackgroundMesh, HangingNodesAtMidEdges) {
  // Root split in x, the right half split in y: the left leaf is a pentagon whose extra node is
  // the middle of its right side (Figure 1.1).
  SplitTree t({{0, 0}, {2, 2}});
  const Index c = t.split(0, SplitCode::x);
  t.split(c + 1, SplitCode::y);
  const Mesh p = background_mesh(t, {OutputForm::polygon, "box"});
  ASSERT_EQ(p.num_cells(), 3);
  Index pentagon = -1;
  for (Index k = 0; k < 3; ++k)
    if (p.cell_size(k) == 5) pentagon = k;
  ASSERT_GE(pentagon, 0);
  bool has_mid = false;
  for (Index v : p.cell(pentagon)) has_mid = has_mid || (p.points[v] == Vec2{1.0, 1.0});
  EXPECT_TRUE(has_mid);
  EXPECT_EQ(p.num_points(), 8);  // six corners of the root halves, (2, 1) and the hanging (1, 1)
  // Triangles: the pentagon becomes five triangles around its centre, the two quads two each.
  const Mesh tr = background_mesh(t, {OutputForm::triangles, "box"});
  EXPECT_EQ(tr.num_cells(), 5 + 2 + 2);
  const Mesh mx = background_mesh(t, {OutputForm::mixed, "box"});
  EXPECT_EQ(mx.num_cells(), 5 + 1 + 1);
  for (const Mesh* m : {&p, &tr, &mx}) EXPECT_TRUE(check_mesh(*m).ok()) << check_mesh(*m).summary();
}

TEST(BackgroundMesh, SameMeshForAnyThreadCount) {
  // The outlines are found on the OpenMP threads in blocks of leaves; node numbering and cells
  // must be those of one thread (several blocks: tens of thousands of leaves).
  SplitTreeOptions o;
  const std::vector<MetricSource> s = {
      source_from_spacing_box({{{0.2, 0.3}, {0.8, 0.7}}, 0.004, 0.002, 30.0})};
  const SplitTree t = build_split_tree({{0, 0}, {1, 1}}, s, o);
  ASSERT_GT(t.num_leaves(), 3 * 4096);
  const int threads = omp_get_max_threads();
  for (OutputForm form : {OutputForm::polygon, OutputForm::mixed, OutputForm::triangles}) {
    omp_set_num_threads(1);
    const Mesh one = background_mesh(t, {.form = form});
    omp_set_num_threads(2);
    const Mesh two = background_mesh(t, {.form = form});
    omp_set_num_threads(threads);
    EXPECT_EQ(one.points, two.points);
    EXPECT_EQ(one.cell_nodes, two.cell_nodes);
    EXPECT_EQ(one.cell_offsets, two.cell_offsets);
    ASSERT_EQ(one.boundary.size(), two.boundary.size());
    for (std::size_t k = 0; k < one.boundary.size(); ++k)
      EXPECT_TRUE(one.boundary[k].a == two.boundary[k].a && one.boundary[k].b == two.boundary[k].b);
    EXPECT_TRUE(check_mesh(one).ok());
  }
}
