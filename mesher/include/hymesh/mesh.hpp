#pragma once
// The mesh data model every stage passes through: flat arrays, no heap object per cell.
//
//   points        x, y of each node
//   cell_offsets  CSR offsets, size num_cells + 1; cell c has nodes
//   cell_nodes      cell_nodes[cell_offsets[c] .. cell_offsets[c + 1]), counter-clockwise
//   cell_region   which stage made the cell (viscous layers, stitching, background voxels)
//   boundary      directed edges a -> b with the domain on their left, each with a marker id
//   markers       marker names (wall, farfield, inflow, outflow, symmetry, or a case's own)
//
// Cells may be any simple polygon: triangles, quads, and voxels whose neighbours' mid-edge
// nodes hang on their sides (a quad with a hanging node is a pentagon here).
#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "hymesh/index.hpp"
#include "hymesh/vec2.hpp"

namespace hymesh {

inline constexpr Index kNoCell = -1;
inline constexpr int kNoMarker = -1;

enum class Region : std::uint8_t { background = 0, viscous = 1, stitch = 2 };
inline constexpr int kNumRegions = 3;
std::string_view region_name(Region r);
std::optional<Region> region_from_name(std::string_view name);

struct BoundaryEdge {
  Index a = 0;  // from node
  Index b = 0;  // to node; the domain lies to the left of a -> b
  int marker = kNoMarker;
};

struct Mesh {
  std::vector<Vec2> points;
  std::vector<Index> cell_offsets{0};
  std::vector<Index> cell_nodes;
  std::vector<Region> cell_region;
  std::vector<BoundaryEdge> boundary;
  std::vector<std::string> markers;

  Index num_points() const { return static_cast<Index>(points.size()); }
  Index num_cells() const { return static_cast<Index>(cell_offsets.size()) - 1; }
  Index cell_size(Index c) const { return cell_offsets[c + 1] - cell_offsets[c]; }
  std::span<const Index> cell(Index c) const {
    return {cell_nodes.data() + cell_offsets[c], static_cast<std::size_t>(cell_size(c))};
  }

  Index add_point(Vec2 p);
  Index add_cell(std::span<const Index> nodes, Region region = Region::background);
  Index add_cell(std::initializer_list<Index> nodes, Region region = Region::background) {
    return add_cell(std::span<const Index>(nodes.begin(), nodes.size()), region);
  }
  // Marker id of `name`, added if new.
  int marker_id(std::string_view name);
  // Marker id of `name`, or kNoMarker.
  int find_marker(std::string_view name) const;
  void add_boundary_edge(Index a, Index b, int marker) { boundary.push_back({a, b, marker}); }
};

// Signed area of cell c (shoelace); positive for counter-clockwise cells.
double cell_area(const Mesh& mesh, Index c);
// Area-weighted centroid of cell c.
Vec2 cell_centroid(const Mesh& mesh, Index c);

// Face connectivity derived for the solver. Face f joins nodes[f][0] -> nodes[f][1], oriented
// counter-clockwise around `left[f]` (so the outward normal of `left` is to the right of the
// direction of travel). Interior faces have right[f] >= 0 and marker[f] == kNoMarker; boundary
// faces have right[f] == kNoCell and the marker of the matching boundary edge.
// Interior faces come first: faces [0, num_interior) are interior.
struct Faces {
  std::vector<std::array<Index, 2>> nodes;
  std::vector<Index> left;
  std::vector<Index> right;
  std::vector<int> marker;
  Index num_interior = 0;
  Index num_faces() const { return static_cast<Index>(nodes.size()); }
};

// Builds faces from the cells. Throws InputError naming the cell and nodes when an edge is used by
// more than two cells, twice in the same direction, or lies on the boundary without a marked
// boundary edge.
Faces build_faces(const Mesh& mesh);

// Adds a boundary edge with marker `name` for every cell edge that no other cell shares and no
// boundary edge marks yet (for meshes built in code). Returns the number of edges added.
Index mark_open_edges(Mesh& mesh, std::string_view name);

// A named field of `components` values per cell, stored cell-major: values[c * components + k].
struct CellField {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

// What a native file holds: a mesh, cell fields and string metadata (written as attributes).
struct MeshData {
  Mesh mesh;
  std::vector<CellField> fields;
  std::vector<std::pair<std::string, std::string>> metadata;

  const CellField* find_field(std::string_view name) const;
};

}  // namespace hymesh
