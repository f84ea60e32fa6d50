#pragma once
// The goal-oriented Hessian: what a force coefficient's error asks of the mesh, in place of the
// density Hessian (Loseille, Dervieux and Alauzet, "Fully anisotropic goal-oriented mesh
// adaptation for 3D steady Euler equations", J. Comput. Phys. 229 (2010) 2866-2897).
//
// With psi the output's adjoint (solver adjoint.hpp) and F = (F_x, F_y) the Euler fluxes, the
// output's interpolation error on a mesh of metric M is bounded by
//     |dJ| <= integral sum_k |grad psi_k| . |F_k(U) - Pi_M F_k(U)| dx
//          ~ integral trace(M^(-1/2) H_goal M^(-1/2)) dx,
//     H_goal = sum_k ( |d psi_k / dx| |H(F_x,k)| + |d psi_k / dy| |H(F_y,k)| ),
// k over the four conservation equations, |H| the Hessian with absolute eigenvalues. The metric
// minimising that error at a fixed complexity is the Lp formula of metric_field.hpp with p = 1
// applied to H_goal: regions the drag does not see (|grad psi| small: the far wake, the outer
// shock) get little of the complexity whatever their curvature.
//
// Gradients and Hessians come from the same least-squares fit as the density Hessian
// (hessian_recovery.hpp), for all twelve fields at once.
#include <span>
#include <vector>

#include "hymesh/gas.hpp"
#include "hymesh/hessian_recovery.hpp"
#include "hymesh/mesh.hpp"

namespace hymesh {

// |H|: the symmetric matrix with its eigenvalues replaced by their absolute values.
Hessian absolute(const Hessian& h);

// H_goal per cell. InputError when the state or adjoint does not have one entry per cell or a
// state is not physical.
std::vector<Hessian> goal_oriented_hessian(const Mesh& mesh, std::span<const Conserved> state,
                                           std::span<const Conserved> adjoint,
                                           const HessianOptions& options = {});

}  // namespace hymesh
