#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include "hymesh/agglomeration.hpp"
#include "hymesh/error.hpp"
#include "hymesh/mesh_generators.hpp"
#include "solver_test_meshes.hpp"

using namespace hymesh;

namespace {

FvGeometry grid(int nx, int ny, double width, double height) {
  RectangleGrid r;
  r.nx = nx;
  r.ny = ny;
  r.hi = {width, height};
  return build_fv_geometry(rectangle_quads(r));
}

// Members of each agglomerate.
std::vector<std::vector<Index>> members_of(const AgglomerationLevel& level) {
  std::vector<std::vector<Index>> m(static_cast<std::size_t>(level.coarse_nodes));
  for (Index i = 0; i < static_cast<Index>(level.coarse_of.size()); ++i) m[level.coarse_of[i]].push_back(i);
  return m;
}

// Whether the nodes form one connected piece of the graph.
bool connected(const CouplingGraph& g, const std::vector<Index>& nodes) {
  const std::set<Index> in(nodes.begin(), nodes.end());
  std::set<Index> seen{nodes.front()};
  std::vector<Index> stack{nodes.front()};
  while (!stack.empty()) {
    const Index i = stack.back();
    stack.pop_back();
    for (Index k = g.row_offsets[i]; k < g.row_offsets[i + 1]; ++k)
      if (in.count(g.cols[k]) && seen.insert(g.cols[k]).second) stack.push_back(g.cols[k]);
  }
  return seen.size() == in.size();
}

void expect_partition(const CouplingGraph& g, const AgglomerationLevel& level) {
  ASSERT_EQ(level.coarse_of.size(), static_cast<std::size_t>(g.nodes()));
  const auto m = members_of(level);
  for (std::size_t a = 0; a < m.size(); ++a) {
    ASSERT_FALSE(m[a].empty()) << "agglomerate " << a << " is empty";
    EXPECT_TRUE(connected(g, m[a])) << "agglomerate " << a << " is not connected";
  }
}

}  // namespace

TEST(Agglomeration, TheCouplingGraphIsTheSymmetricFaceGraphWeightedByLengthOverDistance) {
  const FvGeometry g = grid(4, 3, 4.0, 0.3);  // cells 1 x 0.1
  const CouplingGraph c = cell_coupling_graph(g);
  ASSERT_EQ(c.nodes(), 12);
  for (Index i = 0; i < c.nodes(); ++i)
    for (Index k = c.row_offsets[i]; k < c.row_offsets[i + 1]; ++k) {
      const Index j = c.cols[k];
      ASSERT_NE(i, j);
      const auto b = c.cols.begin() + c.row_offsets[j], e = c.cols.begin() + c.row_offsets[j + 1];
      const auto back = std::find(b, e, i);
      ASSERT_NE(back, e) << "edge " << i << "-" << j << " is not symmetric";
      EXPECT_DOUBLE_EQ(c.coupling[k], c.coupling[back - c.cols.begin()]);
      // Across a long face (1 / 0.1) or a short one (0.1 / 1).
      const bool same_column = i % 4 == j % 4;
      EXPECT_NEAR(c.coupling[k], same_column ? 10.0 : 0.1, 1e-12);
    }
}

TEST(Agglomeration, IsotropicCellsFormCompactGroupsOfAboutTheTargetSize) {
  const FvGeometry g = build_fv_geometry(test::quad_mesh(32));
  const CouplingGraph c = cell_coupling_graph(g);
  const AgglomerationLevel level = agglomerate(c, {});
  expect_partition(c, level);
  const double mean = static_cast<double>(c.nodes()) / static_cast<double>(level.coarse_nodes);
  EXPECT_GT(mean, 3.0);
  EXPECT_LE(mean, 4.5);
  for (const auto& m : members_of(level)) EXPECT_LE(m.size(), 5u);
}

TEST(Agglomeration, StretchedCellsFormLinesAcrossTheirLongFaces) {
  // Cells 1 wide and 0.01 high: the strong couplings are vertical, so every agglomerate is a
  // piece of one column.
  const FvGeometry g = grid(16, 32, 16.0, 0.32);
  const CouplingGraph c = cell_coupling_graph(g);
  const AgglomerationLevel level = agglomerate(c, {});
  expect_partition(c, level);
  for (const auto& m : members_of(level)) {
    for (Index i : m) EXPECT_EQ(i % 16, m.front() % 16) << "an agglomerate crosses the weak direction";
  }
  EXPECT_LT(level.coarse_nodes, c.nodes() / 3);
}

