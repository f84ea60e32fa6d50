#include "hymesh/mesh_families.hpp"

#include <fmt/core.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "hymesh/background_mesh.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/mesh_generators.hpp"
#include "hymesh/stitch.hpp"

namespace hymesh {

namespace {

constexpr std::array<std::string_view, 6> kFamilyNames{"quads",     "perturbed_quads",
                                                       "triangles", "jittered_triangles",
                                                       "polygons",  "triangulated_polygons"};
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

}  // namespace

std::string_view mesh_family_name(MeshFamily f) {
  return kFamilyNames[static_cast<std::size_t>(f)];
}

std::span<const MeshFamily> all_mesh_families() {
  static constexpr MeshFamily kAll[] = {MeshFamily::quads,     MeshFamily::perturbed_quads,
                                        MeshFamily::triangles, MeshFamily::jittered_triangles,
                                        MeshFamily::polygons,  MeshFamily::triangulated_polygons};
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
  }
  throw InputError("mesh family", "unknown family");
}

}  // namespace hymesh
