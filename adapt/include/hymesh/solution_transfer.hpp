#pragma once
// Moving a cell-centred solution from one mesh to another (the adaptation loop's initial state
// on each new mesh): each target cell takes the value of the source cell that contains its
// centroid, with the source's linear reconstruction from a least-squares gradient so that smooth
// fields transfer to second order. The gradients are limited (Barth-Jespersen, per component) so
// that the reconstruction inside a source cell never leaves the range of the cell and its vertex
// ring: across a shock the transfer is monotone instead of overshooting.
//
// Point location (CellLocator): a kd-tree of the source cells' centroids gives the cell nearest
// to the query point, and a walk across cell faces from there, each step leaving the cell
// through an edge that has the point strictly on its outer side (orient2d, exact), ends in the
// containing cell (exact point-in-polygon test: winding number with orient2d, a point on an
// edge counting as inside). Not a uniform bucket grid: over the graded meshes of the loop
// (cells from 1e-4 to 10 chords in a 200-chord domain) one bucket near the airfoil holds
// thousands of cells (a 60k-cell transfer took 28 s that way). The walk starts a few cells from
// its goal whatever the grading, so a query costs O(log n). The kd-tree is our own rather than
// a nearest query of the spatial index (Boost.Geometry's R-tree, box_tree.hpp): with that query
// the locator took 1.4-1.6x longer (tests/bench/baselines/solution_transfer.json).
// Target centroids outside every source cell (the new mesh resolves a curved wall more finely
// than the old one) take the nearest source cell's value without extrapolation.
#include <span>
#include <vector>

#include "hymesh/box.hpp"
#include "hymesh/mesh.hpp"

namespace hymesh {

class CellLocator {
public:
  explicit CellLocator(const Mesh& mesh);
  // The cell containing p, or kNoCell.
  Index locate(Vec2 p) const;
  // The cell whose centroid is nearest to p (always a cell when the mesh has any).
  Index nearest(Vec2 p) const;

private:
  const Mesh& mesh_;
  std::vector<Vec2> centroid_;
  // The kd-tree: a permutation of the cells, the median of each range [lo, hi) at (lo + hi) / 2
  // splitting it on axis split_axis_[(lo + hi) / 2] (0: x, 1: y).
  std::vector<Index> order_;
  std::vector<char> split_axis_;
  // Cell across each cell edge (CSR parallel to mesh.cell_nodes: edge k of cell c runs from its
  // node k to node k + 1), kNoCell on the boundary.
  std::vector<Index> across_;
  Box bounds_;
  void build_kd(Index lo, Index hi);
  void nearest_in(Index lo, Index hi, Vec2 p, Index& best, double& best_d2) const;
  Index walk(Index start, Vec2 p) const;
};

// True when p is inside or on the boundary of cell c (exact).
bool cell_contains(const Mesh& mesh, Index c, Vec2 p);

struct TransferStats {
  Index located = 0;  // target centroids found inside a source cell
  Index nearest = 0;  // taken from the nearest source cell instead
};

// values: `components` numbers per source cell (cell-major). Returns the same per target cell.
std::vector<double> transfer_cell_field(const Mesh& source, std::span<const double> values,
                                        int components, const Mesh& target,
                                        TransferStats* stats = nullptr);

}  // namespace hymesh
