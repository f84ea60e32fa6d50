#pragma once
// Numerical fluxes at a face: F(UL, UR, n) for a UNIT normal n pointing from L to R. Every flux
// is consistent, F(U, U, n) = euler_flux(U, n), and returns the largest wave speed it used, which
// sets the local time step.
//
//   roe      Roe's approximate Riemann solver (Roe 1981) with Harten's entropy fix on all waves:
//            |lambda| -> (lambda^2 + delta^2) / (2 delta) when |lambda| < delta,
//            delta = entropy_fix * (|u~| + c~), the Roe average's speed: a delta made of
//            |u~.n| would put a kink in every wave's |lambda| where u~.n changes sign, on every
//            face along a streamline, and Newton's method stalls on such kinks.
//            Why entropy_fix = 0.25 and not a few hundredths: a shock captured across cells
//            that are thin across it and long along it (an adapted shock band, right triangles)
//            has a transverse odd-even mode that Roe's flux barely damps on the faces between
//            neighbours along the shock, where |u~.n| is small. Newton's method then moves the
//            mode from one pair of shock cells to the next: on the main job's third cycle
//            (cases/naca0012, 39k cells, warm-started, ILU) 95 % of the linear model's mismatch
//            sat in two adjacent shock cells, a different pair each step, and the solve took
//            441 iterations at 0.05, 223 at 0.1, 170 at 0.15 and 77 at 0.25 (194 with 0.25 on
//            the entropy and shear waves only, 162 on the acoustic ones only). With 0.25 all
//            eighteen cold solves of solver/README.md converge, the triangle forms too; the
//            extra delta only where a pressure-Laplacian shock sensor flagged a shock converged
//            fifteen. The price is dissipation where |lambda| < delta in smooth flow, on the
//            jump of the reconstructed states, O(h^2) there: the order is kept
//            (docs/verification.md) and the coarse meshes' forces move (solver/README.md).
//   hllc     Toro's HLLC (Toro, Spruce, Speares 1994) with Einfeldt-Roe wave-speed estimates.
//   rusanov  local Lax-Friedrichs: the simplest, most dissipative; used for its exact Jacobian.
#include <optional>
#include <string_view>

#include "hymesh/euler_flux.hpp"

namespace hymesh {

enum class FluxScheme { roe, hllc, rusanov };
std::string_view flux_scheme_name(FluxScheme s);
std::optional<FluxScheme> flux_scheme_from_name(std::string_view name);

struct FluxOptions {
  FluxScheme scheme = FluxScheme::roe;
  double entropy_fix = 0.25;  // Harten's delta as a fraction of |u~| + c~ (Roe only; above)
};

// Writes the flux to F and returns the maximum wave speed |u.n| + c of the face.
double numerical_flux(const FluxOptions& opt, const Conserved& UL, const Conserved& UR, Vec2 n,
                      Conserved& F);

double roe_flux(const Conserved& UL, const Conserved& UR, Vec2 n, double entropy_fix, Conserved& F);
double hllc_flux(const Conserved& UL, const Conserved& UR, Vec2 n, Conserved& F);
double rusanov_flux(const Conserved& UL, const Conserved& UR, Vec2 n, Conserved& F);

// First-order flux Jacobians dF/dUL and dF/dUR (unit normal) for the implicit scheme.
//  - rusanov: the exact derivative of rusanov_flux, including that of the wave speed (away from
//    the switch between the two sides' speeds, where it is one-sided).
//  - roe and hllc: Roe's linearisation with the dissipation matrix frozen,
//    dF/dUL = (A(UL) + |A~|) / 2, dF/dUR = (A(UR) - |A~|) / 2, with |A~| (entropy-fixed) at the
//    Roe average; it equals the exact Jacobian of the Roe flux as UR -> UL.
void numerical_flux_jacobian(const FluxOptions& opt, const Conserved& UL, const Conserved& UR, Vec2 n,
                             Block4& dFdUL, Block4& dFdUR);

}  // namespace hymesh