TEST(Agglomeration, CoarseningKeepsAreaCentroidsAndSharedLengths) {
  const FvGeometry g = build_fv_geometry(test::triangle_mesh(16));
  const CouplingGraph c = cell_coupling_graph(g);
  const AgglomerationLevel level = agglomerate(c, {});
  const CouplingGraph coarse = coarsen(c, level);
  ASSERT_EQ(coarse.nodes(), level.coarse_nodes);
  const auto sum = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); };
  EXPECT_NEAR(sum(coarse.area), 1.0, 1e-12);
  Vec2 first{}, coarse_first{};
  for (Index i = 0; i < c.nodes(); ++i) first += c.area[i] * c.centroid[i];
  for (Index I = 0; I < coarse.nodes(); ++I) coarse_first += coarse.area[I] * coarse.centroid[I];
  EXPECT_NEAR(first.x, coarse_first.x, 1e-12);
  EXPECT_NEAR(first.y, coarse_first.y, 1e-12);
  // The length shared between agglomerates is the fine length shared across their borders.
  double across = 0.0;
  for (Index i = 0; i < c.nodes(); ++i)
    for (Index k = c.row_offsets[i]; k < c.row_offsets[i + 1]; ++k)
      if (level.coarse_of[i] != level.coarse_of[c.cols[k]]) across += c.shared_length[k];
  EXPECT_NEAR(sum(coarse.shared_length), across, 1e-12);
  for (Index I = 0; I < coarse.nodes(); ++I) {
    std::set<Index> cols(coarse.cols.begin() + coarse.row_offsets[I], coarse.cols.begin() + coarse.row_offsets[I + 1]);
    EXPECT_EQ(cols.size(), static_cast<std::size_t>(coarse.row_offsets[I + 1] - coarse.row_offsets[I]))
        << "a neighbour is listed twice";
    EXPECT_FALSE(cols.count(I));
  }
}

TEST(Agglomeration, TheHierarchyShrinksToTheCoarsestSize) {
  const FvGeometry g = build_fv_geometry(test::polygon_mesh(64));
  const CouplingGraph c = cell_coupling_graph(g);
  AgglomerationOptions o;
  o.coarsest_nodes = 50;
  const auto levels = agglomeration_hierarchy(c, o);
  ASSERT_GE(levels.size(), 3u);
  Index nodes = c.nodes();
  CouplingGraph level_graph = c;
  for (const auto& level : levels) {
    expect_partition(level_graph, level);
    EXPECT_LT(1.5 * static_cast<double>(level.coarse_nodes), static_cast<double>(nodes));
    nodes = level.coarse_nodes;
    level_graph = coarsen(level_graph, level);
  }
  EXPECT_LE(nodes, 50);
  EXPECT_TRUE(preconditioner_levels(g, "ilu").levels.empty());
  EXPECT_FALSE(preconditioner_levels(g, "mg").levels.empty());
}

TEST(Agglomeration, TheGalerkinSumIsRestrictionTimesMatrixTimesInterpolation) {
  const FvGeometry g = build_fv_geometry(test::triangle_mesh(8));
  const AgglomerationLevel level = agglomerate(cell_coupling_graph(g), {});
  BlockCsr A = cell_graph_pattern(g);
  std::mt19937 rng(3);
  std::normal_distribution<double> d;
  for (Block4& B : A.blocks)
    for (int i = 0; i < 16; ++i) B.data()[i] = d(rng);
  BlockCsr C = coarse_pattern(A, level);
  galerkin_sum(A, level, C);
  std::vector<double> xc(4 * static_cast<std::size_t>(C.rows()));
  for (double& v : xc) v = d(rng);
  // P xc, A P xc, P^T A P xc.
  std::vector<double> x(4 * static_cast<std::size_t>(A.rows())), Ax(x.size()), expected(xc.size(), 0.0), got(xc.size());
  for (Index i = 0; i < A.rows(); ++i)
    for (int k = 0; k < 4; ++k) x[4 * i + k] = xc[4 * level.coarse_of[i] + k];
  multiply(A, x, Ax);
  for (Index i = 0; i < A.rows(); ++i)
    for (int k = 0; k < 4; ++k) expected[4 * level.coarse_of[i] + k] += Ax[4 * i + k];
  multiply(C, xc, got);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], 1e-10 * (1.0 + std::abs(expected[i])));
  for (Index I = 0; I < C.rows(); ++I) EXPECT_EQ(C.cols[C.diag[I]], I);
}

TEST(Agglomeration, OptionsOutOfRangeAreInputErrors) {
  AgglomerationOptions o;
  o.target_size = 1;
  EXPECT_THROW(validate(o), InputError);
  o = {};
  o.strong_fraction = 1.5;
  EXPECT_THROW(validate(o), InputError);
  o = {};
  o.coarsest_nodes = 0;
  EXPECT_THROW(validate(o), InputError);
}
