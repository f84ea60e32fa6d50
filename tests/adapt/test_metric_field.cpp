#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "hymesh/error.hpp"
#include "hymesh/mesh_families.hpp"
#include "hymesh/mesh_generators.hpp"
#include "hymesh/metric_field.hpp"

using namespace hymesh;

namespace {
Mesh family(MeshFamily f, int level) {
  FamilyOptions fo;
  fo.base = 8;
  return family_mesh(f, level, fo);
}
MetricFieldOptions unbounded(double n, double p) {
  MetricFieldOptions o;
  o.complexity = n;
  o.p = p;
  o.h_min = 1e-12;
  o.h_max = 1e12;
  o.max_aspect = 1e12;
  o.gradation = 0.0;
  return o;
}
// A Hessian field that varies in strength and direction over the domain.
std::vector<Hessian> varying_hessian(const Mesh& m) {
  std::vector<Hessian> h(m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c) {
    const Vec2 x = cell_centroid(m, c);
    const double s = 1.0 + 50.0 * std::exp(-20.0 * (x.x - 0.5) * (x.x - 0.5));
    h[c] = {s * (2.0 + x.y), 0.3 * s, -s * 0.5};  // indefinite: |H| must take absolute values
  }
  return h;
}
Mesh marked_rectangle(Vec2 hi, int nx, int ny, std::array<std::string, 4> markers) {
  RectangleGrid g;
  g.hi = hi;
  g.nx = nx;
  g.ny = ny;
  g.markers = std::move(markers);
  return rectangle_quads(g);
}
}  // namespace

// Without active bounds the Lp metric has exactly the target complexity, for every p.
TEST(MetricField, NormalizedToTargetComplexity) {
  const Mesh m = family(MeshFamily::perturbed_quads, 1);
  const auto h = varying_hessian(m);
  for (double p : {1.0, 2.0, 4.0}) {
    MetricFieldStats stats;
    const auto metrics = metric_field_from_hessian(m, h, unbounded(2000.0, p), &stats);
    EXPECT_NEAR(stats.complexity, 2000.0, 1e-9 * 2000.0) << "p = " << p;
    EXPECT_NEAR(metric_complexity(m, metrics), 2000.0, 1e-9 * 2000.0);
    for (const auto& mm : metrics) EXPECT_TRUE(is_spd(mm));
  }
}

// The Lp formula itself: M = D det|H|^(-1/(2p+2)) |H|. Two cells whose |H| differ by a factor k
// get metrics whose ratio is k^(1 - 2/(2p+2)) = k^(p/(p+1)).
TEST(MetricField, LpScalingBetweenCells) {
  const Mesh m = family(MeshFamily::quads, 0);
  std::vector<Hessian> h(m.num_cells(), Hessian{1.0, 0.0, 4.0});
  const double k = 16.0;
  h[5] = {k * 1.0, 0.0, k * 4.0};
  for (double p : {1.0, 2.0, 3.0}) {
    const auto metrics = metric_field_from_hessian(m, h, unbounded(500.0, p));
    EXPECT_NEAR(metrics[5].a / metrics[0].a, std::pow(k, p / (p + 1.0)), 1e-9);
    EXPECT_NEAR(metrics[5].c / metrics[5].a, 4.0, 1e-9);  // |H|'s anisotropy is kept
  }
}

TEST(MetricField, BoundsOnSizeAndAnisotropy) {
  Metric m = metric_from_spacing(1e-5, 10.0, {1.0, 0.0});
  const int active = bound_metric(m, 1e-3, 1.0, 100.0);
  EXPECT_EQ(active, 1 | 2 | 4);
  const MetricEigen e = eigen(m);
  const double h1 = 1.0 / std::sqrt(e.l1), h2 = 1.0 / std::sqrt(e.l2);
  EXPECT_NEAR(h1, 1e-3, 1e-12);
  EXPECT_NEAR(h2 / h1, 100.0, 1e-9);
  EXPECT_NEAR(std::fabs(e.e1.x), 1.0, 1e-12);  // the fine direction stays along x
}

