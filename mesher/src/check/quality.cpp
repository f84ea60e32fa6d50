#include "hymesh/quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace hymesh {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kSqrt3 = 1.7320508075688772935;
// Turn angle below which a node of a polygon counts as lying on a straight side (a hanging node).
// Mid-edge nodes of axis-aligned voxels are exactly collinear; the tolerance only absorbs the
// rounding of midpoints of rotated sides.
constexpr double kStraightTurn = 1e-9;

// Interior angle at b of the outline a -> b -> c, in radians, measured counter-clockwise from
// (c - b) to (a - b): the inside of a counter-clockwise outline. Reflex corners give > pi.
double interior_angle(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 u = c - b;
  const Vec2 v = a - b;
  double t = std::atan2(cross(u, v), dot(u, v));
  if (t < 0.0) t += 2.0 * std::numbers::pi;
  return t;
}

void angle_range(std::span<const Vec2> p, CellQuality& q) {
  const std::size_t n = p.size();
  double lo = kInf, hi = -kInf;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = interior_angle(p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  q.min_angle_deg = lo * 180.0 / std::numbers::pi;
  q.max_angle_deg = hi * 180.0 / std::numbers::pi;
}

// Verdict triangle metrics on p[0..2]; `area` is the signed area.
void triangle_metrics(std::span<const Vec2> p, double area, CellQuality& q) {
  const Vec2 e0 = p[1] - p[0], e1 = p[2] - p[1], e2 = p[0] - p[2];
  const double l0 = norm(e0), l1 = norm(e1), l2 = norm(e2);
  const double hmax = std::max({l0, l1, l2});
  const double sum_sq = l0 * l0 + l1 * l1 + l2 * l2;
  if (area > 0.0) {
    // Inradius r = 2A/P: aspect ratio hmax / (2 sqrt(3) r) (Pebay and Baker 2003).
    q.aspect_ratio = hmax * (l0 + l1 + l2) / (4.0 * kSqrt3 * area);
    // Frobenius condition number of the corner Jacobian relative to the equilateral triangle.
    q.condition = sum_sq / (4.0 * kSqrt3 * area);
    q.shape = 1.0 / q.condition;
  } else {
    q.aspect_ratio = kInf;
    q.condition = kInf;
    q.shape = 0.0;
  }
  // Every corner of a triangle has Jacobian 2A; the worst corner is the one between the two
  // longest edges.
  const double max_product = std::max({l0 * l1, l1 * l2, l2 * l0});
  q.scaled_jacobian = max_product > 0.0 ? (2.0 / kSqrt3) * (2.0 * area) / max_product : 0.0;
  q.skew = kNaN;
}

// Verdict quadrilateral metrics on p[0..3]; `area` is the signed area.
void quad_metrics(std::span<const Vec2> p, double area, CellQuality& q) {
  std::array<Vec2, 4> e;  // e[i] = p[i+1] - p[i]
  std::array<double, 4> len;
  for (int i = 0; i < 4; ++i) {
    e[i] = p[(i + 1) % 4] - p[i];
    len[i] = norm(e[i]);
  }
  double min_scaled = kInf;
  double max_cond = 0.0;
  double min_shape = kInf;
  bool inverted_corner = false;
  for (int i = 0; i < 4; ++i) {
    // Corner i spans the outgoing edge e[i] and the reversed incoming edge -e[i-1].
    const Vec2 out = e[i];
    const Vec2 in = -e[(i + 3) % 4];
    const double alpha = cross(out, in);
    const double lp = len[i] * len[(i + 3) % 4];
    const double sq = len[i] * len[i] + len[(i + 3) % 4] * len[(i + 3) % 4];
    min_scaled = std::min(min_scaled, lp > 0.0 ? alpha / lp : 0.0);
    if (alpha <= 0.0) {
      inverted_corner = true;
    } else {
      max_cond = std::max(max_cond, sq / (2.0 * alpha));
      min_shape = std::min(min_shape, 2.0 * alpha / sq);
    }
  }
  q.scaled_jacobian = min_scaled;
  if (inverted_corner || area <= 0.0) {
    q.condition = kInf;
    q.shape = 0.0;
  } else {
    q.condition = max_cond;
    q.shape = min_shape;
  }
  const double hmax = std::max({len[0], len[1], len[2], len[3]});
  // Generalises the triangle's hmax P / (4 sqrt(3) A) (Pebay 2004); the square gives 1.
  q.aspect_ratio = area > 0.0 ? hmax * (len[0] + len[1] + len[2] + len[3]) / (4.0 * area) : kInf;
  // Principal axes join the midpoints of opposite sides; skew is |cos| of the angle between them.
  const Vec2 x1 = (p[1] - p[0]) + (p[2] - p[3]);
  const Vec2 x2 = (p[2] - p[1]) + (p[3] - p[0]);
  const double n1 = norm(x1), n2 = norm(x2);
  q.skew = (n1 > 0.0 && n2 > 0.0) ? std::abs(dot(x1, x2)) / (n1 * n2) : 0.0;
}

// Metrics of a true polygon (five or more corners), see the header.
void polygon_metrics(std::span<const Vec2> p, double area, CellQuality& q) {
  const std::size_t n = p.size();
  double perimeter = 0.0;
  double min_sin = kInf;
  for (std::size_t i = 0; i < n; ++i) {
    perimeter += norm(p[(i + 1) % n] - p[i]);
    min_sin = std::min(min_sin, std::sin(interior_angle(p[(i + n - 1) % n], p[i], p[(i + 1) % n])));
  }
  const double nd = static_cast<double>(n);
  const double regular_sin = std::sin(std::numbers::pi * (nd - 2.0) / nd);
  q.shape = perimeter > 0.0 ? std::max(0.0, 4.0 * nd * std::tan(std::numbers::pi / nd) * area /
                                                (perimeter * perimeter))
                            : 0.0;
  q.scaled_jacobian = min_sin / regular_sin;
  q.aspect_ratio = kNaN;
  q.condition = kNaN;
  q.skew = kNaN;
}

// True when the outline goes straight on at b (a -> b -> c turns by less than kStraightTurn).
bool is_straight(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 u = b - a;
  const Vec2 v = c - b;
  const double d = dot(u, v);
  if (d <= 0.0) return false;
  return std::abs(cross(u, v)) <= kStraightTurn * d;
}

// Gathers the cell's points into `out`, dropping straight nodes of cells with five or more nodes.
void corner_points(const Mesh& mesh, Index c, std::vector<Vec2>& all, std::vector<Vec2>& out) {
  const auto nodes = mesh.cell(c);
  const std::size_t n = nodes.size();
  all.resize(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = mesh.points[nodes[i]];
  out.clear();
  if (n <= 4) {
    out = all;
    return;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!is_straight(all[(i + n - 1) % n], all[i], all[(i + 1) % n])) out.push_back(all[i]);
  // A polygon with (numerically) every node straight is degenerate: keep all nodes so the metrics
  // report it rather than an empty corner list.
  if (out.size() < 3) out = all;
}

CellQuality quality_of(const Mesh& mesh, Index c, std::vector<Vec2>& all, std::vector<Vec2>& pts) {
  CellQuality q;
  corner_points(mesh, c, all, pts);
  q.area = cell_area(mesh, c);
  if (pts.size() < 3) {
    q.min_angle_deg = q.max_angle_deg = q.aspect_ratio = q.condition = q.skew = kNaN;
    q.scaled_jacobian = q.shape = 0.0;
    return q;
  }
  angle_range(pts, q);
  if (pts.size() == 3)
    triangle_metrics(pts, q.area, q);
  else if (pts.size() == 4)
    quad_metrics(pts, q.area, q);
  else
    polygon_metrics(pts, q.area, q);
  return q;
}

void accumulate(MetricStats& s, double v, double& sum) {
  if (std::isnan(v)) return;
  if (s.count == 0) {
    s.min = s.max = v;
  } else {
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  sum += v;
  ++s.count;
}

}  // namespace

const std::array<const char*, kNumQualityMetrics>& quality_metric_names() {
  static const std::array<const char*, kNumQualityMetrics> names{
      "area", "min_angle", "max_angle", "aspect_ratio", "skew", "condition", "scaled_jacobian",
      "shape"};
  return names;
}

double quality_metric(const CellQuality& q, int k) {
  switch (k) {
    case 0: return q.area;
    case 1: return q.min_angle_deg;
    case 2: return q.max_angle_deg;
    case 3: return q.aspect_ratio;
    case 4: return q.skew;
    case 5: return q.condition;
    case 6: return q.scaled_jacobian;
    case 7: return q.shape;
    default: return kNaN;
  }
}

CellQuality cell_quality(const Mesh& mesh, Index c) {
  std::vector<Vec2> all, pts;
  return quality_of(mesh, c, all, pts);
}

int corner_count(const Mesh& mesh, Index c) {
  std::vector<Vec2> all, pts;
  corner_points(mesh, c, all, pts);
  return static_cast<int>(pts.size());
}

std::vector<CellQuality> compute_quality(const Mesh& mesh) {
  const Index nc = mesh.num_cells();
  std::vector<CellQuality> out(static_cast<std::size_t>(nc));
#pragma omp parallel
  {
    std::vector<Vec2> all, pts;
#pragma omp for schedule(static)
    for (Index c = 0; c < nc; ++c) out[static_cast<std::size_t>(c)] = quality_of(mesh, c, all, pts);
  }
  return out;
}

void add_quality_fields(MeshData& data) {
  const auto quality = compute_quality(data.mesh);
  const auto& names = quality_metric_names();
  for (int k = 0; k < kNumQualityMetrics; ++k) {
    CellField field;
    field.name = std::string("quality_") + names[static_cast<std::size_t>(k)];
    field.components = 1;
    field.values.resize(quality.size());
    for (std::size_t c = 0; c < quality.size(); ++c) field.values[c] = quality_metric(quality[c], k);
    auto it = std::find_if(data.fields.begin(), data.fields.end(),
                           [&](const CellField& f) { return f.name == field.name; });
    if (it != data.fields.end())
      *it = std::move(field);
    else
      data.fields.push_back(std::move(field));
  }
}

QualitySummary summarize_quality(const Mesh& mesh, const std::vector<CellQuality>& quality) {
  QualitySummary s;
  s.points = mesh.num_points();
  std::array<std::array<double, kNumQualityMetrics>, kNumRegions> sums{};
  std::array<double, kNumQualityMetrics> all_sums{};
  const Index nc = std::min<Index>(mesh.num_cells(), static_cast<Index>(quality.size()));
  for (Index c = 0; c < nc; ++c) {
    // A cell without a region entry (a malformed mesh built in code) counts as background.
    const std::size_t r =
        static_cast<std::size_t>(c) < mesh.cell_region.size()
            ? std::min<std::size_t>(static_cast<std::size_t>(mesh.cell_region[c]), kNumRegions - 1)
            : 0;
    const CellQuality& q = quality[static_cast<std::size_t>(c)];
    const Index size = mesh.cell_size(c);
    for (RegionQuality* rq : {&s.region[r], &s.all}) {
      ++rq->cells;
      if (size == 3)
        ++rq->triangles;
      else if (size == 4)
        ++rq->quads;
      else
        ++rq->polygons;
      if (!(q.area > 0.0)) ++rq->negative_cells;
    }
    for (int k = 0; k < kNumQualityMetrics; ++k) {
      const double v = quality_metric(q, k);
      const auto kk = static_cast<std::size_t>(k);
      accumulate(s.region[r].metrics[kk], v, sums[r][kk]);
      accumulate(s.all.metrics[kk], v, all_sums[kk]);
    }
  }
  // Distinct nodes per region: a node shared by two regions counts in both (as in the thesis's
  // tables, whose per-region point counts add up to more than the mesh's).
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(mesh.num_points()), 0);
  for (Index c = 0; c < nc; ++c) {
    const std::size_t r =
        static_cast<std::size_t>(c) < mesh.cell_region.size()
            ? std::min<std::size_t>(static_cast<std::size_t>(mesh.cell_region[c]), kNumRegions - 1)
            : 0;
    for (Index v : mesh.cell(c)) {
      if (v < 0 || v >= mesh.num_points()) continue;
      std::uint8_t& bits = seen[static_cast<std::size_t>(v)];
      const auto bit = static_cast<std::uint8_t>(1u << r);
      if (!(bits & bit)) ++s.region[r].points;
      if (!bits) ++s.all.points;
      bits = static_cast<std::uint8_t>(bits | bit);
    }
  }
  auto finish = [](RegionQuality& rq, const std::array<double, kNumQualityMetrics>& sum) {
    for (std::size_t k = 0; k < rq.metrics.size(); ++k) {
      MetricStats& m = rq.metrics[k];
      if (m.count == 0)
        m.min = m.mean = m.max = kNaN;
      else
        m.mean = sum[k] / static_cast<double>(m.count);
    }
  };
  for (std::size_t r = 0; r < s.region.size(); ++r) finish(s.region[r], sums[r]);
  finish(s.all, all_sums);
  return s;
}

}  // namespace hymesh
