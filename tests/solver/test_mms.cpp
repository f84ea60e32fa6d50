// Manufactured solutions: the constants, the exact source against finite differences and a hand
// derivation, the cell integrals against the divergence theorem, and the error norms.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hymesh/dual.hpp"
#include "hymesh/error.hpp"
#include "hymesh/mms.hpp"

namespace hymesh {
namespace {

constexpr double kPi = 3.14159265358979323846;

// nx x ny quads on [x0, x0 + w] x [y0, y0 + h], node rows skewed by `skew` so cells are not
// rectangles.
Mesh grid(int nx, int ny, double x0, double y0, double w, double h, double skew) {
  Mesh m;
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const double s = static_cast<double>(i) / nx;
      const double t = static_cast<double>(j) / ny;
      m.add_point({x0 + w * s + skew * w * t * (1.0 - t) * std::sin(kPi * s), y0 + h * t});
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Index a = j * (nx + 1) + i;
      m.add_cell({a, a + 1, a + nx + 2, a + nx + 1});
    }
  }
  return m;
}

std::array<double, 4> flux_x(const ManufacturedSolution& mms, double x, double y) {
  const auto w = mms.primitive(Vec2{x, y});
  std::array<double, 4> q{w[0], w[0] * w[1], w[0] * w[2],
                          w[3] / (mms.gamma() - 1.0) + 0.5 * w[0] * (w[1] * w[1] + w[2] * w[2])};
  std::array<double, 4> f, g;
  euler_fluxes(q, mms.gamma(), f, g);
  return f;
}
std::array<double, 4> flux_y(const ManufacturedSolution& mms, double x, double y) {
  const auto q = mms.conserved({x, y});
  std::array<double, 4> f, g;
  euler_fluxes(q, mms.gamma(), f, g);
  return g;
}

TEST(Mms, SetNames) {
  EXPECT_EQ(mms_set_from_name("supersonic"), MmsSet::supersonic);
  EXPECT_EQ(mms_set_from_name("subsonic"), MmsSet::subsonic);
  EXPECT_EQ(mms_set_name(MmsSet::subsonic), "subsonic");
  EXPECT_THROW(mms_set_from_name("transonic"), InputError);
}

TEST(Mms, PrimitiveFollowsRoysTable) {
  const ManufacturedSolution sup(MmsSet::supersonic);
  const double x = 0.3, y = 0.7;
  const auto w = sup.primitive(Vec2{x, y});
  EXPECT_NEAR(w[0], 1.0 + 0.15 * std::sin(kPi * x) - 0.1 * std::cos(0.5 * kPi * y), 1e-15);
  EXPECT_NEAR(w[1], 800.0 + 50.0 * std::sin(1.5 * kPi * x) - 30.0 * std::cos(0.6 * kPi * y), 1e-12);
  EXPECT_NEAR(w[2], 800.0 - 75.0 * std::cos(0.5 * kPi * x) + 40.0 * std::sin(2.0 / 3.0 * kPi * y),
              1e-12);
  EXPECT_NEAR(w[3], 1e5 + 0.2e5 * std::cos(2.0 * kPi * x) + 0.5e5 * std::sin(kPi * y), 1e-9);

  const ManufacturedSolution sub(MmsSet::subsonic);
  const auto s = sub.primitive(Vec2{x, y});
  EXPECT_NEAR(s[0],
              1.0 + 0.1 * std::sin(0.75 * kPi * x) + 0.15 * std::cos(kPi * y) +
                  0.08 * std::cos(1.25 * kPi * x * y),
              1e-15);
  EXPECT_NEAR(s[3],
              1e5 - 0.3e5 * std::cos(kPi * x) + 0.2e5 * std::sin(1.25 * kPi * y) -
                  0.25e5 * std::sin(0.75 * kPi * x * y),
              1e-9);
}

TEST(Mms, MachRegimeOnUnitSquare) {
  const ManufacturedSolution sup(MmsSet::supersonic), sub(MmsSet::subsonic);
  double min_sup = 1e9, max_sub = 0.0;
  for (int i = 0; i <= 40; ++i) {
    for (int j = 0; j <= 40; ++j) {
      const Vec2 p{i / 40.0, j / 40.0};
      for (int which = 0; which < 2; ++which) {
        const auto w = (which == 0 ? sup : sub).primitive(p);
        ASSERT_GT(w[0], 0.0);
        ASSERT_GT(w[3], 0.0);
        const double mach = std::hypot(w[1], w[2]) / std::sqrt(1.4 * w[3] / w[0]);
        if (which == 0)
          min_sup = std::min(min_sup, mach);
        else
          max_sub = std::max(max_sub, mach);
      }
    }
  }
  EXPECT_GT(min_sup, 1.0);  // supersonic everywhere: every face is upwinded from one side
  EXPECT_LT(max_sub, 1.0);
}

