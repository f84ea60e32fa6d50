#pragma once
// Agglomeration of the cell graph into a hierarchy of coarse levels: the grids of the linear
// multigrid preconditioner (petsc_krylov.hpp, preconditioner "mg").
//
// The coupling of two face neighbours is the face's length over the distance between their
// centroids: in a stretched cell of a viscous layer the long faces, across the layer, couple
// strongly and the short ones weakly. An agglomerate grows from a seed by taking, one at a time,
// the free neighbour most strongly coupled to what it holds already, while that coupling is at
// least `strong_fraction` of the strongest the seed has; so it grows into a compact group of
// about `target_size` cells where the mesh is isotropic and into a line across the layer where
// it is stretched (directional agglomeration: Mavriplis and Pirzadeh 1999). Seeds are taken in
// order of the cells that touch the most agglomerated cells first (an advancing front from
// cell 0), so the groups tile the mesh without stranding single cells; a cell left alone is
// added to its most strongly coupled neighbouring agglomerate.
//
// Each level's graph is the previous one with the cells of an agglomerate merged (coarsen). The coarse operators are Galerkin's with piecewise
// constant interpolation: the block (I, J) of a coarse matrix is the sum of the fine blocks
// (i, j) with i in I and j in J (galerkin_sum).
#include <span>
#include <string>
#include <vector>

#include "hymesh/block_sparse.hpp"
#include "hymesh/fv_geometry.hpp"

namespace hymesh {

// The cells of a level (fine cells or agglomerates) and their neighbours in CSR form, without
// the diagonal: each node's area and centroid, each edge's shared boundary length and its
// coupling, the length over the distance between the two centroids.
struct CouplingGraph {
  std::vector<double> area;
  std::vector<Vec2> centroid;
  std::vector<Index> row_offsets;  // size nodes + 1
  std::vector<Index> cols;
  std::vector<double> shared_length;
  std::vector<double> coupling;
  Index nodes() const { return static_cast<Index>(area.size()); }
};

// The face neighbours of the mesh's cells.
CouplingGraph cell_coupling_graph(const FvGeometry& g);

struct AgglomerationOptions {
  int target_size = 4;           // cells per agglomerate in an isotropic region
  double strong_fraction = 0.25;  // of the seed's strongest coupling, for a cell to join
  Index coarsest_nodes = 400;    // stop coarsening below this many
  int max_levels = 12;           // coarse levels at most
};

// Throws InputError naming the option when an option is out of range.
void validate(const AgglomerationOptions& o);

// coarse_of[i]: the agglomerate (node of the next level) fine node i belongs to.
struct AgglomerationLevel {
  std::vector<Index> coarse_of;
  Index coarse_nodes = 0;
};

// One level of agglomeration of `fine`: every node in exactly one agglomerate.
AgglomerationLevel agglomerate(const CouplingGraph& fine, const AgglomerationOptions& o);
// The graph of the agglomerates: areas and shared lengths summed, centroids area-weighted, the
// couplings recomputed from them (so a line of four stretched cells couples to the next line
// as a cell four times as thick would).
CouplingGraph coarsen(const CouplingGraph& fine, const AgglomerationLevel& level);

// The levels from the finest down, until a level has at most coarsest_nodes nodes, max_levels
// were made, or a level stops shrinking (by less than a factor 1.5).
std::vector<AgglomerationLevel> agglomeration_hierarchy(const CouplingGraph& finest, const AgglomerationOptions& o);

// What the multigrid preconditioner needs besides the matrix: the agglomerations from the
// finest level down and the weights of the finest matrix's rows in the restriction. A coarse
// equation is the sum of its cells' conservation laws: where the finest rows have been divided
// by the cell areas (the solver's scaled systems, newton_krylov.cpp), the weights are those
// areas, and restriction R = P^T W undoes the division; empty weights are ones. Galerkin's
// coarse matrix is then R A P, its rows again sums of conservation laws.
struct MultigridLevels {
  std::vector<AgglomerationLevel> levels;
  std::vector<double> row_weights;
};

// The hierarchy of the mesh's cells (cell_coupling_graph) with the given row weights, for a
// Krylov solver whose preconditioner is "mg" (petsc_krylov.hpp); nothing for any other
// preconditioner.
MultigridLevels preconditioner_levels(const FvGeometry& g, const std::string& preconditioner,
                                      std::vector<double> row_weights = {}, const AgglomerationOptions& o = {});

// The block pattern of the coarse matrix: agglomerates I, J coupled where some fine block
// (i, j) is, every row with its diagonal; blocks zeroed.
BlockCsr coarse_pattern(const BlockCsr& fine, const AgglomerationLevel& level);
// coarse = P^T W fine P for piecewise constant P and the diagonal of row weights W (empty:
// ones); coarse's pattern from coarse_pattern.
void galerkin_sum(const BlockCsr& fine, const AgglomerationLevel& level, BlockCsr& coarse,
                  std::span<const double> row_weights = {});

}  // namespace hymesh
