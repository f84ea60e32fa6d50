#include "hymesh/mesh_families.hpp"

#include <fmt/core.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <ostream>
#include <random>
#include <stdexcept>
#include <vector>

#include "hymesh/atomic_file.hpp"
#include "hymesh/background_mesh.hpp"
#include "hymesh/case_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/mesh_generators.hpp"
#include "hymesh/pipeline.hpp"
#include "hymesh/stitch.hpp"

namespace hymesh {

namespace {

constexpr std::array<std::string_view, 7> kFamilyNames{
    "quads",    "perturbed_quads",       "triangles", "jittered_triangles",
    "polygons", "triangulated_polygons", "hybrid"};
constexpr double kTwoPi = 6.283185307179586476925;

// Uniform in [0, 1) from the top 53 bits: the standard fixes mt19937_64's sequence but not
// uniform_real_distribution's, so this keeps meshes identical everywhere.
double unit_random(std::mt19937_64& gen) { return static_cast<double>(gen() >> 11) * 0x1.0p-53; }

void check_options(int level, const FamilyOptions& o) {
  const auto where = "mesh family";
  if (level < 0)
    throw InputError(where, fmt::format("refinement level must be >= 0, got {}", level));
  if (o.base < 1)
    throw InputError(where, fmt::format("base cells per side must be >= 1, got {}", o.base));
  if (!(o.perturbation >= 0.0 && o.perturbation < 0.35)) {
    throw InputError(where, fmt::format("perturbation must lie in [0, 0.35) of the spacing (larger "
                                        "moves can fold cells), got {}",
                                        o.perturbation));
  }
  if (!(o.domain.hi.x > o.domain.lo.x && o.domain.hi.y > o.domain.lo.y)) {
    throw InputError(where, fmt::format("empty rectangle [{}, {}] x [{}, {}]", o.domain.lo.x,
                                        o.domain.hi.x, o.domain.lo.y, o.domain.hi.y));
  }
  const double cells = std::pow(static_cast<double>(o.base) * std::exp2(level), 2.0);
  if (cells > std::exp2(28)) {
    throw InputError(where, fmt::format("level {} with base {} asks for {:.3g} cells (limit 2^28)",
                                        level, o.base, cells));
  }
}

// The split-tree background of the polygon families: a quad-tree (aspect-ratio limit 1) with
// leaves of side h0 = side / (base 2^level), refined to h0 / 2 in a band of fixed width around
// a circle (centre of the square, radius 0.3 side), with the tree's gradation constraints. The
// band keeps its physical width as h0 halves, so every level has the same proportion of fine
// cells and the same transitions, and h halves from level to level.
Mesh split_tree_polygons(int level, const FamilyOptions& o) {
  const double side = o.domain.hi.x - o.domain.lo.x;
  const auto where = "mesh family 'polygons'";
  if (std::abs((o.domain.hi.y - o.domain.lo.y) - side) > 1e-12 * side) {
    throw InputError(where, "needs a square domain (the split-tree root is a square)");
  }
  if ((o.base & (o.base - 1)) != 0) {
    throw InputError(where,
                     fmt::format("needs a power-of-two base (tree leaves halve), got {}", o.base));
  }
  const double h0 = side / (o.base * std::exp2(level));
  Box domain{o.domain.lo, o.domain.hi};
  SplitTreeOptions to;
  to.aspect_ratio_limit = 1.0;
  // Slightly above h0 and h0 / 2, so round-off in the leaf sizes never adds a level.
  to.max_spacing = 1.01 * h0;
  const Metric fine = isotropic_metric(0.51 * h0);
  const Vec2 centre = domain.center();
  const double radius = 0.3 * side, band = 0.06 * side;
  constexpr int kSegments = 128;
  std::vector<MetricSource> sources;
  sources.reserve(kSegments);
  for (int i = 0; i < kSegments; ++i) {
    const double t0 = kTwoPi * i / kSegments, t1 = kTwoPi * (i + 1) / kSegments;
    const Vec2 a = centre + radius * Vec2{std::cos(t0), std::sin(t0)};
    const Vec2 b = centre + radius * Vec2{std::cos(t1), std::sin(t1)};
    sources.push_back({fine, box_of(a, b).grown(band, band)});
  }
  const SplitTree tree = build_split_tree(domain, sources, to);
  BackgroundOptions bo;
  bo.form = OutputForm::polygon;
  bo.boundary_marker = o.marker;
  return background_mesh(tree, bo);
}


// A loop held in memory as the loop-file reader would give it: every point unnamed, so that
// its segments take the body's or the outer boundary's marker.
RawLoop held_loop(const std::vector<Vec2>& points) {
  RawLoop loop;
  loop.points = points;
  loop.lines.assign(points.size(), 0);
  loop.segment_names.assign(points.size(), "");
  return loop;
}

// n points of equal arc length (to the accuracy of a 2^16-interval table of the arc length) on
// the ellipse with semi-axes a, b, rotated by `angle` about `centre`. The arc length is tabulated
// on a fixed parameter grid, so for n = n0 2^k the points of level k are among those of k + 1.
std::vector<Vec2> ellipse_points(Vec2 centre, double a, double b, double angle, Index n) {
  constexpr int kTable = 1 << 16;
  std::vector<double> arc(kTable + 1, 0.0);
  const auto speed = [&](double t) { return std::hypot(a * std::sin(t), b * std::cos(t)); };
  const double dt = kTwoPi / kTable;
  for (int i = 0; i < kTable; ++i) {
    // Simpson's rule on each interval: the table is exact far below the wall spacing.
    const double t = i * dt;
    arc[static_cast<std::size_t>(i) + 1] =
        arc[static_cast<std::size_t>(i)] +
        dt / 6.0 * (speed(t) + 4.0 * speed(t + 0.5 * dt) + speed(t + dt));
  }
  const double perimeter = arc.back();
  const double ca = std::cos(angle), sa = std::sin(angle);
  std::vector<Vec2> pts;
  pts.reserve(static_cast<std::size_t>(n));
  std::size_t j = 0;
  for (Index i = 0; i < n; ++i) {
    const double s = perimeter * i / n;
    while (arc[j + 1] < s) ++j;
    const double t = (static_cast<double>(j) + (s - arc[j]) / (arc[j + 1] - arc[j])) * dt;
    const Vec2 q{a * std::cos(t), b * std::sin(t)};
    pts.push_back(centre + Vec2{ca * q.x - sa * q.y, sa * q.x + ca * q.y});
  }
  return pts;
}

// The hybrid family (see the header): the case is built here, its two loops written as files
// because the pipeline reads a case's geometry from files.
//
// Every spacing is a fixed multiple of h_k, and the refined band has a fixed physical width, so
// the tree of level k + 1 is that of level k with every leaf split once. (With only the wall's
// spacing and the tree's 2:1 gradation the transition from wall to far field would keep its
// width in cells, shrink physically, and the meshes would not be a refinement sequence.)
Mesh hybrid_mesh(int level, const FamilyOptions& o) {
  const double w = o.domain.hi.x - o.domain.lo.x, ht = o.domain.hi.y - o.domain.lo.y;
  const double side = std::min(w, ht);
  const double scale = std::exp2(-level);
  // Outer segments and largest voxel: h_k = side / (2 base 2^k). The factor 2 puts level 0 at
  // about 900 cells (base 8), where the ellipse has 35 wall segments: coarser meshes resolve
  // the ellipse too poorly for the tree's 2:1 gradation to leave any of the far field at h_0.
  const double spacing0 = side / (2.0 * o.base);
  const double spacing = spacing0 * scale;  // h_k
  const double a = 0.2 * side, b = 0.1 * side, tilt = 20.0 * M_PI / 180.0;
  const Vec2 centre = 0.5 * (o.domain.lo + o.domain.hi);
  // Perimeter (Ramanujan): only to choose the wall segment count of level 0, about 0.45 h_0
  // long, so that the fronts' edges (longer by the layers' offset times the curvature) come
  // near the band's voxels of h_k / 2.
  const double perimeter = M_PI * (3.0 * (a + b) - std::sqrt((3.0 * a + b) * (a + 3.0 * b)));
  const Index wall0 =
      std::max<Index>(16, static_cast<Index>(std::ceil(perimeter / (0.45 * spacing0))));
  const Index wall = wall0 << level;
  const double wall_spacing = perimeter / wall;
  const std::vector<Vec2> ellipse = ellipse_points(centre, a, b, tilt, wall);

  // Outer loop: the rectangle, with segments per side doubling from level to level.
  const Index nx = std::max<Index>(1, static_cast<Index>(std::lround(w / spacing0))) << level;
  const Index ny = std::max<Index>(1, static_cast<Index>(std::lround(ht / spacing0))) << level;
  std::vector<Vec2> outer;
  for (Index i = 0; i < nx; ++i) outer.push_back({o.domain.lo.x + w * i / nx, o.domain.lo.y});
  for (Index j = 0; j < ny; ++j) outer.push_back({o.domain.hi.x, o.domain.lo.y + ht * j / ny});
  for (Index i = nx; i > 0; --i) outer.push_back({o.domain.lo.x + w * i / nx, o.domain.hi.y});
  for (Index j = ny; j > 0; --j) outer.push_back({o.domain.lo.x, o.domain.lo.y + ht * j / ny});

  Case c;
  c.name = fmt::format("mms_hybrid_level{}", level);
  c.file = "mms hybrid family";  // names the case in messages; its loops are held in memory
  CaseBody body;
  body.file = "mms hybrid family: ellipse";
  body.name = "ellipse";
  body.boundary = o.wall_marker;
  body.first_height = 0.25 * wall_spacing;
  // (1 + r_k)^(2^k) = 1.5: the stack of level k + 1 puts two layers where level k has one.
  body.growth = std::pow(1.5, scale) - 1.0;
  body.loop = held_loop(ellipse);
  c.bodies.push_back(body);
  c.outer.kind = OuterBoundary::Kind::file;
  c.outer.file = "mms hybrid family: outer rectangle";
  c.outer.boundary = o.marker;
  c.outer.loop = held_loop(outer);
  // Root voxel of side 2 * side: its leaves of h_k are aligned with the rectangle, and the band
  // between the rectangle and the root (half a side) keeps outer_sources' spacing (a quarter of
  // the band) at or above h_0 for base >= 2, so it never overrides the level's spacing.
  c.mesh.root_margin = 0.5;
  c.mesh.tree.max_spacing = 1.01 * spacing;  // slightly above h_k: round-off never adds a level
  c.mesh.output = OutputForm::polygon;

  PipelineOptions po;
  // The band of voxels of h_k / 2 around the ellipse, 0.08 side wide beyond it: its transitions
  // to the far field's h_k give polygons with hanging nodes at every level. 0.51 rather than 0.5:
  // round-off never adds a level.
  const double band = 0.08 * side;
  const Metric fine = isotropic_metric(0.51 * spacing);
  for (std::size_t i = 0; i < ellipse.size(); i += std::max<std::size_t>(1, ellipse.size() / 64)) {
    const Vec2 p = ellipse[i], q = ellipse[(i + ellipse.size() / 64) % ellipse.size()];
    po.extra_sources.push_back({fine, box_of(p, q).grown(band, band)});
  }
  ViscousOptions layers;
  // Level k has about 2^k times the layers of level 0 (3 at the aspect-ratio limit): the default
  // cap of 60 would stop the stacks' refinement from level 5 on.
  layers.max_layers = 1000;
  po.viscous = layers;
  const PipelineResult r = run_pipeline(c, Stage::full, po);
  if (!r.validity || !r.validity->ok()) {
    throw std::runtime_error(fmt::format(
        "mesh family 'hybrid' level {}: the mesher's mesh fails check_mesh: {}", level,
        r.validity ? r.validity->summary() : std::string("not checked")));
  }
  return r.mesh;
}

}  // namespace

std::string_view mesh_family_name(MeshFamily f) {
  return kFamilyNames[static_cast<std::size_t>(f)];
}

std::span<const MeshFamily> all_mesh_families() {
  static constexpr MeshFamily kAll[] = {
      MeshFamily::quads,    MeshFamily::perturbed_quads,       MeshFamily::triangles,
      MeshFamily::jittered_triangles, MeshFamily::polygons, MeshFamily::triangulated_polygons,
      MeshFamily::hybrid};
  return kAll;
}

std::optional<MeshFamily> mesh_family_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kFamilyNames.size(); ++i) {
    if (kFamilyNames[i] == name) return static_cast<MeshFamily>(i);
  }
  return std::nullopt;
}

