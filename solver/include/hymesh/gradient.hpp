#pragma once
// Weighted least-squares cell gradients (inverse-distance-squared weights): for each cell c,
// grad q = argmin sum_k w_k (q_k - q_c - g . d_k)^2 over its face neighbours k, where a boundary
// face counts as a neighbour at its midpoint carrying the boundary face state. The 2x2 normal
// equations are solved once per mesh; the gradient is then sum_k coef_k (q_k - q_c).
#include <array>
#include <span>
#include <vector>

#include "hymesh/fv_geometry.hpp"
#include "hymesh/gas.hpp"

namespace hymesh {

struct LsqGradient {
  std::vector<Vec2> coef;  // aligned with FvGeometry::cell_faces
};

// Cells whose neighbours are collinear get zero coefficients (a zero gradient: first order there).
LsqGradient build_lsq_gradient(const FvGeometry& g);

using PrimitiveGradient = std::array<Vec2, 4>;  // d/dx,d/dy of rho, u, v, p

// W: primitive per cell; face_W: primitive on every boundary face (entries of interior faces
// are not read). OpenMP over cells.
void compute_gradients(const FvGeometry& g, const LsqGradient& lsq, std::span<const Primitive> W,
                       std::span<const Primitive> face_W, std::span<PrimitiveGradient> grad);

}  // namespace hymesh
