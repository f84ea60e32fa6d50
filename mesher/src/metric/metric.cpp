#include "hymesh/metric.hpp"

#include <cmath>

namespace hymesh {

MetricEigen eigen(const Metric& m) {
  // Closed form for a symmetric 2x2 matrix; the half-difference is computed with hypot so that
  // nearly isotropic metrics keep accurate eigenvalues.
  const double mean = 0.5 * (m.a + m.c);
  const double r = std::hypot(0.5 * (m.a - m.c), m.b);
  MetricEigen e;
  e.l1 = mean + r;
  e.l2 = mean - r;
  if (r == 0.0) return e;  // isotropic: any basis
  const double theta = 0.5 * std::atan2(2.0 * m.b, m.a - m.c);
  e.e1 = {std::cos(theta), std::sin(theta)};
  e.e2 = perp(e.e1);
  return e;
}

Metric from_eigen(const MetricEigen& e) {
  return {e.l1 * e.e1.x * e.e1.x + e.l2 * e.e2.x * e.e2.x,
          e.l1 * e.e1.x * e.e1.y + e.l2 * e.e2.x * e.e2.y,
          e.l1 * e.e1.y * e.e1.y + e.l2 * e.e2.y * e.e2.y};
}

Metric metric_from_spacing(double h1, double h2, Vec2 e1) {
  const Vec2 u = normalized(e1);
  return from_eigen({1.0 / (h1 * h1), 1.0 / (h2 * h2), u, perp(u)});
}

double determinant(const Metric& m) { return m.a * m.c - m.b * m.b; }

bool is_spd(const Metric& m) {
  return std::isfinite(m.a) && std::isfinite(m.b) && std::isfinite(m.c) && m.a > 0.0 &&
         determinant(m) > 0.0;
}

Metric intersect(const Metric& m1, const Metric& m2) {
  // Simultaneous reduction: with L the Cholesky factor of M1 (M1 = L L^T), the symmetric
  // N = L^-1 M2 L^-T has eigenvectors w; P = L^-T W diagonalises both metrics. In that basis the
  // intersection takes the larger eigenvalue of each pair (1 for M1, mu for M2).
  const double l11 = std::sqrt(m1.a);
  const double l21 = m1.b / l11;
  const double l22 = std::sqrt(m1.c - l21 * l21);
  // L^-1 = [[1/l11, 0], [-l21/(l11 l22), 1/l22]].
  const double i11 = 1.0 / l11, i21 = -l21 / (l11 * l22), i22 = 1.0 / l22;
  // N = Li M2 Li^T.
  const double t11 = i11 * m2.a, t12 = i11 * m2.b;
  const double t21 = i21 * m2.a + i22 * m2.b, t22 = i21 * m2.b + i22 * m2.c;
  const Metric n{t11 * i11, t11 * i21 + t12 * i22, t21 * i21 + t22 * i22};
  MetricEigen en = eigen(n);
  en.l1 = std::max(en.l1, 1.0);
  en.l2 = std::max(en.l2, 1.0);
  const Metric d = from_eigen(en);  // max(N, I) in N's eigenbasis
  // Result = L d L^T.
  const double u11 = l11 * d.a, u12 = l11 * d.b;
  const double u21 = l21 * d.a + l22 * d.b, u22 = l21 * d.b + l22 * d.c;
  return {u11 * l11, u11 * l21 + u12 * l22, u21 * l21 + u22 * l22};
}

Metric log_metric(const Metric& m) {
  MetricEigen e = eigen(m);
  e.l1 = std::log(e.l1);
  e.l2 = std::log(e.l2);
  return from_eigen(e);
}

Metric exp_metric(const Metric& log_m) {
  MetricEigen e = eigen(log_m);
  e.l1 = std::exp(e.l1);
  e.l2 = std::exp(e.l2);
  return from_eigen(e);
}

Metric interpolate_log_euclidean(std::span<const Metric> metrics, std::span<const double> weights) {
  Metric sum{0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < metrics.size() && k < weights.size(); ++k) {
    const Metric l = log_metric(metrics[k]);
    sum.a += weights[k] * l.a;
    sum.b += weights[k] * l.b;
    sum.c += weights[k] * l.c;
  }
  return exp_metric(sum);
}

Box make_extent(Vec2 a, Vec2 b, const ExtentOptions& options) {
  Box box;
  if (options.kind == ExtentKind::exact) {
    box = box_of(a, b);
  } else {
    const Vec2 c = 0.5 * (a + b);
    const double r = 0.5 * norm(b - a);
    box = {{c.x - r, c.y - r}, {c.x + r, c.y + r}};
  }
  const double fx = 0.01 * options.grow_percent * box.width() + options.grow_by;
  const double fy = 0.01 * options.grow_percent * box.height() + options.grow_by;
  return box.grown(fx, fy);
}

std::vector<MetricSource> sources_from_geometry(const Geometry& geometry,
                                                const SegmentMetricOptions& options) {
  std::vector<MetricSource> out;
  for (const Loop& loop : geometry.loops) {
    const Index n = num_segments(loop);
    for (Index i = 0; i < n; ++i) {
      const Vec2 a = loop.points[i], b = loop.points[(i + 1) % n];
      const double h = norm(b - a);
      if (!(h > 0.0)) continue;  // validation rejects these; generated loops never have them
      out.push_back({metric_from_spacing(h, options.normal_ratio * h, (b - a) / h),
                     make_extent(a, b, options.extent)});
    }
  }
  return out;
}

MetricSource source_from_spacing_box(const SpacingBox& box) {
  const double t = box.angle_deg * (M_PI / 180.0);
  return {metric_from_spacing(box.h_along, box.h_across, {std::cos(t), std::sin(t)}), box.region};
}

Metric implied_metric(const Mesh& mesh, Index cell) {
  const auto nodes = mesh.cell(cell);
  const std::size_t n = nodes.size();
  // Second moments about the first node (shifted for accuracy), by the shoelace-type formulas.
  const Vec2 o = mesh.points[nodes[0]];
  double area = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 p = mesh.points[nodes[k]] - o, q = mesh.points[nodes[(k + 1) % n]] - o;
    const double w = cross(p, q);
    area += 0.5 * w;
    sx += w * (p.x + q.x) / 6.0;
    sy += w * (p.y + q.y) / 6.0;
    sxx += w * (p.x * p.x + p.x * q.x + q.x * q.x) / 12.0;
    syy += w * (p.y * p.y + p.y * q.y + q.y * q.y) / 12.0;
    sxy += w * (2.0 * p.x * p.y + p.x * q.y + q.x * p.y + 2.0 * q.x * q.y) / 24.0;
  }
  const double cx = sx / area, cy = sy / area;
  const double cxx = sxx / area - cx * cx, cyy = syy / area - cy * cy, cxy = sxy / area - cx * cy;
  const double det = cxx * cyy - cxy * cxy;
  const double k = n == 3 ? 24.0 : 12.0;
  return {cyy / (det * k), -cxy / (det * k), cxx / (det * k)};
}

std::vector<MetricSource> sources_from_mesh(const Mesh& mesh, const ExtentOptions& extent) {
  std::vector<MetricSource> out;
  out.reserve(mesh.num_cells());
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    const Metric m = implied_metric(mesh, c);
    if (!is_spd(m)) continue;  // degenerate cells imply no spacing
    Box box;
    for (const Index v : mesh.cell(c)) box.include(mesh.points[v]);
    const double fx = 0.01 * extent.grow_percent * box.width() + extent.grow_by;
    const double fy = 0.01 * extent.grow_percent * box.height() + extent.grow_by;
    out.push_back({m, box.grown(fx, fy)});
  }
  return out;
}

}  // namespace hymesh