// After gradation every metric is at least as fine as each neighbour's, grown by beta per unit
// metric length, in every direction; and gradation only refines.
TEST(MetricField, GradationHoldsBetweenNeighbours) {
  const Mesh m = family(MeshFamily::jittered_triangles, 1);
  std::vector<Metric> metrics(m.num_cells(), isotropic_metric(0.2));
  // One tiny cell in a coarse field: a jump of 200x in spacing.
  metrics[m.num_cells() / 2] = metric_from_spacing(1e-3, 5e-3, {1.0, 1.0});
  const auto before = metrics;
  const double beta = 1.3;
  const int sweeps = limit_gradation(m, metrics, beta);
  EXPECT_GT(sweeps, 1);
  // Neighbours by shared edges.
  std::vector<std::pair<Index, Index>> pairs;
  {
    std::map<std::pair<Index, Index>, Index> first;
    for (Index c = 0; c < m.num_cells(); ++c) {
      const auto n = m.cell(c);
      for (std::size_t k = 0; k < n.size(); ++k) {
        const auto key = std::minmax(n[k], n[(k + 1) % n.size()]);
        auto [it, ins] = first.try_emplace({key.first, key.second}, c);
        if (!ins) pairs.push_back({it->second, c});
      }
    }
  }
  const double lb = std::log(beta);
  for (const auto& [i, j] : pairs) {
    const Vec2 d = cell_centroid(m, j) - cell_centroid(m, i);
    for (int t = 0; t < 8; ++t) {
      const Vec2 v{std::cos(t * 0.3927), std::sin(t * 0.3927)};
      const double fj = 1.0 + metric_length(metrics[j], d) * lb;
      const double fi = 1.0 + metric_length(metrics[i], d) * lb;
      EXPECT_GE(metric_length(metrics[i], v) * fj * (1.0 + 1e-6), metric_length(metrics[j], v));
      EXPECT_GE(metric_length(metrics[j], v) * fi * (1.0 + 1e-6), metric_length(metrics[i], v));
    }
  }
  for (Index c = 0; c < m.num_cells(); ++c)
    for (int t = 0; t < 8; ++t) {
      const Vec2 v{std::cos(t * 0.3927), std::sin(t * 0.3927)};
      EXPECT_GE(metric_length(metrics[c], v) * (1.0 + 1e-9), metric_length(before[c], v));
    }
}

TEST(MetricField, SourcesCoverEachCell) {
  const Mesh m = family(MeshFamily::polygons, 0);
  std::vector<Metric> metrics(m.num_cells(), isotropic_metric(0.1));
  const auto sources = sources_from_metric_field(m, metrics);
  ASSERT_EQ(static_cast<Index>(sources.size()), m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c)
    for (Index v : m.cell(c)) EXPECT_TRUE(sources[c].extent.contains(m.points[v]));
}

// Cells outside the adapted set (viscous layers in the loop) hold data but spend no complexity:
// the target is met over the adapted cells alone, a huge curvature in a non-adapted cell does not
// take the complexity from the others, and they make no sources.
TEST(MetricField, OnlyAdaptedCellsCountAndMakeSources) {
  const Mesh m = family(MeshFamily::perturbed_quads, 1);
  std::vector<Hessian> h = varying_hessian(m);
  std::vector<char> adapted(m.num_cells(), 1);
  for (Index c = 0; c < m.num_cells(); ++c)
    if (cell_centroid(m, c).y < 0.25) {
      adapted[c] = 0;
      h[c] = {1e8, 0.0, 1e8};  // far stronger than anything adapted
    }
  MetricFieldStats stats;
  const auto metrics = metric_field_from_hessian(m, h, unbounded(1500.0, 2.0), &stats, adapted);
  EXPECT_NEAR(stats.complexity, 1500.0, 1e-9 * 1500.0);
  EXPECT_NEAR(metric_complexity(m, metrics, adapted), 1500.0, 1e-9 * 1500.0);
  // The same adapted cells with the strong cells counted would get far coarser metrics.
  const auto all = metric_field_from_hessian(m, h, unbounded(1500.0, 2.0));
  for (Index c = 0; c < m.num_cells(); ++c)
    if (adapted[c]) {
      EXPECT_GT(determinant(metrics[c]), 10.0 * determinant(all[c]));
    }
  const auto sources = sources_from_metric_field(m, metrics, adapted);
  Index n_adapted = 0;
  for (char a : adapted) n_adapted += a;
  EXPECT_EQ(static_cast<Index>(sources.size()), n_adapted);
  for (const MetricSource& s : sources) EXPECT_GT(s.extent.hi.y, 0.25 - 0.2);
  const std::vector<char> wrong(3, 1);
  EXPECT_THROW(metric_complexity(m, metrics, wrong), InputError);
}