Mesh perturbed_grid(int nx, int ny, const Rectangle& domain, double perturbation,
                    std::uint64_t seed, bool slide_boundary, std::string_view marker) {
  RectangleGrid grid;
  grid.lo = domain.lo;
  grid.hi = domain.hi;
  grid.nx = nx;
  grid.ny = ny;
  grid.markers.fill(std::string(marker));
  Mesh m = rectangle_quads(grid);
  const double dx = (domain.hi.x - domain.lo.x) / nx;
  const double dy = (domain.hi.y - domain.lo.y) / ny;
  const double radius = perturbation * std::min(dx, dy);
  if (radius == 0.0) return m;
  std::mt19937_64 gen(seed);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const bool edge_x = i == 0 || i == nx;
      const bool edge_y = j == 0 || j == ny;
      if (edge_x && edge_y) continue;  // corners stay
      // Uniform in the disc: the square root of a uniform area fraction.
      const double r = radius * std::sqrt(unit_random(gen));
      const double t = kTwoPi * unit_random(gen);
      const Vec2 move{r * std::cos(t), r * std::sin(t)};
      Vec2& p = m.points[static_cast<std::size_t>(j * (nx + 1) + i)];
      if (!edge_x && !edge_y) {
        p += move;
      } else if (slide_boundary) {
        if (edge_x)
          p.y += move.y;
        else
          p.x += move.x;
      }
    }
  }
  return m;
}

