#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <numbers>
#include <set>

#include "hymesh/error.hpp"
#include "hymesh/plot.hpp"
#include "hymesh/predicates.hpp"
#include "hymesh/quality.hpp"
#include "hymesh/validity.hpp"
#include "hymesh/viscous.hpp"
#include "viscous_cases.hpp"

using hymesh::Geometry;
using hymesh::Index;
using hymesh::Mesh;
using hymesh::Vec2;
using hymesh::ViscousOptions;
using hymesh::ViscousResult;

namespace {

const std::filesystem::path kData = std::filesystem::path(HYMESH_SOURCE_DIR) / "cases";

// Properties every viscous result must have, whatever the geometry.
void expect_valid_layers(const Geometry& g, const ViscousResult& r, const std::string& label) {
  SCOPED_TRACE(label);
  const Mesh& m = r.layers;
  ASSERT_GT(m.num_cells(), 0);

  // Every cell strictly convex and counter-clockwise (exact orientation of every corner).
  Index bad = 0;
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto nodes = m.cell(c);
    const std::size_t n = nodes.size();
    for (std::size_t i = 0; i < n; ++i)
      if (hymesh::orient2d(m.points[nodes[(i + n - 1) % n]], m.points[nodes[i]],
                           m.points[nodes[(i + 1) % n]]) <= 0) {
        ++bad;
        break;
      }
    EXPECT_EQ(m.cell_region[c], hymesh::Region::viscous);
  }
  EXPECT_EQ(bad, 0) << "non-convex or negative viscous cells";

  // No two edges (cells of all bodies, walls, exposed segments) meet except at shared nodes.
  Mesh with_exposed = m;
  for (const auto& e : r.exposed) with_exposed.add_boundary_edge(e.a, e.b, e.marker);
  EXPECT_EQ(hymesh::count_crossing_edges(with_exposed), 0);

  // Closed by its fronts, the layer mesh is watertight and its area matches its outline.
  Mesh closed = m;
  hymesh::mark_open_edges(closed, "front");
  const auto report = hymesh::check_mesh(closed);
  EXPECT_EQ(report.negative_cells, 0);
  EXPECT_EQ(report.degenerate_cells, 0);
  EXPECT_EQ(report.nonmanifold_edges, 0);
  EXPECT_TRUE(report.watertight) << report.summary();
  EXPECT_LT(report.area_relative_error, 1e-10) << report.summary();

  // Fronts: closed, each id once, every edge either a cell edge with the cell on its right (the
  // cell runs b -> a) or an exposed geometry segment; together they are exactly the open edges.
  std::set<std::pair<Index, Index>> cell_edges;
  for (Index c = 0; c < m.num_cells(); ++c) {
    const auto nodes = m.cell(c);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      cell_edges.insert({nodes[i], nodes[(i + 1) % nodes.size()]});
  }
  std::set<std::pair<Index, Index>> exposed;
  for (const auto& e : r.exposed) exposed.insert({e.a, e.b});
  ASSERT_EQ(r.fronts.size(), r.front_loop.size());
  Index front_cell_edges = 0;
  for (std::size_t f = 0; f < r.fronts.size(); ++f) {
    const auto& front = r.fronts[f];
    ASSERT_GE(front.size(), 3u);
    EXPECT_EQ(std::set<Index>(front.begin(), front.end()).size(), front.size())
        << "front " << f << " repeats a node";
    for (std::size_t j = 0; j < front.size(); ++j) {
      const Index a = front[j];
      const Index b = front[(j + 1) % front.size()];
      ASSERT_NE(a, b);
      const bool is_cell_edge = cell_edges.count({b, a}) == 1 && cell_edges.count({a, b}) == 0;
      const bool is_exposed = exposed.count({a, b}) == 1;
      EXPECT_TRUE(is_cell_edge != is_exposed) << "front " << f << " edge " << a << "->" << b;
      front_cell_edges += is_cell_edge ? 1 : 0;
    }
    EXPECT_FALSE(g.loops[r.front_loop[f]].is_outer);
  }
  Index open = 0;
  for (const auto& e : closed.boundary)
    if (closed.markers[e.marker] == "front") ++open;
  EXPECT_EQ(open, front_cell_edges) << "front edges and open cell edges differ";

