#pragma once
// Families of meshes of a rectangle for grid-convergence studies (manufactured solutions). Each
// family is indexed by a refinement level: level k has base * 2^k cells along each side (or the
// equivalent for unstructured families), so successive levels halve the mesh size h.
//
//   quads              uniform quads
//   perturbed_quads    quads whose interior nodes are moved at random, uniformly in a disc of
//                      radius `perturbation` h (seeded: the same seed gives the same mesh)
//   triangles          every uniform quad split by its (x+, y+) diagonal
//   jittered_triangles the Delaunay triangulation (delaunay_of_points, stitch.hpp) of the grid's
//                      points jittered in a disc of radius `perturbation` h (boundary points
//                      slide along their side), so the triangles are irregular in size, shape,
//                      orientation and node valence
//   polygons           the polygon form of a split-tree background (split_tree.hpp,
//                      background_mesh.hpp): a quad-tree with leaves of side h0 = side /
//                      (base 2^level), refined to h0 / 2 in a band of fixed width around an
//                      interior circle (centre of the square, radius 0.3 side), so the mesh mixes
//                      two leaf sizes and has pentagons and hexagons where small leaves' nodes hang
//                      on the sides of large ones. Needs a square domain and a power-of-two base.
//   triangulated_polygons  the same polygon mesh with every cell of more than three nodes split
//                      into triangles by triangulate_cells (io.hpp): same nodes, more cells
//
// A node moved by less than h / (2 sqrt 2) keeps every perturbed quad strictly convex (a corner is
// at h / sqrt 2 from the diagonal of its neighbours, and it and that diagonal each move less than
// half of that), hence the bound perturbation < 0.35.
//
// Randomness: a 64-bit Mersenne twister (fully specified by the C++ standard) with our own
// uniform mapping, so meshes are identical across compilers and platforms.
//
// Every mesh is counter-clockwise, conforming, with every boundary edge marked `marker`; the
// families pass check_mesh (validity.hpp).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "hymesh/mesh.hpp"

namespace hymesh {

enum class MeshFamily {
  quads,
  perturbed_quads,
  triangles,
  jittered_triangles,
  polygons,
  triangulated_polygons
};
std::string_view mesh_family_name(MeshFamily f);
std::optional<MeshFamily> mesh_family_from_name(std::string_view name);
// Every family, in declaration order.
std::span<const MeshFamily> all_mesh_families();

struct Rectangle {
  Vec2 lo{0.0, 0.0};
  Vec2 hi{1.0, 1.0};
};

struct FamilyOptions {
  Rectangle domain;
  int base = 8;                   // cells along each side at level 0
  double perturbation = 0.25;     // random node moves, as a fraction of the spacing, in [0, 0.35)
  std::uint64_t seed = 20040101;  // per level the seed is mixed with the level number
  std::string marker = "mms";     // marker name of every boundary edge
};

// The mesh of `family` at refinement `level` (>= 0). InputError for a negative level, a base
// below 1, a perturbation outside [0, 0.35), a degenerate rectangle, more than 2^28 cells, or (for
// the polygon families) a rectangle that is not a square or a base that is not a power of two.
Mesh family_mesh(MeshFamily family, int level, const FamilyOptions& options = {});

// A structured grid of nx x ny quads on the rectangle with interior nodes moved at random in a
// disc of radius perturbation * min(dx, dy) (0: uniform); with `slide_boundary` the boundary
// nodes other than the corners move along their side too. The building block of the quad and
// triangle families, exposed for tests and other studies.
Mesh perturbed_grid(int nx, int ny, const Rectangle& domain, double perturbation,
                    std::uint64_t seed, bool slide_boundary, std::string_view marker);

}  // namespace hymesh