TEST(Mms, DualNumbersDifferentiateProductsQuotientsAndTrig) {
  using D = Dual<2>;
  const D x = D::variable(0.7, 0);
  const D y = D::variable(-1.3, 1);
  const D f = sin(x * y) / (1.0 + x * x) + sqrt(cos(y) * cos(y) + 2.0) - y;
  const double xv = 0.7, yv = -1.3;
  const double dfdx = yv * std::cos(xv * yv) / (1 + xv * xv) -
                      std::sin(xv * yv) * 2 * xv / ((1 + xv * xv) * (1 + xv * xv));
  const double dfdy = xv * std::cos(xv * yv) / (1 + xv * xv) -
                      std::cos(yv) * std::sin(yv) / std::sqrt(std::cos(yv) * std::cos(yv) + 2) - 1;
  EXPECT_NEAR(f.grad[0], dfdx, 1e-14);
  EXPECT_NEAR(f.grad[1], dfdy, 1e-14);
}

// S = dF/dx + dG/dy by fourth-order central differences.
TEST(Mms, SourceMatchesFiniteDifferences) {
  for (MmsSet set : {MmsSet::supersonic, MmsSet::subsonic}) {
    const ManufacturedSolution mms(set);
    const double h = 1e-3;
    for (Vec2 p : {Vec2{0.1, 0.2}, Vec2{0.5, 0.5}, Vec2{0.83, 0.37}, Vec2{0.99, 0.01}}) {
      const auto s = mms.source(p);
      for (std::size_t k = 0; k < 4; ++k) {
        const auto fd = [&](auto flux, Vec2 dir) {
          const auto at = [&](double t) { return flux(mms, p.x + t * dir.x, p.y + t * dir.y)[k]; };
          return (-at(2 * h) + 8 * at(h) - 8 * at(-h) + at(-2 * h)) / (12 * h);
        };
        const double dfdx = fd(flux_x, Vec2{1, 0});
        const double dgdy = fd(flux_y, Vec2{0, 1});
        // Scale: the size of the two terms, so a cancellation does not make the test vacuous.
        const double scale = std::abs(dfdx) + std::abs(dgdy);
        EXPECT_NEAR(s[k], dfdx + dgdy, 1e-7 * scale)
            << mms_set_name(set) << " component " << k << " at " << p.x << "," << p.y;
      }
    }
  }
}

TEST(Mms, MassSourceMatchesHandDerivation) {
  // Supersonic set, continuity: d(rho u)/dx + d(rho v)/dy, derivatives of Roy's terms by hand.
  const ManufacturedSolution mms(MmsSet::supersonic);
  const double x = 0.41, y = 0.67;
  const auto w = mms.primitive(Vec2{x, y});
  const double rho_x = 0.15 * kPi * std::cos(kPi * x);
  const double rho_y = 0.1 * 0.5 * kPi * std::sin(0.5 * kPi * y);
  const double u_x = 50.0 * 1.5 * kPi * std::cos(1.5 * kPi * x);
  const double v_y = 40.0 * (2.0 / 3.0) * kPi * std::cos(2.0 / 3.0 * kPi * y);
  const double mass = rho_x * w[1] + w[0] * u_x + rho_y * w[2] + w[0] * v_y;
  EXPECT_NEAR(mms.source({x, y})[0], mass, 1e-12 * std::abs(mass));
}

TEST(Mms, ConstantFieldHasNoSource) {
  std::array<MmsTerm, 4> rows{};
  rows[0].phi0 = 1.2;
  rows[1].phi0 = 30.0;
  rows[2].phi0 = -10.0;
  rows[3].phi0 = 9e4;
  const ManufacturedSolution mms(rows, 1.4, 1.0);
  for (double v : mms.source({0.3, 0.8})) EXPECT_EQ(v, 0.0);
  EXPECT_THROW(ManufacturedSolution(rows, 1.0, 1.0), InputError);
  EXPECT_THROW(ManufacturedSolution(rows, 1.4, 0.0), InputError);
}