  // Every layer: first height h0 f g, then ratio 1 + r f, along every stack (truncated or not),
  // f and g the stack's point's layer and first-height factors (1 without any). Wall node ids run over the layered loops'
  // points in loop order.
  std::map<Index, Index> first_wall_node;
  for (Index l = 0, id = 0; l < static_cast<Index>(g.loops.size()); ++l)
    if (!g.loops[l].is_outer && g.loops[l].first_height > 0.0) {
      first_wall_node[l] = id;
      id += static_cast<Index>(g.loops[l].points.size());
    }
  double worst_first = 0.0, worst_ratio = 0.0;
  for (std::size_t s = 0; s + 1 < r.stack_offsets.size(); ++s) {
    const hymesh::Loop& loop = g.loops[r.stack_loop[s]];
    const Index b = r.stack_offsets[s], e = r.stack_offsets[s + 1];
    const Index point = r.stack_nodes[b] - first_wall_node.at(r.stack_loop[s]);
    const double f = loop.layer_scale.empty() ? 1.0 : loop.layer_scale[static_cast<std::size_t>(point)];
    const double fg = loop.first_height_scale.empty()
                          ? f
                          : f * loop.first_height_scale[static_cast<std::size_t>(point)];
    for (Index k = b + 1; k < e; ++k) {
      const double h = norm(m.points[r.stack_nodes[k]] - m.points[r.stack_nodes[k - 1]]);
      if (k == b + 1) {
        worst_first = std::max(worst_first, std::abs(h / (loop.first_height * fg) - 1.0));
      } else {
        const double prev = norm(m.points[r.stack_nodes[k - 1]] - m.points[r.stack_nodes[k - 2]]);
        worst_ratio = std::max(worst_ratio, std::abs(h / prev / (1.0 + loop.growth * f) - 1.0));
      }
    }
  }
  EXPECT_LT(worst_first, 1e-9);
  EXPECT_LT(worst_ratio, 1e-9);
}

// The region table (the thesis's Tables 7.1-7.4, viscous column) on stdout.
void print_quality(const Mesh& m, const std::string& label) {
  const auto summary = hymesh::summarize_quality(m);
  const auto& v = summary.region[static_cast<int>(hymesh::Region::viscous)];
  std::cout << fmt::format(
      "{}: viscous cells {} (quads {}, triangles {}), points {}, negative {}\n", label, v.cells,
      v.quads, v.triangles, v.points, v.negative_cells);
  const auto& names = hymesh::quality_metric_names();
  for (int k = 0; k < hymesh::kNumQualityMetrics; ++k)
    std::cout << fmt::format("  {:16s} min {:12.6g} mean {:12.6g} max {:12.6g}\n", names[k],
                             v[k].min, v[k].mean, v[k].max);
  EXPECT_EQ(v.negative_cells, 0);
}

using viscous_cases::min_quad_angle_away_from_sharp_corners;

void maybe_write_pictures(const Mesh& m, const std::string& name,
                          const std::vector<std::pair<std::string, hymesh::PlotWindow>>& views) {
  const char* dir = std::getenv("HYMESH_PICTURES");
  if (dir == nullptr || *dir == '\0') return;
  std::filesystem::create_directories(dir);
  for (const auto& [view, window] : views) {
    hymesh::PlotOptions o;
    o.window = window;
    o.width = 1200;
    o.title = name + ": " + view;
    o.line_width = 0.5;
    hymesh::write_mesh_png(std::filesystem::path(dir) / (name + "_" + view + ".png"), m, o);
  }
}

hymesh::PlotWindow around(Vec2 c, double half_width, double aspect = 0.75) {
  return {c.x - half_width, c.x + half_width, c.y - aspect * half_width, c.y + aspect * half_width};
}

}  // namespace

TEST(Viscous, BluntNaca0012) {
  const Geometry g = viscous_cases::naca0012(kData, 5e-5);
  const ViscousResult r = hymesh::extrude_layers(g, {});
  expect_valid_layers(g, r, "naca0012");
  EXPECT_EQ(r.fronts.size(), 1u);
  EXPECT_EQ(r.stats.fan_corners, 2);  // the two 90-degree corners of the blunt base
  EXPECT_EQ(r.exposed.size(), 0u);
  EXPECT_GE(min_quad_angle_away_from_sharp_corners(g, r.layers, 0.0), 10.0);
  print_quality(r.layers, "naca0012 blunt");
  maybe_write_pictures(
      r.layers, "naca0012",
      {{"leading_edge", around({0.0, 0.0}, 0.03)}, {"trailing_edge", around({1.0, 0.0}, 0.01)}});
}

