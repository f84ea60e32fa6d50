#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hymesh/error.hpp"
#include "hymesh/mesh_families.hpp"
#include "hymesh/solution_transfer.hpp"

using namespace hymesh;

namespace {
Mesh family(MeshFamily f, int level, std::uint64_t seed = 7) {
  FamilyOptions fo;
  fo.base = 8;
  fo.seed = seed;
  return family_mesh(f, level, fo);
}
}  // namespace

TEST(SolutionTransfer, EveryInteriorPointIsLocatedInTheRightCell) {
  const Mesh m = family(MeshFamily::polygons, 1);
  const CellLocator loc(m);
  for (Index c = 0; c < m.num_cells(); ++c) {
    const Vec2 p = cell_centroid(m, c);
    EXPECT_EQ(loc.locate(p), c);
  }
  EXPECT_EQ(loc.locate({2.0, 2.0}), kNoCell);
  EXPECT_NE(loc.nearest({2.0, 2.0}), kNoCell);
}

TEST(SolutionTransfer, PointsOnEdgesAndVerticesAreInside) {
  const Mesh m = family(MeshFamily::jittered_triangles, 0);
  const CellLocator loc(m);
  for (Index c = 0; c < m.num_cells(); ++c) {
    for (Index v : m.cell(c)) {
      EXPECT_TRUE(cell_contains(m, c, m.points[v]));
      EXPECT_NE(loc.locate(m.points[v]), kNoCell);
    }
  }
}

// A linear field transfers exactly between unrelated meshes (linear reconstruction in the
// source cell) wherever the limiter is inactive, i.e. away from the boundary, where a vertex of a
// source cell lies outside the hull of its ring's centroids; a smooth field converges everywhere.
TEST(SolutionTransfer, LinearFieldIsExactSmoothFieldConverges) {
  auto lin = [](Vec2 p) { return 1.0 + 2.0 * p.x - 3.0 * p.y; };
  auto smooth = [](Vec2 p) { return std::sin(3.0 * p.x) * std::cos(2.0 * p.y); };
  const Mesh target = family(MeshFamily::perturbed_quads, 2, 99);
  double previous = 1e300;
  for (int level = 0; level < 3; ++level) {
    const Mesh source = family(MeshFamily::jittered_triangles, level);
    std::vector<double> values(2 * source.num_cells());
    for (Index c = 0; c < source.num_cells(); ++c) {
      const Vec2 x = cell_centroid(source, c);
      values[2 * c] = lin(x);
      values[2 * c + 1] = smooth(x);
    }
    TransferStats stats;
    const auto out = transfer_cell_field(source, values, 2, target, &stats);
    EXPECT_EQ(stats.located, target.num_cells());
    double err = 0.0;
    Index interior = 0;
    const double margin = 2.5 / (8.0 * std::pow(2.0, level));  // 2.5 source cells
    for (Index t = 0; t < target.num_cells(); ++t) {
      const Vec2 x = cell_centroid(target, t);
      // The least-squares gradient of a linear field is exact away from degenerate stencils.
      if (std::min({x.x, x.y, 1.0 - x.x, 1.0 - x.y}) > margin) {
        EXPECT_NEAR(out[2 * t], lin(x), 1e-9);
      }
      err = std::max(err, std::fabs(out[2 * t + 1] - smooth(x)));
      ++interior;
    }
    EXPECT_LT(err, 0.5 * previous) << "level " << level;
    previous = err;
  }
}

// A shock captured over a few cells transfers without new extrema: every transferred value lies
// within the range of the source values (the unlimited linear reconstruction overshoots at the
// knees of the jump), and the jump is still reconstructed, not copied cell by cell.
TEST(SolutionTransfer, ShockTransfersWithoutOvershoot) {
  const Mesh source = family(MeshFamily::jittered_triangles, 1);
  const Mesh target = family(MeshFamily::perturbed_quads, 3, 99);
  auto shock = [](Vec2 x) { return 3.5 + 2.5 * std::tanh((x.x + 0.3 * x.y - 0.55) / 0.04); };
  std::vector<double> values(source.num_cells());
  double lo = 1e300, hi = -1e300;
  for (Index c = 0; c < source.num_cells(); ++c) {
    values[c] = shock(cell_centroid(source, c));
    lo = std::min(lo, values[c]);
    hi = std::max(hi, values[c]);
  }
  const auto out = transfer_cell_field(source, values, 1, target);
  const CellLocator locator(source);
  double err_transfer = 0.0, err_copy = 0.0;
  for (Index t = 0; t < target.num_cells(); ++t) {
    EXPECT_GE(out[t], lo - 1e-12);
    EXPECT_LE(out[t], hi + 1e-12);
    const Vec2 x = cell_centroid(target, t);
    err_transfer += std::fabs(out[t] - shock(x));
    err_copy += std::fabs(values[locator.locate(x)] - shock(x));
  }
  EXPECT_LT(err_transfer, 0.8 * err_copy);
}

TEST(SolutionTransfer, RejectsWrongSizes) {
  const Mesh m = family(MeshFamily::quads, 0);
  std::vector<double> v(m.num_cells() * 4 - 1, 1.0);
  EXPECT_THROW(transfer_cell_field(m, v, 4, m), InputError);
}

// The walk on a graded hybrid mesh (viscous layers around an ellipse, stitch triangles, voxels
// with hanging nodes): every cell's centroid and every cell's vertices are found, the centroids
// in their own cell, and a point in the ellipse's hole (inside the mesh's box, outside every
// cell) is reported outside without being snapped to a cell.
TEST(SolutionTransfer, LocatesOnGradedHybridMeshes) {
  const Mesh m = family(MeshFamily::hybrid, 1);
  const CellLocator loc(m);
  for (Index c = 0; c < m.num_cells(); ++c) {
    ASSERT_EQ(loc.locate(cell_centroid(m, c)), c) << "cell " << c;
    for (Index v : m.cell(c)) {
      const Index found = loc.locate(m.points[v]);
      ASSERT_NE(found, kNoCell);
      EXPECT_TRUE(cell_contains(m, found, m.points[v]));
    }
  }
  EXPECT_EQ(loc.locate({0.5, 0.5}), kNoCell);  // the ellipse is centred in the unit square
}
