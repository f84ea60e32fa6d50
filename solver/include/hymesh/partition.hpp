#pragma once
// A partition of the cells of a mesh into parts of about equal work, for the solver's ranks.
//
// The graph is the cell graph (cells joined by their interior faces); METIS's multilevel k-way
// method (Karypis and Kumar 1998) minimises the number of cut faces, the cells weighted by
// their face count, since the residual's work per cell grows with its faces (a 20-sided polygon
// of the split-tree costs about seven triangles).
#include <span>
#include <vector>

#include "hymesh/fv_geometry.hpp"

namespace hymesh {

struct CellPartition {
  int parts = 1;
  std::vector<int> part;   // per cell, in [0, parts)
  Index edge_cut = 0;      // interior faces whose two cells lie in different parts
  double imbalance = 1.0;  // the heaviest part's weight over the mean weight
  std::vector<Index> cells_per_part;
};

// Throws InputError when parts < 1, when parts exceeds the cell count, and when METIS leaves a
// part without cells (it can on tiny meshes): the message names the part.
CellPartition partition_cells(const FvGeometry& g, int parts);

// Edge cut, imbalance and cells per part of a given assignment (also what partition_cells
// reports); throws std::invalid_argument for a part number outside [0, parts).
CellPartition describe_partition(const FvGeometry& g, std::vector<int> part, int parts);

// The halo cells of every part (subdomain.hpp: the cells of other parts within `rings` node rings
// of the part's own), counted in one pass over the cells next to a cut rather than a subdomain
// per part, so that the partitions of a large mesh into hundreds of parts can be measured.
std::vector<Index> halo_cells_per_part(const FvGeometry& g, const CellPartition& p, int rings = 2);

}  // namespace hymesh