TEST(Viscous, Rae2822SharpTrailingEdgeAndCusp) {
  const Geometry g = viscous_cases::rae2822(kData, 5e-5);
  const ViscousResult r = hymesh::extrude_layers(g, {});
  expect_valid_layers(g, r, "rae2822");
  EXPECT_EQ(r.stats.fan_corners, 1);
  EXPECT_GT(r.stats.triangles, 0);
  EXPECT_GE(min_quad_angle_away_from_sharp_corners(g, r.layers, 0.0), 10.0);
  print_quality(r.layers, "rae2822");
  maybe_write_pictures(
      r.layers, "rae2822",
      {{"leading_edge", around({0.0, 0.0}, 0.03)}, {"trailing_edge", around({1.0, 0.0}, 0.01)}});

  // Without fans the thesis's behaviour: the strips at the sharp edge fan out over the whole
  // turn, their skewed cells are removed, and the layers stay valid.
  ViscousOptions no_fans;
  no_fans.fans = false;
  const ViscousResult plain = hymesh::extrude_layers(g, no_fans);
  expect_valid_layers(g, plain, "rae2822 without fans");
  maybe_write_pictures(plain.layers, "rae2822_no_fans",
                       {{"trailing_edge", around({1.0, 0.0}, 0.01)}});
  EXPECT_EQ(plain.stats.triangles, 0);
  EXPECT_GT(plain.stats.strips_truncated, 0);
  EXPECT_GT(plain.exposed.size(), 0u);
}

TEST(Viscous, ThirtyP30NThreeElements) {
  const Geometry g = viscous_cases::p30p30n(kData, 2e-5);
  const ViscousResult r = hymesh::extrude_layers(g, {});
  expect_valid_layers(g, r, "30p30n");
  EXPECT_EQ(r.fronts.size(), 3u);
  EXPECT_GT(r.stats.reduced_by_geometry, 0);  // slat cove, flap gap
  EXPECT_GT(r.stats.blended_nodes, 0);        // the main element's cove corner
  EXPECT_GE(min_quad_angle_away_from_sharp_corners(g, r.layers, 0.0), 10.0);
  print_quality(r.layers, "30p30n");
  maybe_write_pictures(r.layers, "30p30n",
                       {{"overview", around({0.4, -0.05}, 0.7)},
                        {"slat", around({-0.035, -0.05}, 0.07)},
                        {"slat_cove", around({-0.02, -0.06}, 0.03)},
                        {"slat_trailing_edge", around({0.0188, 0.005}, 0.006)},
                        {"slat_cusp", around({-0.026, -0.1086}, 0.006)},
                        {"main_leading_edge", around({0.05, -0.02}, 0.03)},
                        {"main_cove_corner", around({0.70, 0.025}, 0.02)},
                        {"flap_gap", around({0.875, 0.012}, 0.025)},
                        {"main_trailing_edge", around({0.874, 0.031}, 0.004)},
                        {"flap_trailing_edge", around({1.1308, -0.1405}, 0.006)}});
}

TEST(Viscous, BiplaneLayersDoNotTouch) {
  const Geometry g = viscous_cases::biplane(kData, 5e-5);
  const ViscousResult r = hymesh::extrude_layers(g, {});
  expect_valid_layers(g, r, "biplane");
  EXPECT_EQ(r.fronts.size(), 2u);
  // The two bodies are identical and far apart (one chord): identical stacks.
  Index cells0 = 0;
  for (std::size_t s = 0; s + 1 < r.stack_offsets.size(); ++s)
    if (r.stack_loop[s] == r.front_loop[0]) cells0 += r.stack_offsets[s + 1] - r.stack_offsets[s];
  EXPECT_EQ(2 * cells0, static_cast<Index>(r.stack_nodes.size()));
}