// Next to a far-field boundary the spacing is floored at the boundary's edge length, the floor
// falling off inward at `growth` per unit distance; elsewhere the Hessian's metric stands, and
// the other boundaries floor nothing.
TEST(MetricField, FarFieldFloorCoarsensOnlyNextToTheFarField) {
  // right side x = 20: 20 far-field edges of length 0.5
  const Mesh m = marked_rectangle({20.0, 10.0}, 40, 20, {"wall", "farfield", "wall", "inflow"});
  const double growth = std::log(1.5);
  const std::vector<int> far{m.find_marker("farfield")};
  const std::vector<double> floor = farfield_spacing_floor(m, far, growth);
  const std::vector<Hessian> h(m.num_cells(), Hessian{1e6, 0.0, 1e6});  // asks for fine cells
  MetricFieldOptions o = unbounded(1e6, 2.0);
  o.h_min = 1e-6;
  MetricFieldStats st;
  const auto metrics = metric_field_from_hessian(m, h, o, &st, {}, floor);
  const double fine = 1.0 / std::sqrt(metrics[0].a);  // cell 0 at x = 0.25, far from the far field
  ASSERT_LT(fine, 0.05);
  Index floored = 0;
  for (Index c = 0; c < m.num_cells(); ++c) {
    const Vec2 x = cell_centroid(m, c);
    const double d = 20.0 - x.x;
    const double expected = 0.5 - growth * d;
    EXPECT_NEAR(floor[c], std::max(0.0, expected), 1e-12) << "cell " << c;
    const MetricEigen e = eigen(metrics[c]);
    const double h_coarse = 1.0 / std::sqrt(std::min(e.l1, e.l2)), h_fine = 1.0 / std::sqrt(std::max(e.l1, e.l2));
    if (expected > fine) {
      ++floored;
      EXPECT_NEAR(h_fine, expected, 1e-9 * expected) << "cell " << c;
      EXPECT_NEAR(h_coarse, expected, 1e-9 * expected) << "cell " << c;
    } else {
      EXPECT_NEAR(h_fine, fine, 1e-9 * fine) << "cell " << c;
    }
  }
  EXPECT_EQ(floored, 40);  // the two columns of cells within 0.5 / growth of the far field
  EXPECT_EQ(st.clipped_floor, floored);
  const std::vector<int> none{m.find_marker("inflow")};
  for (double f : farfield_spacing_floor(m, std::vector<int>{}, growth)) EXPECT_EQ(f, 0.0);
  EXPECT_THROW(farfield_spacing_floor(m, none, 0.0), InputError);
}

// The wall-distance floor is the ratio times the distance to the nearest wall edge, so the
// spacing asked for far from the walls is coarsened in proportion and near them left alone.
TEST(MetricField, WallDistanceFloorGrowsWithTheDistanceFromTheWalls) {
  const Mesh m = marked_rectangle({10.0, 10.0}, 20, 20, {"wall", "farfield", "farfield", "farfield"});
  const std::vector<int> wall{m.find_marker("wall")};
  const std::vector<double> floor = wall_distance_floor(m, wall, 0.01);
  const std::vector<Hessian> h(m.num_cells(), Hessian{1e6, 0.0, 1e6});
  MetricFieldOptions o = unbounded(1e6, 2.0);
  o.h_min = 1e-6;
  const auto metrics = metric_field_from_hessian(m, h, o, nullptr, {}, floor);
  const double fine = 1.0 / std::sqrt(metrics[0].a);  // the row at the wall (y = 0.25)
  for (Index c = 0; c < m.num_cells(); ++c) {
    const Vec2 x = cell_centroid(m, c);
    EXPECT_NEAR(floor[c], 0.01 * x.y, 1e-12);
    const double h_fine = 1.0 / std::sqrt(std::max(eigen(metrics[c]).l1, eigen(metrics[c]).l2));
    EXPECT_NEAR(h_fine, std::max(fine, 0.01 * x.y), 1e-9) << "cell " << c;
  }
  EXPECT_LT(fine, 0.01 * 9.75);  // the top rows are floored
  EXPECT_THROW(wall_distance_floor(m, wall, -1.0), InputError);
}

TEST(MetricField, RejectsBadOptions) {
  const Mesh m = family(MeshFamily::quads, 0);
  const std::vector<Hessian> h(m.num_cells(), Hessian{1.0, 0.0, 1.0});
  MetricFieldOptions o;
  o.p = 0.5;
  EXPECT_THROW(metric_field_from_hessian(m, h, o), InputError);
  o = {};
  o.h_min = 2.0;
  o.h_max = 1.0;
  EXPECT_THROW(metric_field_from_hessian(m, h, o), InputError);
  o = {};
  o.gradation = 0.9;
  EXPECT_THROW(metric_field_from_hessian(m, h, o), InputError);
  o = {};
  o.complexity = 0.0;
  EXPECT_THROW(metric_field_from_hessian(m, h, o), InputError);
}
