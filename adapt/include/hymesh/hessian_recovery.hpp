#pragma once
// Recovery of the Hessian of a cell-averaged field (density, in the adaptation loop), the first
// step of a Collao-style spacing field.
//
// Method: for each cell i a least-squares quadratic fit over a neighbourhood of cells. The unknowns
// are the value, gradient and Hessian of the quadratic q at the centroid x_i; because the data are
// CELL AVERAGES, each neighbour j contributes the equation
//     avg_j(q) = q(x_i) + g . d_j + 1/2 H : (d_j d_j^T + S_j),   d_j = x_j - x_i,
// where S_j is the covariance of cell j's area about its centroid (the exact average of a
// quadratic over a polygon). With that term the fit reproduces the Hessian of any quadratic field
// exactly on any mesh, which a point-value fit does not.
// The neighbourhood is the cells sharing a node with cell i (its vertex ring), grown by one ring
// where fewer than `min_neighbours` cells are found (boundary cells, coarse corners). Equations
// are weighted by inverse distance squared so that the fit is local, and scaled by the local size
// so the least-squares system stays well-conditioned on anisotropic cells.
#include <span>
#include <vector>

#include "hymesh/mesh.hpp"

namespace hymesh {

struct Hessian {
  double xx = 0.0, xy = 0.0, yy = 0.0;
};

struct HessianOptions {
  int min_neighbours = 9;  // the fit has 6 unknowns: demand a margin
  int max_rings = 3;       // how far the neighbourhood may grow
};

// Hessian of the field at each cell centroid. `cell_values` holds one value per cell.
// InputError when the value count does not match the mesh or a value is not finite.
std::vector<Hessian> recover_hessian(const Mesh& mesh, std::span<const double> cell_values,
                                     const HessianOptions& options = {});

// Gradient and Hessian of `fields` fields at once (one least-squares factorization per cell for
// all of them): cell_values[c * fields + k] is field k in cell c, and so are the results'
// entries. The gradient is the fit's linear term at the centroid (exact for quadratics too).
struct CellDerivatives {
  std::vector<Vec2> gradient;
  std::vector<Hessian> hessian;
};
CellDerivatives recover_derivatives(const Mesh& mesh, std::span<const double> cell_values, int fields,
                                    const HessianOptions& options = {});

// Area covariance of cell c about its centroid: integral of (x - c)(x - c)^T dA divided by A,
// returned as (xx, xy, yy).
Hessian cell_area_covariance(const Mesh& mesh, Index c);

}  // namespace hymesh