TEST(Viscous, CloseRodsReduceInTheGaps) {
  // 3 x 4 staggered rods of radius 0.1, gaps of 0.02 between neighbours.
  const Geometry g = viscous_cases::rods(3, 4, 0.1, 0.22, 64, 1e-4);
  const ViscousResult r = hymesh::extrude_layers(g, {});
  expect_valid_layers(g, r, "rods");
  EXPECT_EQ(r.fronts.size(), 12u);
  EXPECT_GT(r.stats.reduced_by_geometry, 0);
  // The test vector rule: no stack is taller than a third of the 0.02 gap where it faces a
  // neighbour, and rods on the outside of the cluster keep full stacks.
  double tallest = 0.0, shortest = 1e9;
  for (std::size_t s = 0; s + 1 < r.stack_offsets.size(); ++s) {
    const Index b = r.stack_offsets[s], e = r.stack_offsets[s + 1];
    const double h =
        norm(r.layers.points[r.stack_nodes[e - 1]] - r.layers.points[r.stack_nodes[b]]);
    tallest = std::max(tallest, h);
    shortest = std::min(shortest, h);
  }
  EXPECT_GT(tallest, 0.02);
  EXPECT_LT(shortest, 0.02 / 3.0);
  EXPECT_GE(min_quad_angle_away_from_sharp_corners(g, r.layers, 0.0), 10.0);
  print_quality(r.layers, "rods");
  maybe_write_pictures(r.layers, "rods", {{"gap", around({0.11, 0.06}, 0.07)}});
}

TEST(Viscous, SharpConcaveStar) {
  const Geometry g = viscous_cases::star(6, 0.45, 24, 2e-4);
  const ViscousResult r = hymesh::extrude_layers(g, {});
  expect_valid_layers(g, r, "star");
  EXPECT_EQ(r.stats.fan_corners, 6);
  EXPECT_GT(r.stats.blended_nodes, 0);
  EXPECT_GE(min_quad_angle_away_from_sharp_corners(g, r.layers, 0.0), 10.0);
  print_quality(r.layers, "star");
  maybe_write_pictures(r.layers, "star",
                       {{"overview", around({0.0, 0.0}, 1.2)},
                        {"tip", around({1.0, 0.0}, 0.1)},
                        {"notch", around({0.45 * std::cos(std::numbers::pi / 6),
                                          0.45 * std::sin(std::numbers::pi / 6)},
                                         0.1)}});
}