Mesh family_mesh(MeshFamily family, int level, const FamilyOptions& options) {
  check_options(level, options);
  const int n = options.base << level;
  const std::uint64_t seed =
      options.seed ^ (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(level + 1));
  switch (family) {
    case MeshFamily::quads:
      return perturbed_grid(n, n, options.domain, 0.0, seed, false, options.marker);
    case MeshFamily::perturbed_quads:
      return perturbed_grid(n, n, options.domain, options.perturbation, seed, false,
                            options.marker);
    case MeshFamily::triangles: {
      RectangleGrid grid;
      grid.lo = options.domain.lo;
      grid.hi = options.domain.hi;
      grid.nx = grid.ny = n;
      grid.markers.fill(options.marker);
      return rectangle_triangles(grid, Diagonal::rising);
    }
    case MeshFamily::jittered_triangles: {
      // The Delaunay triangulation of the jittered points; the rectangle is their convex hull
      // (boundary points only slide along their side), so every hull edge is a boundary edge.
      const Mesh points =
          perturbed_grid(n, n, options.domain, options.perturbation, seed, true, options.marker);
      Mesh m = delaunay_of_points(points.points);
      for (Region& r : m.cell_region) r = Region::background;
      mark_open_edges(m, options.marker);
      return m;
    }
    case MeshFamily::polygons:
      return split_tree_polygons(level, options);
    case MeshFamily::triangulated_polygons: {
      MeshData data;
      data.mesh = split_tree_polygons(level, options);
      return triangulate_cells(data).mesh;
    }
    case MeshFamily::hybrid:
      return hybrid_mesh(level, options);
  }
  throw InputError("mesh family", "unknown family");
}

}  // namespace hymesh
