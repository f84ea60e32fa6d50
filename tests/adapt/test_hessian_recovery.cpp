#include <gtest/gtest.h>

#include <cmath>

#include "hymesh/error.hpp"
#include "hymesh/hessian_recovery.hpp"
#include "hymesh/mesh_families.hpp"
#include "adapt_test_fields.hpp"

using namespace hymesh;

using test::cell_average_quadratic;

class HessianOnFamily : public ::testing::TestWithParam<MeshFamily> {};

// A quadratic's Hessian is recovered exactly from its cell averages on every mesh family,
// including perturbed quads, irregular triangles and polygons with hanging nodes.
TEST_P(HessianOnFamily, QuadraticIsRecoveredExactly) {
  FamilyOptions fo;
  fo.base = 8;
  const Mesh m = family_mesh(GetParam(), 1, fo);
  const double hxx = 3.0, hxy = -1.25, hyy = 0.5;
  auto q = [&](Vec2 p) {
    return 2.0 + 0.7 * p.x - 1.1 * p.y + 0.5 * hxx * p.x * p.x + hxy * p.x * p.y +
           0.5 * hyy * p.y * p.y;
  };
  std::vector<double> values(m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c) values[c] = cell_average_quadratic(m, c, q);
  const auto h = recover_hessian(m, values);
  for (Index c = 0; c < m.num_cells(); ++c) {
    EXPECT_NEAR(h[c].xx, hxx, 1e-7) << "cell " << c;
    EXPECT_NEAR(h[c].xy, hxy, 1e-7) << "cell " << c;
    EXPECT_NEAR(h[c].yy, hyy, 1e-7) << "cell " << c;
  }
}

// Several fields at once: each one's gradient and Hessian exact for quadratics, as one at a time.
TEST_P(HessianOnFamily, DerivativesOfSeveralQuadraticsAtOnce) {
  FamilyOptions fo;
  fo.base = 8;
  const Mesh m = family_mesh(GetParam(), 1, fo);
  // q_k = k + a_k x + b_k y + x^2 (k + 1) / 2 - k x y + y^2 / 2, k = 0, 1, 2
  auto q = [](int k, Vec2 p) {
    return k + (0.7 - k) * p.x + (0.3 * k - 1.1) * p.y + 0.5 * (k + 1) * p.x * p.x - k * p.x * p.y +
           0.5 * p.y * p.y;
  };
  const Index nc = m.num_cells();
  std::vector<double> values(3 * static_cast<std::size_t>(nc)), first(nc);
  for (Index c = 0; c < nc; ++c)
    for (int k = 0; k < 3; ++k)
      values[3 * c + k] = cell_average_quadratic(m, c, [&](Vec2 p) { return q(k, p); });
  for (Index c = 0; c < nc; ++c) first[c] = values[3 * c + 1];
  const CellDerivatives d = recover_derivatives(m, values, 3);
  const auto single = recover_hessian(m, first);
  for (Index c = 0; c < nc; ++c) {
    const Vec2 x = cell_centroid(m, c);
    for (int k = 0; k < 3; ++k) {
      const Vec2 g = d.gradient[3 * c + k];
      EXPECT_NEAR(g.x, (0.7 - k) + (k + 1) * x.x - k * x.y, 1e-7) << "cell " << c << " field " << k;
      EXPECT_NEAR(g.y, (0.3 * k - 1.1) - k * x.x + x.y, 1e-7) << "cell " << c << " field " << k;
      EXPECT_NEAR(d.hessian[3 * c + k].xx, k + 1.0, 1e-7);
      EXPECT_NEAR(d.hessian[3 * c + k].xy, -1.0 * k, 1e-7);
      EXPECT_NEAR(d.hessian[3 * c + k].yy, 1.0, 1e-7);
    }
    EXPECT_NEAR(single[c].xy, d.hessian[3 * c + 1].xy, 1e-9);
  }
}

