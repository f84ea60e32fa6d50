#pragma once
// One rank's part of a finite-volume mesh: the cells it owns and the halo of cells around them
// that its residual needs, as a mesh of its own on which the serial residual, gradients, limiter
// and Jacobian run unchanged.
//
// Why two rings of halo cells, each ring the cells sharing a node with the ring inside it: an
// owned cell's flux reads the reconstructed states of its face neighbours (ring 1), and their
// reconstruction reads their own gradient and limiter, whose stencils are the cells sharing a
// node with them (ring 2). With the states of both rings exchanged, every value an owned cell's
// residual reads is computed locally as on the whole mesh, so the residual of owned cells is the
// serial one, up to the order of the sums (round-off). The residuals of halo cells are not used.
//
// Local numbering: owned cells first, in increasing global order, then ring 1, then ring 2, each
// in increasing global order. Faces keep the whole mesh's orientation where both their cells are
// local; a face between a local cell and a cell outside the halo becomes a boundary face of the
// local cell, under a marker of its own (`cut_marker`), oriented out of it. Its condition
// extrapolates (it only feeds the outer ring's residuals, which are thrown away).
#include <span>
#include <string_view>
#include <vector>

#include "hymesh/fv_geometry.hpp"
#include "hymesh/residual.hpp"

namespace hymesh {

inline constexpr std::string_view kCutMarkerName = "(partition cut)";

struct Subdomain {
  int rank = 0;
  FvGeometry geometry;               // local cells: owned [0, num_owned), then the halo
  Index num_owned = 0;
  std::vector<Index> global_cell;    // local cell -> the whole mesh's cell
  std::vector<Index> global_face;    // local face -> the whole mesh's face
  std::vector<int> owner;            // local cell -> its rank (part)
  int cut_marker = -1;               // marker id of the faces cut at the halo's rim
  Index num_halo() const { return geometry.num_cells() - num_owned; }
};

// The subdomain of `rank` for the partition `part` (one part per cell of `global`).
// Throws std::invalid_argument when part has the wrong size or `rank` owns no cell.
Subdomain build_subdomain(const FvGeometry& global, std::span<const int> part, int rank, int rings = 2);

// The problem on the subdomain: the same discretisation, far field and reference, boundary
// conditions per marker plus the cut marker's, dirichlet face states and cell sources renumbered.
// The result points at s.geometry, which must outlive it.
EulerProblem localize_problem(const EulerProblem& global, const Subdomain& s);

}  // namespace hymesh
