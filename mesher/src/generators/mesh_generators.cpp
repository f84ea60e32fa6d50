#include "hymesh/mesh_generators.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "hymesh/error.hpp"

namespace hymesh {

namespace {

// A structured (nx+1) x (ny+1) node grid with node (i, j) at index j * (nx + 1) + i, marked on
// its four sides. quad_split: 0 quads, 1 rising, 2 falling, 3 alternating.
Mesh structured(int nx, int ny, const std::vector<Vec2>& nodes, const std::array<std::string, 4>& markers,
                int quad_split) {
  Mesh m;
  m.points = nodes;
  const auto id = [nx](int i, int j) { return static_cast<Index>(j * (nx + 1) + i); };
  m.cell_nodes.reserve(static_cast<std::size_t>(nx) * ny * 6);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Index a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      const int split = quad_split == 3 ? 1 + (i + j) % 2 : quad_split;
      if (split == 0) {
        m.add_cell({a, b, c, d});
      } else if (split == 1) {
        m.add_cell({a, b, c});
        m.add_cell({a, c, d});
      } else {
        m.add_cell({a, b, d});
        m.add_cell({b, c, d});
      }
    }
  const int mb = m.marker_id(markers[0]), mr = m.marker_id(markers[1]), mt = m.marker_id(markers[2]),
            ml = m.marker_id(markers[3]);
  for (int i = 0; i < nx; ++i) m.add_boundary_edge(id(i, 0), id(i + 1, 0), mb);
  for (int j = 0; j < ny; ++j) m.add_boundary_edge(id(nx, j), id(nx, j + 1), mr);
  for (int i = nx; i > 0; --i) m.add_boundary_edge(id(i, ny), id(i - 1, ny), mt);
  for (int j = ny; j > 0; --j) m.add_boundary_edge(id(0, j), id(0, j - 1), ml);
  return m;
}

std::vector<Vec2> rectangle_nodes(const RectangleGrid& g) {
  if (g.nx < 1 || g.ny < 1) throw InputError("rectangle grid", fmt::format("needs nx, ny >= 1 (got {}, {})", g.nx, g.ny));
  std::vector<Vec2> p;
  p.reserve(static_cast<std::size_t>(g.nx + 1) * (g.ny + 1));
  for (int j = 0; j <= g.ny; ++j)
    for (int i = 0; i <= g.nx; ++i)
      p.push_back({g.lo.x + (g.hi.x - g.lo.x) * i / g.nx, g.lo.y + (g.hi.y - g.lo.y) * j / g.ny});
  return p;
}

void check_cells(const Mesh& m, const char* what) {
  for (Index c = 0; c < m.num_cells(); ++c)
    if (!(cell_area(m, c) > 0.0))
      throw InputError(what, fmt::format("cell {} is inverted (area {:.3e}): the grid folds", c, cell_area(m, c)));
}

// Growth ratio r with h0 (r^n - 1) / (r - 1) = L (bisection; r = 1 when h0 n >= L).
double geometric_ratio(double h0, int n, double L) {
  if (h0 * n >= L) return 1.0;
  double lo = 1.0, hi = 2.0;
  const auto total = [&](double r) { return h0 * (std::pow(r, n) - 1.0) / (r - 1.0); };
  while (total(hi) < L) hi *= 2.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (total(mid) < L ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

Mesh rectangle_quads(const RectangleGrid& grid) {
  return structured(grid.nx, grid.ny, rectangle_nodes(grid), grid.markers, 0);
}

Mesh rectangle_triangles(const RectangleGrid& grid, Diagonal diagonal) {
  const int split = diagonal == Diagonal::rising ? 1 : diagonal == Diagonal::falling ? 2 : 3;
  return structured(grid.nx, grid.ny, rectangle_nodes(grid), grid.markers, split);
}

std::vector<Vec2> naca0012_loop(int per_side, bool sharp) {
  if (per_side < 4) throw InputError("naca0012", fmt::format("needs at least 4 intervals per side, got {}", per_side));
  const auto half_thickness = [sharp](double x) {
    if (sharp)
      return 0.594689181 * (0.298222773 * std::sqrt(x) - 0.127125232 * x - 0.357907906 * x * x +
                            0.291984971 * x * x * x - 0.105174606 * x * x * x * x);
    return 0.6 * (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x + 0.2843 * x * x * x -
                  0.1015 * x * x * x * x);
  };
  std::vector<Vec2> p;
  // Upper surface from the trailing edge to the leading edge, then the lower one back.
  for (int k = 0; k <= per_side; ++k) {
    const double x = 0.5 * (1.0 + std::cos(std::numbers::pi * k / per_side));
    p.push_back({x, half_thickness(x)});
  }
  for (int k = per_side - 1; k >= 0; --k) {
    const double x = 0.5 * (1.0 + std::cos(std::numbers::pi * k / per_side));
    p.push_back({x, -half_thickness(x)});
  }
  if (sharp) {
    p.pop_back();  // (1, 0) closes onto the first point
    p.front().y = 0.0;  // the formula leaves round-off at x = 1
  }
  return p;
}

Mesh ogrid(std::span<const Vec2> loop, const OgridOptions& opt) {
  const int n = static_cast<int>(loop.size());
  const int mj = opt.radial_cells;
  if (n < 8) throw InputError("ogrid", fmt::format("the airfoil loop has {} points, needs at least 8", n));
  if (mj < 2) throw InputError("ogrid", "needs at least 2 radial cells");
  double perimeter = 0.0;
  std::vector<double> arc(n + 1, 0.0);
  double twice_area = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec2 a = loop[i], b = loop[(i + 1) % n];
    perimeter += norm(b - a);
    arc[i + 1] = perimeter;
    twice_area += cross(a, b);
  }
  if (!(twice_area > 0.0)) throw InputError("ogrid", "the airfoil loop must run counter-clockwise");
  for (int i = 0; i < n; ++i)
    if (norm(opt.center - loop[i]) >= opt.farfield_radius)
      throw InputError("ogrid", fmt::format("airfoil point {} lies outside the far-field circle", i));

  // Wall normals (out of the body) from the two neighbouring edges.
  std::vector<Vec2> normal(n), outer(n);
  for (int i = 0; i < n; ++i) {
    const Vec2 e0 = loop[i] - loop[(i + n - 1) % n], e1 = loop[(i + 1) % n] - loop[i];
    const Vec2 nn = Vec2{e0.y, -e0.x} / norm(e0) + Vec2{e1.y, -e1.x} / norm(e1);
    normal[i] = normalized(nn);
    // Far-field points evenly by index, as a conformal map's circle-plane angles are: with them
    // spread by arc length instead, the lines from the clustered trailing-edge points (cosine
    // spacing, ~N^-2 apart) left the wall fanned by the normals and were pulled back together
    // toward far-field points as close as they were, so cells behind the trailing edge were up
    // to 404 and 858 times longer than wide at N 256 and 512 (the aspect ratio doubling with N)
    // and the 525k-cell M 0.8 solve diverged there (solver/README.md). Evenly by index, the cells
    // more than 2 chords from mid-chord stay within 4.1:1 at N 64-512.
    const double theta = 2.0 * std::numbers::pi * i / n;
    outer[i] = opt.center + opt.farfield_radius * Vec2{std::cos(theta), std::sin(theta)};
  }
  // Radial distribution s_j in [0, 1], geometric from the wall. The first height follows the
  // smallest wall spacing (the trailing edge's, with cosine points), so the cells there are about
  // square: with the mean spacing instead, the trailing-edge cells of a 128-point-per-side grid
  // were 50 times taller than wide and M 0.5 came out 5 % low in CL with 19 counts of drag
  // (0.1793 and 5 counts at the smallest spacing; solver/README.md).
  double smallest = perimeter;
  for (int i = 0; i < n; ++i) smallest = std::min(smallest, arc[i + 1] - arc[i]);
  const double mean_distance = opt.farfield_radius;
  const double h0 = opt.wall_aspect * smallest / mean_distance;
  const double r = geometric_ratio(h0, mj, 1.0);
  std::vector<double> s(mj + 1, 0.0);
  double h = h0;
  for (int j = 1; j <= mj; ++j) {
    s[j] = s[j - 1] + h;
    h *= r;
  }
  for (int j = 1; j <= mj; ++j) s[j] /= s[mj];

  Mesh m;
  m.points.reserve(static_cast<std::size_t>(n) * (mj + 1));
  for (int j = 0; j <= mj; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec2 ray = outer[i] - loop[i];
      const double L = norm(ray);
      const double d = s[j] * L;
      // The grid line leaves the wall along the normal and turns smoothly onto the straight ray;
      // the blend weight reaches 1 well before the far field, so the outer nodes are exact.
      const double b = std::min(1.0, d / opt.blend_distance);
      const double w = b * b * (3.0 - 2.0 * b);
      const Vec2 dir = normalized((1.0 - w) * normal[i] + w * (ray / L));
      Vec2 p = loop[i] + d * dir;
      if (j == mj) p = outer[i];
      m.points.push_back(p);
    }
  const auto id = [n](int i, int j) { return static_cast<Index>(j * n + (i % n)); };
  for (int j = 0; j < mj; ++j)
    for (int i = 0; i < n; ++i)
      // The loop is counter-clockwise about the body, so (i, j) -> (i, j+1) -> (i+1, j+1) -> (i+1, j)
      // is counter-clockwise in the fluid.
      m.add_cell({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  // If the orientation came out clockwise (the loop's sense relative to the rays), flip all.
  if (cell_area(m, 0) < 0.0) {
    for (Index c = 0; c < m.num_cells(); ++c) {
      auto b = m.cell_nodes.begin() + m.cell_offsets[c];
      std::reverse(b, b + m.cell_size(c));
    }
  }
  check_cells(m, "ogrid");
  const int mw = m.marker_id(opt.wall_marker), mf = m.marker_id(opt.farfield_marker);
  (void)mw;
  (void)mf;
  mark_open_edges(m, "__open");
  // Split the open edges by where they lie: ring 0 is the wall, ring mj the far field.
  const int open = m.find_marker("__open");
  for (auto& e : m.boundary)
    if (e.marker == open) e.marker = e.a < n ? mw : mf;
  m.markers.pop_back();
  return m;
}

Mesh ramp_channel(const RampChannelOptions& opt) {
  if (!(opt.ramp_angle_deg > 0.0 && opt.ramp_angle_deg < 60.0))
    throw InputError("ramp channel", fmt::format("ramp angle {} deg is outside (0, 60)", opt.ramp_angle_deg));
  if (!(opt.ramp_start > 0.0 && opt.ramp_start < opt.length))
    throw InputError("ramp channel", "the ramp must start inside the channel");
  const double t = std::tan(opt.ramp_angle_deg * std::numbers::pi / 180.0);
  if (!((opt.length - opt.ramp_start) * t < opt.height))
    throw InputError("ramp channel", "the ramp reaches the upper boundary");
  if (opt.nx < 2 || opt.ny < 1) throw InputError("ramp channel", "needs nx >= 2, ny >= 1");
  // Columns: the corner on a grid line, spacing as even as the split allows.
  const int n_flat = std::clamp(static_cast<int>(std::lround(opt.nx * opt.ramp_start / opt.length)), 1, opt.nx - 1);
  std::vector<double> xs(opt.nx + 1);
  for (int i = 0; i <= n_flat; ++i) xs[i] = opt.ramp_start * i / n_flat;
  for (int i = n_flat; i <= opt.nx; ++i)
    xs[i] = opt.ramp_start + (opt.length - opt.ramp_start) * (i - n_flat) / (opt.nx - n_flat);
  std::vector<Vec2> p;
  p.reserve(static_cast<std::size_t>(opt.nx + 1) * (opt.ny + 1));
  for (int j = 0; j <= opt.ny; ++j)
    for (int i = 0; i <= opt.nx; ++i) {
      const double yb = xs[i] > opt.ramp_start ? (xs[i] - opt.ramp_start) * t : 0.0;
      p.push_back({xs[i], yb + (opt.height - yb) * j / opt.ny});
    }
  Mesh m = structured(opt.nx, opt.ny, p, opt.markers, opt.triangles ? 1 : 0);
  check_cells(m, "ramp channel");
  return m;
}

}  // namespace hymesh
