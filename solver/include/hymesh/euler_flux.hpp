#pragma once
// The physical (analytic) Euler flux and its Jacobian, kept apart from the numerical fluxes that
// approximate it at faces.
#include <Eigen/Core>

#include "hymesh/gas.hpp"

namespace hymesh {

// A 4x4 block: the Jacobian of a flux with respect to a conserved state. Stored column by
// column, as PETSc's BAIJ matrices store their blocks, so that the preconditioning matrix is
// shared with PETSc without a copy (petsc_krylov.hpp).
using Block4 = Eigen::Matrix<double, 4, 4>;

// F(U) . n for a (not necessarily unit) normal n.
Conserved euler_flux(const Conserved& U, Vec2 n);
// dF(U).n / dU.
Block4 euler_flux_jacobian(const Conserved& U, Vec2 n);

}  // namespace hymesh
