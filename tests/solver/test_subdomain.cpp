#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hymesh/forces.hpp"
#include "hymesh/partition.hpp"
#include "hymesh/subdomain.hpp"
#include "solver_test_problems.hpp"

using namespace hymesh;

namespace {

// A state with shocks' worth of variation: smooth waves plus cell-to-cell noise, so that
// gradients, the limiter and the wall pressure all differ from cell to cell.
std::vector<Conserved> rough_state(const FvGeometry& g, const Primitive& inf) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  std::vector<Conserved> U(g.num_cells());
  for (Index c = 0; c < g.num_cells(); ++c) {
    const Vec2 x = g.centroid[c];
    Primitive w = inf;
    w.rho *= 1.0 + 0.3 * std::sin(3.0 * x.x + x.y) + noise(rng);
    w.u *= 1.0 + 0.2 * std::cos(2.0 * x.y) + noise(rng);
    w.v += 0.1 * inf.u * std::sin(4.0 * x.x) + noise(rng) * inf.u;
    w.p *= 1.0 + 0.4 * std::sin(2.0 * x.x * x.y) + noise(rng);
    U[c] = to_conserved(w);
  }
  return U;
}

double relative_difference(const Conserved& a, const Conserved& b) {
  double d = 0.0, n = 0.0;
  for (int k = 0; k < 4; ++k) {
    d = std::max(d, std::abs(a[k] - b[k]));
    n = std::max(n, std::abs(b[k]));
  }
  return d / std::max(n, 1e-300);
}

struct SplitResult {
  double worst = 0.0;  // largest relative difference of an owned cell's residual
  Forces forces;       // the parts' forces added up
};

SplitResult residual_of_parts(const EulerProblem& whole, const std::vector<Conserved>& U,
                              const std::vector<Conserved>& R, const CellPartition& part, int rings) {
  SplitResult out;
  for (int rank = 0; rank < part.parts; ++rank) {
    const Subdomain s = build_subdomain(*whole.geometry, part.part, rank, rings);
    const EulerProblem local = localize_problem(whole, s);
    std::vector<Conserved> Ul(s.geometry.num_cells()), Rl(s.geometry.num_cells());
    for (Index c = 0; c < s.geometry.num_cells(); ++c) Ul[c] = U[s.global_cell[c]];
    ResidualWorkspace ws;
    compute_residual(local, Ul, Rl, ws);
    for (Index c = 0; c < s.num_owned; ++c)
      out.worst = std::max(out.worst, relative_difference(Rl[c], R[s.global_cell[c]]));
    const Forces f = compute_forces(local, ws, ForceReference{});
    out.forces.cl += f.cl;
    out.forces.cd += f.cd;
    out.forces.cm += f.cm;
  }
  return out;
}

}  // namespace

// The property the distributed solver rests on: with two rings of halo cells, every owned
// cell's second-order residual (gradients, limiter, wall states) is the whole mesh's, and the
// parts' forces add up to the whole mesh's.
TEST(Subdomain, OwnedResidualsAndForcesAreTheWholeMeshs) {
  auto rc = test::ramp_case(40, 20, 2);
  const EulerProblem& whole = rc->problem;
  const FvGeometry& g = rc->geometry;
  const std::vector<Conserved> U = rough_state(g, whole.reference);
  std::vector<Conserved> R(g.num_cells());
  ResidualWorkspace ws;
  compute_residual(whole, U, R, ws);
  const Forces f = compute_forces(whole, ws, ForceReference{});
  ASSERT_GT(std::abs(f.cd), 1e-3);
  for (int parts : {2, 3, 5}) {
    const SplitResult r = residual_of_parts(whole, U, R, partition_cells(g, parts), 2);
    EXPECT_LT(r.worst, 1e-11) << parts << " parts";
    EXPECT_NEAR(r.forces.cd, f.cd, 1e-12 * std::abs(f.cd));
    EXPECT_NEAR(r.forces.cl, f.cl, 1e-12 * std::abs(f.cl) + 1e-14);
    EXPECT_NEAR(r.forces.cm, f.cm, 1e-12 * std::abs(f.cm) + 1e-14);
  }
  // One ring is not enough: the face neighbours' gradients miss part of their stencil.
  EXPECT_GT(residual_of_parts(whole, U, R, partition_cells(g, 3), 1).worst, 1e-6);
}

TEST(Subdomain, NumberingOwnershipAndCutFaces) {
  auto rc = test::ramp_case(24, 12, 2);
  const FvGeometry& g = rc->geometry;
  const CellPartition part = partition_cells(g, 3);
  Index owned_total = 0;
  for (int rank = 0; rank < 3; ++rank) {
    const Subdomain s = build_subdomain(g, part.part, rank);
    const FvGeometry& lg = s.geometry;
    owned_total += s.num_owned;
    EXPECT_EQ(lg.num_owned(), s.num_owned);
    EXPECT_GT(s.num_halo(), 0);
    for (Index c = 0; c < lg.num_cells(); ++c) {
      EXPECT_EQ(s.owner[c] == rank, c < s.num_owned) << c;
      EXPECT_EQ(s.owner[c], part.part[s.global_cell[c]]);
      // Within the owned cells the global order is kept.
      if (c > 0 && c < s.num_owned) {
        EXPECT_LT(s.global_cell[c - 1], s.global_cell[c]);
      }
    }
    for (Index f = 0; f < lg.num_faces(); ++f) {
      const Index G = s.global_face[f];
      EXPECT_DOUBLE_EQ(lg.length[f], g.length[G]);
      // The normal points out of the local left cell, whichever way the whole mesh had it.
      const Vec2 out = lg.face_center[f] - lg.centroid[lg.faces.left[f]];
      EXPECT_GT(dot(out, lg.normal[f]), 0.0) << f;
      if (lg.faces.marker[f] == s.cut_marker) {
        EXPECT_GE(lg.faces.left[f], s.num_owned);  // only halo cells reach the cut
        EXPECT_EQ(lg.faces.right[f], kNoCell);
      }
    }
    EXPECT_EQ(lg.markers.back(), kCutMarkerName);
    EXPECT_EQ(localize_problem(rc->problem, s).boundary.size(), lg.markers.size());
  }
  EXPECT_EQ(owned_total, g.num_cells());
  // The one-pass count of the partition's statistics agrees with the subdomains themselves.
  const std::vector<Index> halo = halo_cells_per_part(g, part);
  for (int rank = 0; rank < 3; ++rank) EXPECT_EQ(halo[rank], build_subdomain(g, part.part, rank).num_halo()) << rank;
  EXPECT_EQ(halo_cells_per_part(g, part, 1)[0], build_subdomain(g, part.part, 0, 1).num_halo());
  EXPECT_THROW(build_subdomain(g, std::vector<int>(g.num_cells(), 0), 1), std::invalid_argument);
}
