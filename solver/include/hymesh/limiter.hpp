#pragma once
// Venkatakrishnan's limiter (Venkatakrishnan, AIAA 93-0880, eq. 5) with a soft minimum over
// the faces: per cell and primitive variable,
//   phi = 1 / (1 + (sum over faces of r_f^8)^(1/8)),  r_f = max(0, 1 / phi_f - 1),
//   phi_f = (D1^2 + eps^2 + 2 D1 D2) / (D1^2 + 2 D2^2 + D1 D2 + eps^2),
// D2 = grad q . (x_face - x_cell), D1 = (max or min of the neighbours' q) - q_cell, with the
// threshold eps = kappa s: s = rho_c for density, gamma p_c (= rho c^2) for pressure, both the
// cell's own, and for the velocity components velocity_scale, the free stream's max(|u|, c).
// The pressure scale is rho c^2, not rho q^2 with the flow speed q: at M 3 that is 9 times
// larger, a threshold above the whole pressure jump on coarse cells, and the limiter would let
// the pressure undershoot ahead of a shock.
//
// Why a threshold that does not shrink with the cell: in smooth flow D1 and D2 are O(h), and
// phi = 1 - O((D / eps)^2), so a fixed eps leaves the reconstruction untouched as h -> 0 and
// keeps second order (Wang's scaling). Venkatakrishnan's own eps^2 = (K h)^3 shrinks faster
// than D^2 ~ h^2, so it switches on at every smooth extremum of a fine mesh: the manufactured
// solutions' density order fell to 1.4-1.6 with it. It also makes phi a ratio of round-off
// differences in the nearly uniform far field, where the limiter then flickers and stalls
// Newton's method. At a shock D1 is the jump, O(s) >> eps: the limiter acts as usual.
//
// Why a soft minimum over the faces rather than Venkatakrishnan's min: Newton's method needs
// the residual differentiable in the state, and min(phi_f) has a kink wherever the face that
// limits most changes, as a shock or an expansion moves through a cell. A solve can then settle
// into a cycle of two steps: on cases/ramp30's polygon form two wall cells just past the ramp's
// end, where the flow expands around the corner, held 97 % of the residual, which alternated
// between 4.0e-3 and 6.1e-3 for 250 iterations, one step's model mismatch 1.55 and the next's
// 0.52, so that the CFL number came back to where it was. The soft
// minimum is phi_f itself where one face alone limits (phi_f = 1 / (1 + r_f)), is never larger
// than the min (the 8-norm of the r_f is at least their largest), so the reconstruction stays
// within the neighbours' values as with the min, and is 7 times differentiable (r_f^8 is, at
// r_f = 0 too). Where all n faces limit alike it multiplies r by n^(1/8), 1.19 on quads. It is
// positive wherever every phi_f is: a soft minimum of the form 1 - (sum (1 - phi_f)^8)^(1/8)
// reaches 0 when several faces limit strongly, and its clip at 0 is another kink (with it
// ramp30's mixed form stalls at 4.7 orders, phi = 0 in the cell holding 86 % of the residual).
//
// Why the cell's own density and pressure rather than the free stream's: the Euler equations
// are unchanged by scaling density and pressure together, and so is this limiter, so that a
// region far below the free-stream density (the dead water behind a step, an expansion towards
// vacuum) is limited as the same flow would be at free-stream density. A free-stream threshold
// turns the limiter off there: on cases/step_m2 the unlimited reconstruction drives the density
// behind the step from 0.05 of the free stream's to 1e-7 at constant pressure, and the solve
// stalls at 6 orders. Velocity keeps the free-stream scale: the components change sign
// and have no scale of their own, and the scaling leaves velocity unchanged.
#include <span>

#include "hymesh/gradient.hpp"

namespace hymesh {

using LimiterValues = std::array<double, 4>;

void venkatakrishnan_limiter(const FvGeometry& g, std::span<const Primitive> W,
                             std::span<const Primitive> face_W, std::span<const PrimitiveGradient> grad,
                             double kappa, double velocity_scale, std::span<LimiterValues> phi);

}  // namespace hymesh