// The stack stops at the first layer whose aspect ratio against the surface spacing is within
// the tolerance, on stacks that nothing shortened.
TEST(Viscous, StacksStopNearUnitAspectRatio) {
  const Geometry g = viscous_cases::naca0012(kData, 5e-5);
  ViscousOptions o;
  o.aspect_tolerance = 0.1;
  const ViscousResult r = hymesh::extrude_layers(g, o);
  std::map<Index, double> spacing;  // wall node id -> mean length of its two segments
  const auto& pts = g.loops[r.front_loop[0]].points;
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n; ++i)
    spacing[static_cast<Index>(i)] =
        0.5 * (norm(pts[i] - pts[(i + n - 1) % n]) + norm(pts[(i + 1) % n] - pts[i]));
  Index checked = 0;
  for (std::size_t s = 0; s + 1 < r.stack_offsets.size(); ++s) {
    if (r.stack_adjusted[s]) continue;
    const Index b = r.stack_offsets[s], e = r.stack_offsets[s + 1];
    ASSERT_GE(e - b, 2);
    const auto& p = r.layers.points;
    const double target = spacing.at(r.stack_nodes[b]) / 1.1;
    const double last = norm(p[r.stack_nodes[e - 1]] - p[r.stack_nodes[e - 2]]);
    EXPECT_GE(last, target);
    if (e - b >= 3) {
      EXPECT_LT(norm(p[r.stack_nodes[e - 2]] - p[r.stack_nodes[e - 3]]), target);
    }
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

// Per-point layer factors: every stack has first layer h0 f and ratio 1 + r f, f its point's
// factor (expect_valid_layers checks every layer of every stack against that).
TEST(Viscous, LayerScaleSetsEachStacksHeights) {
  Geometry g = viscous_cases::naca0012(kData, 5e-5);
  hymesh::Loop& body = g.loops[0].is_outer ? g.loops[1] : g.loops[0];
  const std::size_t n = body.points.size();
  body.layer_scale.assign(n, 1.0);
  int slow = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (body.points[i].x > 0.3 && body.points[i].x < 0.7) body.layer_scale[i] = 0.25, ++slow;
  ASSERT_GT(slow, 10);
  const ViscousResult r = hymesh::extrude_layers(g, ViscousOptions{});
  expect_valid_layers(g, r, "layer_scale");
  const auto& p = r.layers.points;
  int seen = 0;
  Index most = 0, most_unscaled = 0;
  for (std::size_t s = 0; s + 1 < r.stack_offsets.size(); ++s) {
    const Index b = r.stack_offsets[s], e = r.stack_offsets[s + 1];
    if (body.layer_scale[static_cast<std::size_t>(r.stack_nodes[b])] == 1.0) {
      most_unscaled = std::max(most_unscaled, e - b - 1);
      continue;
    }
    if (e - b < 2) continue;
    EXPECT_NEAR(norm(p[r.stack_nodes[b + 1]] - p[r.stack_nodes[b]]), 0.25 * 5e-5, 1e-12);
    EXPECT_LE(e - b - 1, 4 * ViscousOptions{}.max_layers);
    most = std::max(most, e - b - 1);
    ++seen;
  }
  EXPECT_GT(seen, 10);
  // Finer first layers and slower growth take more layers to the same aspect ratio.
  EXPECT_GT(most, most_unscaled + 10);

  body.layer_scale.assign(n - 1, 1.0);
  EXPECT_THROW(hymesh::extrude_layers(g, ViscousOptions{}), hymesh::InputError);
  body.layer_scale.assign(n, 1.0);
  body.layer_scale[3] = 0.0;
  EXPECT_THROW(hymesh::extrude_layers(g, ViscousOptions{}), hymesh::InputError);
}

// Per-point first-height factors (the adaptation loop's metric first height): the first layer is
// h0 g, the growth stays r, so a stack with g > 1 reaches unit aspect ratio in fewer layers;
// graded factors keep the layers valid.
TEST(Viscous, FirstHeightScaleCoarsensTheFirstLayerAlone) {
  Geometry g = viscous_cases::naca0012(kData, 5e-5);
  hymesh::Loop& body = g.loops[0].is_outer ? g.loops[1] : g.loops[0];
  const std::size_t n = body.points.size();
  const ViscousResult plain = hymesh::extrude_layers(g, ViscousOptions{});
  // g = 16 between x 0.1 and 0.9 on both surfaces, graded by 1.1 per point outside, as the
  // adaptation loop grades it (the loop's ends at the trailing edge keep 1, so two sweeps
  // without the wrap do).
  body.first_height_scale.assign(n, 1.0);
  for (std::size_t i = 0; i < n; ++i)
    if (body.points[i].x > 0.1 && body.points[i].x < 0.9) body.first_height_scale[i] = 16.0;
  for (std::size_t i = 1; i < n; ++i)
    body.first_height_scale[i] = std::min(body.first_height_scale[i], 1.1 * body.first_height_scale[i - 1]);
  for (std::size_t i = n - 1; i-- > 0;)
    body.first_height_scale[i] = std::min(body.first_height_scale[i], 1.1 * body.first_height_scale[i + 1]);
  const ViscousResult r = hymesh::extrude_layers(g, ViscousOptions{});
  expect_valid_layers(g, r, "first_height_scale");  // every first layer h0 g, growth 1 + r
  ASSERT_EQ(r.stack_offsets.size(), plain.stack_offsets.size());  // the same stacks, other heights
  int seen = 0;
  for (std::size_t s = 0; s + 1 < r.stack_offsets.size(); ++s) {
    const Index b = r.stack_offsets[s], e = r.stack_offsets[s + 1];
    const double f = body.first_height_scale[static_cast<std::size_t>(r.stack_nodes[b])];
    if (f < 8.0) continue;
    // Unit aspect ratio about log(g) / log(1 + r) layers sooner (2 of slack: whole layers and
    // the step limit between neighbours).
    const Index layers = e - b - 1;
    const Index plain_layers = plain.stack_offsets[s + 1] - plain.stack_offsets[s] - 1;
    const auto saved = static_cast<Index>(std::floor(std::log(f) / std::log(1.0 + body.growth)));
    EXPECT_GE(layers, 1);
    EXPECT_LE(layers, plain_layers - saved + 2) << "stack " << s << " g " << f;
    ++seen;
  }
  EXPECT_GT(seen, 40);
  // The leading and trailing edges keep g = 1: a fifth of the cells go (measured 5676 of 7112).
  EXPECT_LT(r.layers.num_cells(), plain.layers.num_cells() * 17 / 20)
      << r.layers.num_cells() << " of " << plain.layers.num_cells();

  body.first_height_scale.assign(n + 1, 1.0);
  EXPECT_THROW(hymesh::extrude_layers(g, ViscousOptions{}), hymesh::InputError);
  body.first_height_scale.assign(n, 1.0);
  body.first_height_scale[5] = -2.0;
  EXPECT_THROW(hymesh::extrude_layers(g, ViscousOptions{}), hymesh::InputError);
}

namespace {

// Heights of the layers when the NACA 0012's segments between x 0.4 and 0.6 are split in m
// with layer factor 1 / m on them, the factors rising outwards by `ratio` per point up to 1 (as
// split_layers and grade_layer_factors make them around a shock foot): the lowest and highest
// stack between x 0.1 and 0.9 on the split segments and where the factor is 1.
struct SplitHeights {
  double lowest_split = 1e300, highest_split = 0.0, lowest_unscaled = 1e300, highest_unscaled = 0.0;
};
SplitHeights split_layer_heights(int m, double ratio) {
  Geometry g = viscous_cases::naca0012(kData, 5e-5);
  hymesh::Loop& body = g.loops[0].is_outer ? g.loops[1] : g.loops[0];
  std::vector<Vec2> points;
  std::vector<char> split;
  const std::size_t n0 = body.points.size();
  for (std::size_t i = 0; i < n0; ++i) {
    const Vec2 a = body.points[i], b = body.points[(i + 1) % n0];
    const bool cut = a.x > 0.4 && a.x < 0.6 && b.x > 0.4 && b.x < 0.6;
    for (int j = 0; j < (cut ? m : 1); ++j) {
      points.push_back(a + (static_cast<double>(j) / m) * (b - a));
      split.push_back(cut ? 1 : 0);
    }
  }
  const Index n = static_cast<Index>(points.size());
  std::vector<double> factors(points.size(), 1.0);
  for (Index i = 0; i < n; ++i) {
    Index d = n;  // points to the nearest split one, around the loop
    for (Index j = 0; j < n; ++j)
      if (split[j]) d = std::min({d, std::abs(i - j), n - std::abs(i - j)});
    factors[i] = std::min(1.0, std::pow(ratio, static_cast<double>(d)) / m);
  }
  body.points = points;
  body.layer_scale = factors;
  const ViscousResult r = hymesh::extrude_layers(g, ViscousOptions{});
  expect_valid_layers(g, r, fmt::format("split in {}, factors graded by {}", m, ratio));
  const auto& p = r.layers.points;
  SplitHeights h;
  int in_split = 0;
  for (std::size_t s = 0; s + 1 < r.stack_offsets.size(); ++s) {
    const Index b = r.stack_offsets[s], e = r.stack_offsets[s + 1];
    const Index i = r.stack_nodes[b];  // the wall node is its loop point (one layered loop)
    if (points[i].x < 0.1 || points[i].x > 0.9) continue;
    const double height = norm(p[r.stack_nodes[e - 1]] - p[i]);
    if (split[i] && split[(i + n - 1) % n]) {
      h.lowest_split = std::min(h.lowest_split, height);
      h.highest_split = std::max(h.highest_split, height);
      ++in_split;
    } else if (factors[i] == 1.0) {
      h.lowest_unscaled = std::min(h.lowest_unscaled, height);
      h.highest_unscaled = std::max(h.highest_unscaled, height);
    }
  }
  EXPECT_GT(in_split, 30);
  return h;
}

}  // namespace

// With the first height and growth divided by m against 1 / m of the spacing, the aspect-ratio
// rule ends the split stacks at the height of their unsplit neighbours; the grading along the
// loop must keep that height. Graded in layer counts (m times the layers reach the same height
// there) it would cut the split stacks down where the factors change fast: at m = 4 and ratio
// 1.1 to a tenth of the unsplit stacks' height (0.004 against 0.041), a step the stitch at a
// shock foot fills with slivers; graded in height, to 0.4 (the strips' cells at the top of the
// fastest change still end at their angle limit). At the loop's gradation (1.04) the split
// stacks stand as high as the unsplit ones.
TEST(Viscous, SplitLayerFactorsKeepTheirNeighboursHeight) {
  const SplitHeights graded = split_layer_heights(2, 1.04);
  EXPECT_GT(graded.lowest_split, 0.8 * graded.lowest_unscaled);
  EXPECT_LT(graded.highest_split, 1.5 * graded.highest_unscaled);
  const SplitHeights steep = split_layer_heights(4, 1.1);
  EXPECT_GT(steep.lowest_split, 0.25 * steep.lowest_unscaled);
  EXPECT_LT(steep.highest_split, 1.5 * steep.highest_unscaled);
}

TEST(Viscous, BadParametersAreRefused) {
  const Geometry g = viscous_cases::naca0012(kData, 5e-5);
  auto refused = [&](Geometry geo, ViscousOptions o, const std::string& words) {
    try {
      (void)hymesh::extrude_layers(geo, o);
    } catch (const hymesh::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << words;
  };
  ViscousOptions o;
  o.reduction = 1.0;
  refused(g, o, "reduction factor");
  o.reduction = 0.5;
  refused(g, o, "reduction factor");
  o.reduction = std::nan("");
  refused(g, o, "reduction factor");

  Geometry bad = g;
  bad.loops[1].growth = 0.0;
  refused(bad, {}, "growth rate");
  bad.loops[1].growth = -0.2;
  refused(bad, {}, "growth rate");
  bad = g;
  bad.loops[1].first_height = -1e-5;
  refused(bad, {}, "first-layer height");
  bad.loops[1].first_height = std::numeric_limits<double>::infinity();
  refused(bad, {}, "first-layer height");
  bad.loops[1].first_height = 1.5;  // the chord is 1
  refused(bad, {}, "not smaller than the body");
  bad = g;
  bad.loops[0].first_height = 1e-4;  // the far field
  refused(bad, {}, "outer boundary");

  // A first height of zero means no layers on that body.
  bad = g;
  bad.loops[1].first_height = 0.0;
  const ViscousResult none = hymesh::extrude_layers(bad, {});
  EXPECT_EQ(none.layers.num_cells(), 0);
  EXPECT_TRUE(none.fronts.empty());
}

// Two thin plates end to end across a small gap: the fans at the facing tips point over the other
// plate, where no test vector meets geometry, so only the front checks keep the layers apart.
TEST(Viscous, FrontChecksSeparateLayersThatTestVectorsMiss) {
  Geometry g;
  const int wall = g.marker_id("wall");
  auto plate = [&](double x0, double x1, const std::string& name) {
    std::vector<Vec2> pts;
    const int n = 60;
    for (int i = 0; i <= n; ++i) pts.push_back({x0 + (x1 - x0) * i / n, 0.01});
    for (int i = n; i >= 0; --i) pts.push_back({x0 + (x1 - x0) * i / n, -0.01});
    return viscous_cases::body_loop(name, std::move(pts), 1e-4, wall);
  };
  g.loops.push_back(plate(-1.0, 0.0, "left"));
  g.loops.push_back(plate(0.004, 1.0, "right"));
  g = viscous_cases::finish(std::move(g));
  const ViscousResult r = hymesh::extrude_layers(g, {});
  expect_valid_layers(g, r, "plates");
  EXPECT_GT(r.stats.reduced_by_fronts, 0);
  EXPECT_EQ(r.stats.fan_corners, 8);
  maybe_write_pictures(r.layers, "plates", {{"gap", around({0.002, 0.0}, 0.03)}});
}

TEST(Viscous, ThirtyP30NWithoutFansStaysValid) {
  const Geometry g = viscous_cases::p30p30n(kData, 2e-5);
  ViscousOptions o;
  o.fans = false;
  const ViscousResult r = hymesh::extrude_layers(g, o);
  expect_valid_layers(g, r, "30p30n without fans");
  EXPECT_EQ(r.stats.triangles, 0);
}

namespace {
struct AngleSkew {
  double min_angle = 180.0, max_angle = 0.0, max_quad_skew = 0.0;
};
AngleSkew angle_and_skew(const Mesh& m) {
  AngleSkew a;
  for (Index c = 0; c < m.num_cells(); ++c) {
    const hymesh::CellQuality q = hymesh::cell_quality(m, c);
    a.min_angle = std::min(a.min_angle, q.min_angle_deg);
    a.max_angle = std::max(a.max_angle, q.max_angle_deg);
    if (m.cell_size(c) == 4) a.max_quad_skew = std::max(a.max_quad_skew, q.skew);
  }
  return a;
}
}  // namespace

// Skew splitting (Thompson and Chalasani): the star's concave notches make the most skewed quads
// of all the geometries (skew 0.66, 142 degrees); split along the diagonal through their widest
// corner, the layers' largest angle and largest quad skew drop, every invariant still holds, and
// the smallest angle obeys the cell bound (it cannot rise: each corner stays whole).
TEST(Viscous, SkewSplittingLowersMaxAngleAndSkewAtTheStarNotches) {
  const Geometry g = viscous_cases::star(6, 0.45, 24, 2e-4);
  const ViscousResult plain = hymesh::extrude_layers(g, {});
  ViscousOptions o;
  o.skew_split = true;
  const ViscousResult split = hymesh::extrude_layers(g, o);
  expect_valid_layers(g, split, "star, skew split");
  EXPECT_EQ(plain.stats.skew_splits, 0);
  EXPECT_GT(split.stats.skew_splits, 0);
  EXPECT_EQ(split.stats.triangles, plain.stats.triangles + 2 * split.stats.skew_splits);
  // The same stacks and fronts: splitting adds no node.
  EXPECT_EQ(split.layers.num_points(), plain.layers.num_points());
  EXPECT_EQ(split.fronts, plain.fronts);

  const AngleSkew before = angle_and_skew(plain.layers), after = angle_and_skew(split.layers);
  EXPECT_GT(before.max_quad_skew, o.max_skew);
  EXPECT_LT(after.max_quad_skew, before.max_quad_skew - 0.05);
  EXPECT_LT(after.max_angle, before.max_angle - 5.0);
  EXPECT_GE(after.min_angle, o.min_cell_angle_deg);
  EXPECT_LE(after.min_angle, before.min_angle);
  EXPECT_GE(min_quad_angle_away_from_sharp_corners(g, split.layers, 0.01), 10.0);

  // A tolerance above every quad's skew splits nothing.
  o.max_skew = 0.99;
  EXPECT_EQ(hymesh::extrude_layers(g, o).stats.skew_splits, 0);

  // Bad tolerances are refused.
  for (const double bad : {0.0, 1.0, -0.5, std::nan("")}) {
    o.max_skew = bad;
    EXPECT_THROW((void)hymesh::extrude_layers(g, o), hymesh::InputError);
  }
}

// Without fans, the strips over a sharp edge fan out into cells of nearly 180 degrees that the
// thesis removes; skew splitting may keep those whose triangles pass the angle bounds (on these
// airfoils the cells are too thin for that: their triangles have angles under 5 degrees), and
// whatever it keeps must leave the layers valid and never lose cells or expose more wall.
TEST(Viscous, SkewSplittingWithoutFansStaysValid) {
  for (const auto& [name, g] :
       {std::pair{"30p30n", viscous_cases::p30p30n(kData, 2e-5)},
        std::pair{"naca0012", viscous_cases::naca0012(kData, 5e-5)}}) {
    ViscousOptions o;
    o.fans = false;
    const ViscousResult plain = hymesh::extrude_layers(g, o);
    o.skew_split = true;
    const ViscousResult split = hymesh::extrude_layers(g, o);
    expect_valid_layers(g, split, std::string(name) + " without fans, skew split");
    EXPECT_GE(split.layers.num_cells(), plain.layers.num_cells());
    EXPECT_LE(split.exposed.size(), plain.exposed.size());
    EXPECT_GE(angle_and_skew(split.layers).min_angle, o.min_cell_angle_deg);
  }
}
