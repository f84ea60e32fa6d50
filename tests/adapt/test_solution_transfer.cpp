#include <gtest/gtest.h>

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
// source cell); a smooth one with error falling as the source is refined.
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
    for (Index t = 0; t < target.num_cells(); ++t) {
      const Vec2 x = cell_centroid(target, t);
      // The least-squares gradient of a linear field is exact away from degenerate stencils.
      EXPECT_NEAR(out[2 * t], lin(x), 1e-9);
      err = std::max(err, std::fabs(out[2 * t + 1] - smooth(x)));
      ++interior;
    }
    EXPECT_LT(err, 0.5 * previous) << "level " << level;
    previous = err;
  }
}

TEST(SolutionTransfer, RejectsWrongSizes) {
  const Mesh m = family(MeshFamily::quads, 0);
  std::vector<double> v(m.num_cells() * 4 - 1, 1.0);
  EXPECT_THROW(transfer_cell_field(m, v, 4, m), InputError);
}
