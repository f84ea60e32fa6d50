#pragma once
// Internal interface between carve.cpp and stitch.cpp (carve_and_stitch): carving in steps over
// one edge adjacency of the background. Widening rounds change a few decisions near the fronts;
// with the steps apart they re-chain only the voxel fronts (in background node ids) and compact
// the kept cells once, for the decisions that win, instead of rebuilding the adjacency and
// copying every kept cell each round.
#include <cstdint>
#include <span>
#include <vector>

#include "hymesh/carve.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/adjacency.hpp"

namespace hymesh::detail {

// Which cells share each edge. Built once, linearly: the cells around each node (CSR), each with
// the node's predecessor and successor in that cell, and from them, per entry of the mesh's
// cell_nodes, the cell across the edge from that node to the next. The flood fill, the pruning
// and every widening round's fronts then read a neighbour with one array access instead of
// searching the cells at a node (which, per edge of 10^5 cells, was most of the carve's time).
class EdgeCells {
public:
  // Throws InputError for a cell node out of range, or an edge shared by more than two cells.
  explicit EdgeCells(const Mesh& mesh);
  // The cell across edge i of cell c (from its node i to node i + 1), or kNoCell on the outer
  // boundary.
  Index across(Index c, Index i) const { return across_[mesh_.cell_offsets[c] + i]; }
  // The cells across the edges of cell c, in the order of its nodes.
  std::span<const Index> across(Index c) const {
    return {across_.data() + mesh_.cell_offsets[c], static_cast<std::size_t>(mesh_.cell_size(c))};
  }
  // The other cell on edge a-b of cell c, or kNoCell on the outer boundary (or when a-b is no
  // edge of c).
  Index neighbour(Index c, Index a, Index b) const;
  // The cell with the directed edge a -> b, or kNoCell.
  Index owner(Index a, Index b) const;
  // The cells having node v.
  std::span<const Index> cells_at(Index v) const { return around_.at(v); }

private:
  const Mesh& mesh_;
  NodeCells around_;  // the cells having each node
  std::vector<Index> across_;  // per cell_nodes entry, see across()
};

// The voxel front of a set of decisions, in the background's node ids: closed loops with the gap
// on their left, and the loop edges on the background's outer boundary with its markers (see
// CarveResult::fronts and front_boundary).
struct VoxelFronts {
  std::vector<std::vector<Index>> loops;
  std::vector<BoundaryEdge> boundary;
};

class CarveSteps {
public:
  explicit CarveSteps(const Mesh& background) : background_(background), edges_(background) {}
  // Stages 1 and 2 of carve_background (cut and flood fill): the decision per cell; the number
  // of blocks the flood fill found goes to *num_blocks.
  std::vector<CarveState> decide(std::span<const std::vector<Vec2>> barriers,
                                 const CarveOptions& options, Index* num_blocks) const;
  // Stage 3 of carve_background (pruning, CarveOptions::min_neighbours and min_island): kept
  // cells become CarveState::pruned. Returns how many.
  Index prune(std::vector<CarveState>& state, const CarveOptions& options) const {
    return prune(state, options, {}, {});
  }
  // The same after the cells `removed` left the kept state (e.g. released into the gap): only
  // their kept neighbours can have become short of neighbours or cut off in a small island, so
  // only those are looked at, not every cell.
  Index prune_around(std::vector<CarveState>& state, const CarveOptions& options,
                     std::span<const Index> removed) const;
  VoxelFronts fronts(std::span<const CarveState> state) const;
  // The CarveResult of the decisions and their fronts (num_blocks 0).
  CarveResult compact(std::vector<CarveState> state, const VoxelFronts& fronts) const;
  const EdgeCells& edges() const { return edges_; }

private:
  // With the flood fill's by-products (decide): each kept cell's count of kept neighbours and
  // its block, which spare the pruning a pass of neighbour queries over every cell. Empty: found
  // here.
  Index prune(std::vector<CarveState>& state, const CarveOptions& options,
              std::vector<std::uint16_t> counts, std::span<const Index> block) const;
  const Mesh& background_;
  EdgeCells edges_;
};

}  // namespace hymesh::detail
