#include "hymesh/mesh_families.hpp"

#include <array>
#include <cmath>
#include <fmt/core.h>
#include <random>

#include "hymesh/error.hpp"
#include "hymesh/stitch.hpp"

namespace hymesh {

namespace {

constexpr std::array<std::string_view, 4> kFamilyNames{"quads", "perturbed_quads", "triangles",
                                                       "jittered_triangles"};
constexpr double kTwoPi = 6.283185307179586476925;

// Uniform in [0, 1) from the top 53 bits: the standard fixes mt19937_64's sequence but not
// uniform_real_distribution's, so this keeps meshes identical everywhere.
double unit_random(std::mt19937_64& gen) {
  return static_cast<double>(gen() >> 11) * 0x1.0p-53;
}

void check_options(int level, const FamilyOptions& o) {
  const auto where = "mesh family";
  if (level < 0) throw InputError(where, fmt::format("refinement level must be >= 0, got {}", level));
  if (o.base < 1) throw InputError(where, fmt::format("base cells per side must be >= 1, got {}", o.base));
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

// Splits every quad of a grid mesh into two triangles along its (x+, y+) diagonal (nodes 0 -> 2).
Mesh split_quads(const Mesh& quads) {
  Mesh m;
  m.points = quads.points;
  m.boundary = quads.boundary;
  m.markers = quads.markers;
  for (Index c = 0; c < quads.num_cells(); ++c) {
    const auto q = quads.cell(c);
    m.add_cell({q[0], q[1], q[2]});
    m.add_cell({q[0], q[2], q[3]});
  }
  return m;
}

}  // namespace

std::string_view mesh_family_name(MeshFamily f) { return kFamilyNames[static_cast<std::size_t>(f)]; }

std::span<const MeshFamily> all_mesh_families() {
  static constexpr MeshFamily kAll[] = {MeshFamily::quads, MeshFamily::perturbed_quads,
                                        MeshFamily::triangles, MeshFamily::jittered_triangles};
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
  Mesh m;
  const double dx = (domain.hi.x - domain.lo.x) / nx;
  const double dy = (domain.hi.y - domain.lo.y) / ny;
  const double radius = perturbation * std::min(dx, dy);
  std::mt19937_64 gen(seed);
  m.points.reserve(static_cast<std::size_t>(nx + 1) * static_cast<std::size_t>(ny + 1));
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      // The last row and column are placed exactly on the far sides.
      Vec2 p{i == nx ? domain.hi.x : domain.lo.x + i * dx, j == ny ? domain.hi.y : domain.lo.y + j * dy};
      const bool edge_x = i == 0 || i == nx;
      const bool edge_y = j == 0 || j == ny;
      if (radius > 0.0 && !(edge_x && edge_y)) {
        // Uniform in the disc: sqrt of a uniform radius fraction.
        const double r = radius * std::sqrt(unit_random(gen));
        const double t = kTwoPi * unit_random(gen);
        const Vec2 move{r * std::cos(t), r * std::sin(t)};
        if (!edge_x && !edge_y) {
          p += move;
        } else if (slide_boundary) {
          if (edge_x) p.y += move.y;
          else p.x += move.x;
        }
      }
      m.add_point(p);
    }
  }
  m.cell_offsets.reserve(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) + 1);
  m.cell_nodes.reserve(4 * static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Index a = j * (nx + 1) + i;
      m.add_cell({a, a + 1, a + nx + 2, a + nx + 1});
    }
  }
  mark_open_edges(m, marker);
  return m;
}

Mesh family_mesh(MeshFamily family, int level, const FamilyOptions& options) {
  check_options(level, options);
  const int n = options.base << level;
  const std::uint64_t seed = options.seed ^ (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(level + 1));
  switch (family) {
    case MeshFamily::quads:
      return perturbed_grid(n, n, options.domain, 0.0, seed, false, options.marker);
    case MeshFamily::perturbed_quads:
      return perturbed_grid(n, n, options.domain, options.perturbation, seed, false, options.marker);
    case MeshFamily::triangles:
      return split_quads(perturbed_grid(n, n, options.domain, 0.0, seed, false, options.marker));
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
  }
  throw InputError("mesh family", "unknown family");
}

}  // namespace hymesh