// For a smooth non-polynomial field the recovered Hessian converges to the exact one.
TEST_P(HessianOnFamily, SmoothFieldConverges) {
  auto f = [](Vec2 p) { return std::sin(2.0 * p.x) * std::cos(3.0 * p.y); };
  auto exact = [](Vec2 p) {
    return Hessian{-4.0 * std::sin(2.0 * p.x) * std::cos(3.0 * p.y),
                   -6.0 * std::cos(2.0 * p.x) * std::sin(3.0 * p.y),
                   -9.0 * std::sin(2.0 * p.x) * std::cos(3.0 * p.y)};
  };
  std::vector<double> errors;
  for (int level = 0; level < 3; ++level) {
    FamilyOptions fo;
    fo.base = 8;
    const Mesh m = family_mesh(GetParam(), level, fo);
    std::vector<double> values(m.num_cells());
    // Cell averages of the smooth field: the quadratic-exact edge-midpoint rule on the four
    // halves of each fan triangle, accurate to O(h^4), far below the fit's own error.
    for (Index c = 0; c < m.num_cells(); ++c) {
      const auto n = m.cell(c);
      const Vec2 p0 = m.points[n[0]];
      double area = 0.0, integral = 0.0;
      for (std::size_t k = 1; k + 1 < n.size(); ++k) {
        const Vec2 p1 = m.points[n[k]], p2 = m.points[n[k + 1]];
        const Vec2 m01 = 0.5 * (p0 + p1), m12 = 0.5 * (p1 + p2), m20 = 0.5 * (p2 + p0);
        const Vec2 tri[4][3] = {{p0, m01, m20}, {m01, p1, m12}, {m20, m12, p2}, {m01, m12, m20}};
        for (const auto& t : tri) {
          const double a = 0.5 * cross(t[1] - t[0], t[2] - t[0]);
          integral += a / 3.0 *
                      (f(0.5 * (t[0] + t[1])) + f(0.5 * (t[1] + t[2])) + f(0.5 * (t[2] + t[0])));
          area += a;
        }
      }
      values[c] = integral / area;
    }
    const auto h = recover_hessian(m, values);
    double sum = 0.0, total_area = 0.0;
    for (Index c = 0; c < m.num_cells(); ++c) {
      const Hessian e = exact(cell_centroid(m, c));
      const double a = cell_area(m, c);
      sum += a * ((h[c].xx - e.xx) * (h[c].xx - e.xx) + 2.0 * (h[c].xy - e.xy) * (h[c].xy - e.xy) +
                  (h[c].yy - e.yy) * (h[c].yy - e.yy));
      total_area += a;
    }
    errors.push_back(std::sqrt(sum / total_area));
  }
  for (std::size_t k = 1; k < errors.size(); ++k)
    EXPECT_LT(errors[k], 0.75 * errors[k - 1]) << "level " << k << ": " << errors[k - 1] << " -> "
                                               << errors[k];
  EXPECT_LT(errors.back(), 1.0);  // |H| is up to 9 here
}

INSTANTIATE_TEST_SUITE_P(Families, HessianOnFamily,
                         ::testing::ValuesIn(all_mesh_families().begin(), all_mesh_families().end()),
                         [](const auto& p) { return std::string(mesh_family_name(p.param)); });

TEST(HessianRecovery, AreaCovarianceOfASquare) {
  FamilyOptions fo;
  fo.base = 1;
  const Mesh m = family_mesh(MeshFamily::quads, 0, fo);  // the unit square
  const Hessian s = cell_area_covariance(m, 0);
  EXPECT_NEAR(s.xx, 1.0 / 12.0, 1e-15);
  EXPECT_NEAR(s.xy, 0.0, 1e-15);
  EXPECT_NEAR(s.yy, 1.0 / 12.0, 1e-15);
}

TEST(HessianRecovery, RejectsBadValues) {
  const Mesh m = family_mesh(MeshFamily::quads, 0);
  std::vector<double> values(m.num_cells(), 1.0);
  EXPECT_THROW(recover_hessian(m, std::span<const double>(values.data(), values.size() - 1)),
               InputError);
  values[3] = std::nan("");
  EXPECT_THROW(recover_hessian(m, values), InputError);
  EXPECT_THROW(recover_derivatives(m, values, 0), InputError);
  EXPECT_THROW(recover_derivatives(m, values, 2), InputError);  // half the values two fields need
}
