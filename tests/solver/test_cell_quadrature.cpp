// Exactness of the cell quadrature: every monomial up to the rule's degree is integrated to
// round-off on triangles, quads, polygons with hanging nodes and non-convex polygons whose centroid
// lies outside them; one degree higher is not (so the degree claimed is the degree delivered).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hymesh/cell_quadrature.hpp"
#include "hymesh/error.hpp"
#include "hymesh/mesh.hpp"

namespace hymesh {
namespace {

Mesh single_cell(const std::vector<Vec2>& pts) {
  Mesh m;
  std::vector<Index> nodes;
  for (const Vec2& p : pts) nodes.push_back(m.add_point(p));
  m.add_cell(nodes);
  return m;
}

double monomial(Vec2 p, int a, int b) { return std::pow(p.x, a) * std::pow(p.y, b); }

// Integral of x^a y^b over the polygon by Green's theorem, the boundary integral of
// x^(a+1) y^b / (a+1) dy, each edge by 5-point Gauss-Legendre (exact to degree 9 in the edge
// parameter): an independent route to the exact value.
double exact_integral(const std::vector<Vec2>& pts, int a, int b) {
  const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                        0.9061798459386640};
  const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                        0.4786286704993665, 0.2369268850561891};
  double sum = 0.0;
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 p = pts[i];
    const Vec2 q = pts[(i + 1) % n];
    for (int k = 0; k < 5; ++k) {
      const double t = 0.5 * (gx[k] + 1.0);
      const Vec2 r = p + t * (q - p);
      sum += 0.5 * gw[k] * std::pow(r.x, a + 1) / (a + 1) * std::pow(r.y, b) * (q.y - p.y);
    }
  }
  return sum;
}

double quadrature_integral(const Mesh& m, int degree, int a, int b) {
  std::vector<QuadraturePoint> qp;
  cell_quadrature(m, 0, degree, qp);
  double sum = 0.0;
  for (const auto& q : qp) sum += q.weight * monomial(q.point, a, b);
  return sum;
}

const std::vector<std::vector<Vec2>>& shapes() {
  static const std::vector<std::vector<Vec2>> s{
      {{0.1, 0.2}, {1.3, 0.4}, {0.5, 1.1}},                          // triangle
      {{0.0, 0.0}, {1.2, 0.1}, {1.4, 0.9}, {0.2, 1.3}},              // general quad
      {{0.0, 0.0}, {0.5, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}},  // quad with a hanging node
      {{0.0, 0.0},
       {0.5, 0.0},
       {1.0, 0.0},
       {1.0, 0.5},
       {1.0, 1.0},
       {0.5, 1.0},
       {0.0, 1.0},
       {0.0, 0.5}},  // voxel with four hanging nodes
      {{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {1.0, 0.4}, {0.0, 1.0}},  // non-convex pentagon
      // U shape: its centroid lies outside it, so the centroid triangles fold over
      {{0.0, 0.0},
       {3.0, 0.0},
       {3.0, 3.0},
       {2.0, 3.0},
       {2.0, 1.0},
       {1.0, 1.0},
       {1.0, 3.0},
       {0.0, 3.0}},
  };
  return s;
}

TEST(CellQuadrature, WeightsSumToArea) {
  for (const auto& s : shapes()) {
    const Mesh m = single_cell(s);
    for (int d = 1; d <= kMaxTriangleDegree; ++d) {
      std::vector<QuadraturePoint> qp;
      cell_quadrature(m, 0, d, qp);
      double sum = 0.0;
      for (const auto& q : qp) sum += q.weight;
      EXPECT_NEAR(sum, cell_area(m, 0), 1e-14 * std::abs(cell_area(m, 0)));
    }
  }
}

TEST(CellQuadrature, TriangleRulesHavePositiveWeightsInside) {
  for (int d = 1; d <= kMaxTriangleDegree; ++d) {
    double sum = 0.0;
    for (const auto& t : triangle_rule(d)) {
      EXPECT_GT(t.weight, 0.0);
      EXPECT_GT(t.l0, 0.0);
      EXPECT_GT(t.l1, 0.0);
      EXPECT_GT(t.l2, 0.0);
      EXPECT_NEAR(t.l0 + t.l1 + t.l2, 1.0, 1e-15);
      sum += t.weight;
    }
    EXPECT_NEAR(sum, 1.0, 1e-15) << "degree " << d;
  }
}

TEST(CellQuadrature, ExactForPolynomialsUpToDegree) {
  for (const auto& s : shapes()) {
    const Mesh m = single_cell(s);
    for (int d = 1; d <= kMaxTriangleDegree; ++d) {
      for (int a = 0; a <= d; ++a) {
        for (int b = 0; a + b <= d; ++b) {
          const double exact = exact_integral(s, a, b);
          const double got = quadrature_integral(m, d, a, b);
          EXPECT_NEAR(got, exact, 1e-12 * std::max(1.0, std::abs(exact)))
              << "shape with " << s.size() << " nodes, degree " << d << ", x^" << a << " y^" << b;
        }
      }
    }
  }
}

TEST(CellQuadrature, NotExactOneDegreeHigher) {
  // On a general triangle each rule misses some monomial of degree d + 1 (degree 3 is served by
  // the degree-4 rule, so check the rules actually stored: 1, 2, 4, 5).
  const std::vector<Vec2> tri = shapes()[0];
  const Mesh m = single_cell(tri);
  for (int d : {1, 2, 4, 5}) {
    double worst = 0.0;
    for (int a = 0; a <= d + 1; ++a) {
      const int b = d + 1 - a;
      const double exact = exact_integral(tri, a, b);
      worst = std::max(worst, std::abs(quadrature_integral(m, d, a, b) - exact) / std::abs(exact));
    }
    EXPECT_GT(worst, 1e-6) << "degree " << d << " rule is exact one degree higher than claimed";
  }
}

TEST(CellQuadrature, RejectsUnknownDegree) {
  EXPECT_THROW(triangle_rule(0), InputError);
  EXPECT_THROW(triangle_rule(kMaxTriangleDegree + 1), InputError);
}

}  // namespace
}  // namespace hymesh