// Divergence theorem: the cell integrals of S summed over a mesh equal the outward flux of the
// exact state through the domain boundary. Checks the source, the quadrature and the signs at once.
TEST(Mms, SourceIntegralsSatisfyDivergenceTheorem) {
  const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                        0.9061798459386640};
  const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                        0.4786286704993665, 0.2369268850561891};
  for (MmsSet set : {MmsSet::supersonic, MmsSet::subsonic}) {
    for (int cells : {6, 12}) {
      const ManufacturedSolution mms(set);
      const Mesh m = grid(cells, cells - 1, 0.0, 0.0, 1.0, 1.0, 0.3);
      const auto integrals = mms_source_integrals(m, mms);
      std::array<double, 4> total{};
      for (Index c = 0; c < m.num_cells(); ++c)
        for (std::size_t k = 0; k < 4; ++k) total[k] += integrals[4 * c + k];
      // Boundary of the skewed grid: its left and right sides are straight (sin(0) = sin(pi) = 0),
      // top and bottom are straight too (t(1 - t) = 0): the unit square, counter-clockwise.
      const Vec2 corners[5] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
      std::array<double, 4> boundary{};
      for (int e = 0; e < 4; ++e) {
        const Vec2 a = corners[e], b = corners[e + 1];
        const Vec2 n{b.y - a.y, -(b.x - a.x)};  // outward, length of the side
        // 16 panels of 5-point Gauss-Legendre per side: the flux is smooth, not polynomial.
        for (int panel = 0; panel < 16; ++panel) {
          for (int g = 0; g < 5; ++g) {
            const double t = (panel + 0.5 * (gx[g] + 1.0)) / 16.0;
            const Vec2 p = a + t * (b - a);
            const auto q = mms.conserved(p);
            std::array<double, 4> f, gg;
            euler_fluxes(q, mms.gamma(), f, gg);
            for (std::size_t k = 0; k < 4; ++k)
              boundary[k] += 0.5 * gw[g] / 16.0 * (f[k] * n.x + gg[k] * n.y);
          }
        }
      }
      for (std::size_t k = 0; k < 4; ++k) {
        double scale = 0.0;
        for (Index c = 0; c < m.num_cells(); ++c) scale += std::abs(integrals[4 * c + k]);
        // The degree-5 rule's error falls as h^6 (h^7 summed): 1e-6 relative on 6 x 5 cells.
        const double tol = (cells == 6 ? 1e-6 : 2e-8) * scale;
        EXPECT_NEAR(total[k], boundary[k], tol)
            << mms_set_name(set) << " component " << k << " cells " << cells;
      }
    }
  }
}

TEST(Mms, CellAveragesApproachCentroidValuesAtSecondOrder) {
  const ManufacturedSolution mms(MmsSet::subsonic);
  double previous = 0.0;
  for (int n : {4, 8, 16}) {
    const Mesh m = grid(n, n, 0.0, 0.0, 1.0, 1.0, 0.2);
    const auto avg = mms_exact_cell_averages(m, mms);
    double worst = 0.0;
    for (Index c = 0; c < m.num_cells(); ++c) {
      worst = std::max(worst, std::abs(avg[4 * c] - mms.conserved(cell_centroid(m, c))[0]));
    }
    if (previous > 0.0) {
      const double order = std::log2(previous / worst);
      EXPECT_GT(order, 1.8);
      EXPECT_LT(order, 2.2);
    }
    previous = worst;
  }
}

TEST(Mms, ErrorNormsAreAreaWeighted) {
  // Two cells: areas 1 and 3 (a 1x1 and a 3x1 quad).
  Mesh m;
  for (Vec2 p : {Vec2{0, 0}, Vec2{1, 0}, Vec2{4, 0}, Vec2{4, 1}, Vec2{1, 1}, Vec2{0, 1}})
    m.add_point(p);
  m.add_cell({0, 1, 4, 5});
  m.add_cell({1, 2, 3, 4});
  const std::vector<double> exact{1, 2, 3, 4, 1, 2, 3, 4};
  const std::vector<double> numerical{1.4, 2, 3, 4, 0.8, 2, 3, 5};
  const ErrorNorms e = discretization_error(m, numerical, exact);
  EXPECT_NEAR(e.l1[0], (0.4 * 1 + 0.2 * 3) / 4.0, 1e-14);
  EXPECT_NEAR(e.l2[0], std::sqrt((0.16 * 1 + 0.04 * 3) / 4.0), 1e-14);
  EXPECT_NEAR(e.linf[0], 0.4, 1e-14);
  EXPECT_EQ(e.l1[1], 0.0);
  EXPECT_NEAR(e.l2[3], std::sqrt(3.0 / 4.0), 1e-14);
  EXPECT_NEAR(e.linf[3], 1.0, 1e-14);
  EXPECT_THROW(discretization_error(m, std::vector<double>(7, 0.0), exact), InputError);
}

TEST(Mms, ObservedOrderAndMeshSize) {
  EXPECT_NEAR(observed_order(4e-3, 1e-3, 0.2, 0.1), 2.0, 1e-12);
  EXPECT_NEAR(observed_order(2e-3, 1e-3, 0.2, 0.1), 1.0, 1e-12);
  EXPECT_NEAR(mesh_size(grid(5, 5, 0, 0, 2.0, 2.0, 0.0)), 0.4, 1e-14);
}

}  // namespace
}  // namespace hymesh
