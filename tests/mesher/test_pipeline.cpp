#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "hymesh/pipeline.hpp"
#include "hymesh/validity.hpp"

using namespace hymesh;

TEST(Pipeline, Naca0012BackgroundInAllForms) {
  Case c = read_case(std::string(HYMESH_SOURCE_DIR) + "/cases/naca0012");
  for (OutputForm f : {OutputForm::polygon, OutputForm::mixed, OutputForm::triangles}) {
    SCOPED_TRACE(std::string(output_form_name(f)));
    c.mesh.output = f;
    const PipelineResult r = run_pipeline(c, Stage::background);
    EXPECT_TRUE(r.tree_violations.empty());
    EXPECT_TRUE(r.metric_violations.empty());
    EXPECT_GT(r.tree_stats.leaves, 1000);
    const ValidityReport v = check_mesh(r.mesh);
    EXPECT_TRUE(v.ok()) << v.summary();
    // The background covers the root box, which holds the whole far-field circle.
    const Box root = r.tree->root_box();
    EXPECT_NEAR(v.cell_area, root.width() * root.height(), 1e-9 * v.cell_area);
    const Box outer = bounding_box(r.geometry.loops[0]);
    EXPECT_TRUE(root.contains(outer.lo) && root.contains(outer.hi));
    ASSERT_GE(r.timings.size(), 4u);
    EXPECT_EQ(r.timings.back().stage, "background");
    // Near the airfoil the leaves are as fine as its segments: the smallest leaf is below the
    // smallest segment (cosine spacing at the leading edge) times two.
    EXPECT_LT(r.tree_stats.min_leaf_size, 0.01);
  }
}

TEST(Pipeline, Naca0012FullHybridMeshIsValid) {
  const Case c = read_case(std::string(HYMESH_SOURCE_DIR) + "/cases/naca0012");
  const PipelineResult r = run_pipeline(c, Stage::full);
  ASSERT_TRUE(r.validity.has_value());
  EXPECT_TRUE(r.validity->ok(1e-10)) << r.validity->summary();
  EXPECT_EQ(r.crossing_edges, 0);
  Index by_region[kNumRegions] = {};
  for (Region g : r.mesh.cell_region) ++by_region[static_cast<int>(g)];
  EXPECT_GT(by_region[static_cast<int>(Region::viscous)], 1000);
  EXPECT_GT(by_region[static_cast<int>(Region::background)], 1000);
  EXPECT_GT(by_region[static_cast<int>(Region::stitch)], 100);
  // Walls of the airfoil and the far-field circle are both marked.
  Index wall = 0, farfield = 0;
  for (const BoundaryEdge& e : r.mesh.boundary) {
    wall += r.mesh.markers[static_cast<std::size_t>(e.marker)] == "wall" ? 1 : 0;
    farfield += r.mesh.markers[static_cast<std::size_t>(e.marker)] == "farfield" ? 1 : 0;
  }
  EXPECT_EQ(wall, num_segments(r.geometry.loops[1]));
  EXPECT_EQ(farfield, num_segments(r.geometry.loops[0]));
  // The stitch reaches angles a plain triangulation of staircase fronts would not guarantee.
  EXPECT_GT(r.carved.stitch.min_angle_deg, 5.0);
  EXPECT_EQ(r.carved.stitch.unforced, 0);
  // Pruning (PipelineOptions::carve): no kept voxel stands alone in the gap. Without it a few
  // tiny voxels at the blunt trailing edge's corners are left enclosed by stitch triangles.
  const Mesh& kept = r.carved.carved.kept;
  std::map<std::pair<Index, Index>, std::vector<Index>> by_edge;
  for (Index k = 0; k < kept.num_cells(); ++k) {
    const auto n = kept.cell(k);
    for (std::size_t i = 0; i < n.size(); ++i)
      by_edge[std::minmax(n[i], n[(i + 1) % n.size()])].push_back(k);
  }
  std::vector<std::vector<Index>> around(static_cast<std::size_t>(kept.num_cells()));
  for (const auto& [e, cells] : by_edge)
    if (cells.size() == 2) {
      around[static_cast<std::size_t>(cells[0])].push_back(cells[1]);
      around[static_cast<std::size_t>(cells[1])].push_back(cells[0]);
    }
  std::vector<int> component(around.size(), -1);
  std::vector<Index> sizes;
  for (std::size_t v = 0; v < around.size(); ++v) {
    std::sort(around[v].begin(), around[v].end());
    around[v].erase(std::unique(around[v].begin(), around[v].end()), around[v].end());
    EXPECT_GE(around[v].size(), 2u) << "kept voxel " << v;
    if (component[v] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    std::vector<Index> queue{static_cast<Index>(v)};
    component[v] = id;
    for (std::size_t k = 0; k < queue.size(); ++k)
      for (Index d : around[static_cast<std::size_t>(queue[k])])
        if (component[static_cast<std::size_t>(d)] < 0) {
          component[static_cast<std::size_t>(d)] = id;
          queue.push_back(d);
        }
    sizes.push_back(static_cast<Index>(queue.size()));
  }
  for (Index n : sizes) EXPECT_GE(n, 8);
  EXPECT_EQ(r.timings.back().stage, "check");
}

// Mean edge length of closed loops (node ids into points).
double mean_loop_edge(const std::vector<Vec2>& points, const std::vector<std::vector<Index>>& loops) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& loop : loops)
    for (std::size_t i = 0; i < loop.size(); ++i, ++n)
      sum += norm(points[static_cast<std::size_t>(loop[(i + 1) % loop.size()])] -
                  points[static_cast<std::size_t>(loop[i])]);
  return sum / static_cast<double>(n);
}

