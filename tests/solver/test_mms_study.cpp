#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hymesh/error.hpp"
#include "hymesh/mesh_generators.hpp"
#include "hymesh/mms_study.hpp"

using namespace hymesh;

namespace {

MmsMeshResult synthetic(double h, const ErrorNorms& e) {
  MmsMeshResult r;
  r.h = h;
  r.error = e;
  return r;
}

MmsRunOptions first_order() {
  MmsRunOptions o;
  o.disc.order = 1;
  o.disc.limiter = false;
  o.residual_drop_orders = 8.0;
  return o;
}

}  // namespace

// Errors C h^p in each norm and variable, with a different p for each: the orders come back for
// the norm and variable asked, between each pair of successive meshes.
TEST(MmsStudy, ObservedOrdersPickTheNormAndVariable) {
  std::vector<MmsMeshResult> runs;
  for (double h : {0.2, 0.1, 0.04}) {
    ErrorNorms e;
    for (int v = 0; v < 4; ++v) {
      e.l1[v] = 3.0 * std::pow(h, 1.0 + v);
      e.l2[v] = 0.5 * std::pow(h, 2.0 + 0.1 * v);
      e.linf[v] = 7.0 * std::pow(h, 0.5 + v);
    }
    runs.push_back(synthetic(h, e));
  }
  for (int v = 0; v < 4; ++v) {
    const auto l1 = observed_orders(runs, 0, v), l2 = observed_orders(runs, 1, v),
               linf = observed_orders(runs, 2, v);
    ASSERT_EQ(l1.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_NEAR(l1[i], 1.0 + v, 1e-12);
      EXPECT_NEAR(l2[i], 2.0 + 0.1 * v, 1e-12);
      EXPECT_NEAR(linf[i], 0.5 + v, 1e-12);
    }
  }
  EXPECT_TRUE(observed_orders({runs[0]}, 1, 0).empty());
}

// One run on a small grid: the counts and size of the mesh, a converged solve from the exact
// averages, and norms that agree with the per-cell errors it returns.
TEST(MmsStudy, OneRunConvergesAndItsNormsMatchItsCellErrors) {
  RectangleGrid grid;
  grid.nx = grid.ny = 8;
  const Mesh mesh = rectangle_quads(grid);
  const ManufacturedSolution mms(MmsSet::subsonic);
  const MmsMeshResult r = run_mms_on_mesh(mesh, mms, first_order());
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_FALSE(r.diverged);
  EXPECT_EQ(r.cells, 64);
  EXPECT_EQ(r.points, 81);
  EXPECT_EQ(r.faces, 2 * 8 * 9);
  EXPECT_NEAR(r.h, 0.125, 1e-15);
  // Stopped where asked: 8 orders below the uniform state's residual.
  EXPECT_LE(r.residual_final, r.residual_reference * 1e-8 * (1.0 + 1e-12));
  ASSERT_EQ(r.cell_error.size(), 4u * 64u);
  for (int v = 0; v < 4; ++v) {
    double linf = 0.0, l1 = 0.0;
    for (Index c = 0; c < 64; ++c) {
      const double e = std::fabs(r.cell_error[4 * c + v]);
      linf = std::max(linf, e);
      l1 += e / 64.0;  // equal cells: area-weighted and plain means agree
    }
    EXPECT_GT(linf, 0.0) << v;  // a discretization error exists at first order
    EXPECT_NEAR(r.error.linf[v], linf, 1e-12 * linf) << v;
    EXPECT_NEAR(r.error.l1[v], l1, 1e-9 * l1) << v;
    EXPECT_LE(r.error.l1[v], r.error.l2[v] * (1.0 + 1e-12));
    EXPECT_LE(r.error.l2[v], r.error.linf[v] * (1.0 + 1e-12));
  }
}

// Halving the mesh size lowers the first-order scheme's error.
TEST(MmsStudy, TheErrorFallsWithTheMesh) {
  const ManufacturedSolution mms(MmsSet::subsonic);
  std::vector<MmsMeshResult> runs;
  for (int n : {8, 16}) {
    RectangleGrid grid;
    grid.nx = grid.ny = n;
    runs.push_back(run_mms_on_mesh(rectangle_quads(grid), mms, first_order()));
    ASSERT_TRUE(runs.back().converged) << runs.back().message;
  }
  EXPECT_LT(runs[1].error.l2[0], 0.75 * runs[0].error.l2[0]);
  EXPECT_GT(observed_orders(runs, 1, 0)[0], 0.5);
}

TEST(MmsStudy, AnEmptyMeshIsRefused) {
  EXPECT_THROW(run_mms_on_mesh(Mesh{}, ManufacturedSolution(MmsSet::subsonic), first_order()), InputError);
}
