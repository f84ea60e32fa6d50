#pragma once
// Manufactured solutions of the steady 2D Euler equations (Roy, Nelson, Smith, Ober, "Verification
// of Euler/Navier-Stokes codes using the method of manufactured solutions", IJNMF 44, 2004).
//
// Each primitive variable phi in (rho, u, v, p) is
//   phi(x, y) = phi0 + phix f(a_x pi x / L) + phiy g(a_y pi y / L) + phixy h(a_xy pi x y / L^2)
// with the sin/cos choices of Roy's table (rho: sin cos cos, u: sin cos cos, v: cos sin cos,
// p: cos sin sin). The source term that makes it an exact steady solution is
//   S(x, y) = dF(Q)/dx + dG(Q)/dy,  F = (rho u, rho u^2 + p, rho u v, u (rho E + p)),
//                                   G = (rho v, rho u v, rho v^2 + p, v (rho E + p)),
// so the discrete problem solved is  sum over faces of F.n ds = integral over the cell of S.
// S is computed exactly with forward-mode automatic differentiation (dual.hpp).
//
// Conserved state order everywhere: (rho, rho u, rho v, rho E), E = p / ((gamma - 1) rho) +
// |u|^2/2. SI units (Roy's constants: velocities in m/s, pressure in Pa, density in kg/m^3).
#include <array>
#include <span>
#include <string_view>
#include <vector>

#include "hymesh/dual.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/vec2.hpp"

namespace hymesh {

using State4 = std::array<double, 4>;

enum class MmsSet { supersonic, subsonic };
// "supersonic" or "subsonic"; InputError naming the accepted names otherwise.
MmsSet mms_set_from_name(std::string_view name);
std::string_view mms_set_name(MmsSet set);

// One row of Roy's table.
struct MmsTerm {
  double phi0 = 0.0;
  double phix = 0.0;
  double phiy = 0.0;
  double phixy = 0.0;
  double ax = 0.0;
  double ay = 0.0;
  double axy = 0.0;
};

// Which of sin/cos each of the three terms of a variable uses.
enum class Trig : unsigned char { sin, cos };

class ManufacturedSolution {
 public:
  static constexpr double kGasConstant = 287.0;  // J/(kg K), Roy's value; Euler does not need it

  // The published constants of `set`; gamma = 1.4, L = 1.
  explicit ManufacturedSolution(MmsSet set);
  // Own constants (tests; other fields), rows in the order rho, u, v, p.
  ManufacturedSolution(const std::array<MmsTerm, 4>& rows, double gamma, double length);

  double gamma() const { return gamma_; }
  double length() const { return length_; }
  const std::array<MmsTerm, 4>& rows() const { return rows_; }

  // (rho, u, v, p) at (x, y), for double or Dual<N> coordinates.
  template <class T>
  std::array<T, 4> primitive(const T& x, const T& y) const;

  State4 primitive(Vec2 p) const;
  State4 conserved(Vec2 p) const;
  // S = div(F, G) of the exact state at p (see the header comment).
  State4 source(Vec2 p) const;

 private:
  std::array<MmsTerm, 4> rows_;
  double gamma_ = 1.4;
  double length_ = 1.0;
};

// Euler fluxes (F, G) of the conserved state, templated so the source can be differentiated.
template <class T>
void euler_fluxes(const std::array<T, 4>& q, double gamma, std::array<T, 4>& f,
                  std::array<T, 4>& g);

// ---------------------------------------------------------------------------------------------
// Per-cell quantities on a mesh (cell-major, 4 values per cell). The integrals use
// cell_quadrature.hpp with `degree` (default 5: a 7-point rule on each centroid triangle, exact
// for polynomials of degree 5, so the quadrature error is far below the O(h^2) discretization
// error).

// Integral over each cell of the source S (what the solver adds to the cell balance).
std::vector<double> mms_source_integrals(const Mesh& mesh, const ManufacturedSolution& mms,
                                         int degree = 5);
// Exact cell averages of the conserved state (what a finite-volume solution approximates).
std::vector<double> mms_exact_cell_averages(const Mesh& mesh, const ManufacturedSolution& mms,
                                            int degree = 5);

// Discretization error norms of the conserved variables: for each k in (rho, rho u, rho v, rho E)
//   L1 = sum |e| A / sum A,  L2 = sqrt(sum e^2 A / sum A),  Linf = max |e|,
// e = numerical - exact cell average, A = cell area. Area-weighted, so they estimate the
// continuous norms and compare across meshes of different cell counts.
struct ErrorNorms {
  State4 l1{};
  State4 l2{};
  State4 linf{};
};
ErrorNorms discretization_error(const Mesh& mesh, std::span<const double> numerical,
                                std::span<const double> exact);

// Observed order between a coarse and a fine mesh: log(e_coarse / e_fine) / log(h_coarse / h_fine).
double observed_order(double error_coarse, double error_fine, double h_coarse, double h_fine);
// Mesh size h = sqrt(total area / number of cells).
double mesh_size(const Mesh& mesh);

// ---------------------------------------------------------------------------------------------
// Template definitions.

namespace detail {
inline constexpr double kPi = 3.14159265358979323846;
template <class T>
T trig(Trig t, const T& a) {
  using std::cos;
  using std::sin;
  return t == Trig::sin ? sin(a) : cos(a);
}
// Roy's table: which function each term of (rho, u, v, p) uses, as (f, g, h).
inline constexpr std::array<std::array<Trig, 3>, 4> kMmsTrig{{
    {Trig::sin, Trig::cos, Trig::cos},  // rho
    {Trig::sin, Trig::cos, Trig::cos},  // u
    {Trig::cos, Trig::sin, Trig::cos},  // v
    {Trig::cos, Trig::sin, Trig::sin},  // p
}};
}  // namespace detail

template <class T>
std::array<T, 4> ManufacturedSolution::primitive(const T& x, const T& y) const {
  std::array<T, 4> w;
  const double s = detail::kPi / length_;
  const double s2 = detail::kPi / (length_ * length_);
  for (std::size_t k = 0; k < 4; ++k) {
    const MmsTerm& r = rows_[k];
    const auto& t = detail::kMmsTrig[k];
    w[k] = T(r.phi0) + r.phix * detail::trig(t[0], T(r.ax * s) * x) +
           r.phiy * detail::trig(t[1], T(r.ay * s) * y) +
           r.phixy * detail::trig(t[2], T(r.axy * s2) * x * y);
  }
  return w;
}

template <class T>
void euler_fluxes(const std::array<T, 4>& q, double gamma, std::array<T, 4>& f,
                  std::array<T, 4>& g) {
  const T& rho = q[0];
  const T u = q[1] / rho;
  const T v = q[2] / rho;
  const T p = (gamma - 1.0) * (q[3] - 0.5 * (q[1] * u + q[2] * v));
  const T h = q[3] + p;  // rho E + p
  f = {q[1], q[1] * u + p, q[1] * v, u * h};
  g = {q[2], q[2] * u, q[2] * v + p, v * h};
}

}  // namespace hymesh