TEST(Pipeline, FrontSourcesMatchTheVoxelsToTheLayers) {
  // With sources along the viscous front, the voxels next to the front are about the size of the
  // front's edges; without them they follow the coarser geometry spacing (both meshes stay
  // valid). Measured on the voxel fronts around the airfoil (not the far-field one). (The
  // stitch copes with either: carving clears half a front edge around the fronts, so the
  // Steiner counts do not tell the two apart.)
  const Case c = read_case(std::string(HYMESH_SOURCE_DIR) + "/cases/naca0012");
  PipelineOptions without;
  without.front_sources = false;
  const PipelineResult a = run_pipeline(c, Stage::full);
  const PipelineResult b = run_pipeline(c, Stage::full, without);
  EXPECT_TRUE(b.validity->ok(1e-10)) << b.validity->summary();
  EXPECT_GT(a.sources.size(), b.sources.size());
  const double front = mean_loop_edge(a.viscous.layers.points, a.viscous.fronts);
  auto near_body = [](const CarveResult& r) {
    std::vector<std::vector<Index>> loops;
    for (const auto& loop : r.fronts) {
      Box box;
      for (Index v : loop) box.include(r.kept.points[static_cast<std::size_t>(v)]);
      if (box.width() < 3.0) loops.push_back(loop);
    }
    return loops;
  };
  const double with_sources = mean_loop_edge(a.carved.carved.kept.points, near_body(a.carved.carved));
  const double without_sources = mean_loop_edge(b.carved.carved.kept.points, near_body(b.carved.carved));
  // Voxel-front edges count hanging nodes, so voxels of the front's size give shorter edges.
  EXPECT_LT(with_sources, front);
  EXPECT_GT(without_sources, front);
}

// Outer sources: each segment's spacing (its length, at most a quarter of the free band between
// the outer loop and the root box) over its extent grown by the band; with a reach, by
// min(band, max(reach, 4 x length)), so a root box grown for long segments keeps the short
// ones' spacing near them.
TEST(Pipeline, OuterSourcesReachLimitsTheShortSegments) {
  Geometry g;
  Loop outer;
  outer.is_outer = true;
  outer.points = {{0, 0}, {10, 0}, {10, 10}, {9.9, 10}, {0, 10}};  // one 0.1-long segment on top
  g.loops.push_back(outer);
  const Box root{{-20, -20}, {30, 30}};  // band 20 on every side
  const std::vector<MetricSource> plain = outer_sources(g, root);
  const std::vector<MetricSource> reached = outer_sources(g, root, 1.0);
  ASSERT_EQ(plain.size(), 5u);
  ASSERT_EQ(reached.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    const double len = norm(g.loops[0].points[(k + 1) % 5] - g.loops[0].points[k]);
    const double spacing = std::min(len, 20.0 / 4.0);
    // The same spacing either way (an isotropic tensor of 1 / spacing^2).
    EXPECT_NEAR(plain[k].m.a, 1.0 / (spacing * spacing), 1e-9 / (spacing * spacing));
    EXPECT_NEAR(reached[k].m.a, plain[k].m.a, 1e-12 * plain[k].m.a);
    const double grow_plain = 20.0, grow_reached = std::min(20.0, std::max(1.0, 4.0 * len));
    // Extents: the segment's box grown on each side (make_extent of a circle covers at least the
    // segment, so compare the growth through the box widths).
    EXPECT_NEAR(plain[k].extent.width() - reached[k].extent.width(), 2.0 * (grow_plain - grow_reached), 1e-9);
  }
  // The short segment reaches 1 (the reach), the 10-long ones the band.
  EXPECT_NEAR(plain[2].extent.width() - reached[2].extent.width(), 2.0 * 19.0, 1e-9);
  EXPECT_NEAR(plain[0].extent.width() - reached[0].extent.width(), 0.0, 1e-9);
}
