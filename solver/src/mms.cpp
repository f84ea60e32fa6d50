#include "hymesh/mms.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cassert>
#include <cmath>

#include "hymesh/cell_quadrature.hpp"
#include "hymesh/error.hpp"

namespace hymesh {

namespace {

// Roy, Nelson, Smith, Ober (2004), table of the supersonic Euler case (rows rho, u, v, p).
constexpr std::array<MmsTerm, 4> kSupersonic{{
    {1.0, 0.15, -0.1, 0.0, 1.0, 0.5, 0.0},
    {800.0, 50.0, -30.0, 0.0, 1.5, 0.6, 0.0},
    {800.0, -75.0, 40.0, 0.0, 0.5, 2.0 / 3.0, 0.0},
    {1.0e5, 0.2e5, 0.5e5, 0.0, 2.0, 1.0, 0.0},
}};

// The same paper's Navier-Stokes constants; with the inviscid source alone a smooth subsonic
// Euler field (Mach about 0.3).
constexpr std::array<MmsTerm, 4> kSubsonic{{
    {1.0, 0.1, 0.15, 0.08, 0.75, 1.0, 1.25},
    {70.0, 4.0, -12.0, 7.0, 5.0 / 3.0, 1.5, 0.6},
    {90.0, -20.0, 4.0, -11.0, 1.5, 1.0, 0.9},
    {1.0e5, -0.3e5, 0.2e5, -0.25e5, 1.0, 1.25, 0.75},
}};

template <class T>
std::array<T, 4> conserved_of(const std::array<T, 4>& w, double gamma) {
  const T& rho = w[0];
  const T ke = 0.5 * rho * (w[1] * w[1] + w[2] * w[2]);
  return {rho, rho * w[1], rho * w[2], w[3] / (gamma - 1.0) + ke};
}

}  // namespace

MmsSet mms_set_from_name(std::string_view name) {
  if (name == "supersonic") return MmsSet::supersonic;
  if (name == "subsonic") return MmsSet::subsonic;
  throw InputError("mms",
                   fmt::format("unknown manufactured solution '{}' (expected 'supersonic' or "
                               "'subsonic')",
                               name));
}

std::string_view mms_set_name(MmsSet set) {
  return set == MmsSet::supersonic ? "supersonic" : "subsonic";
}

ManufacturedSolution::ManufacturedSolution(MmsSet set)
    : rows_(set == MmsSet::supersonic ? kSupersonic : kSubsonic) {}

ManufacturedSolution::ManufacturedSolution(const std::array<MmsTerm, 4>& rows, double gamma,
                                           double length)
    : rows_(rows), gamma_(gamma), length_(length) {
  if (!(gamma > 1.0)) throw InputError("mms", fmt::format("gamma must exceed 1, got {}", gamma));
  if (!(length > 0.0))
    throw InputError("mms", fmt::format("length must be positive, got {}", length));
}

State4 ManufacturedSolution::primitive(Vec2 p) const { return primitive<double>(p.x, p.y); }

State4 ManufacturedSolution::conserved(Vec2 p) const {
  return conserved_of(primitive<double>(p.x, p.y), gamma_);
}

State4 ManufacturedSolution::source(Vec2 p) const {
  using D = Dual<2>;
  const D x = D::variable(p.x, 0);
  const D y = D::variable(p.y, 1);
  const std::array<D, 4> q = conserved_of(primitive<D>(x, y), gamma_);
  std::array<D, 4> f;
  std::array<D, 4> g;
  euler_fluxes(q, gamma_, f, g);
  State4 s;
  for (std::size_t k = 0; k < 4; ++k) s[k] = f[k].grad[0] + g[k].grad[1];
  return s;
}

namespace {

// Integral (average when `average`) over each cell of a 4-vector function of position.
template <class F>
std::vector<double> cell_integrals(const Mesh& mesh, int degree, bool average, F&& fn) {
  const Index n = mesh.num_cells();
  std::vector<double> out(4 * static_cast<std::size_t>(n), 0.0);
  std::vector<QuadraturePoint> points;
  for (Index c = 0; c < n; ++c) {
    cell_quadrature(mesh, c, degree, points);
    State4 sum{};
    double area = 0.0;
    for (const QuadraturePoint& qp : points) {
      const State4 v = fn(qp.point);
      for (std::size_t k = 0; k < 4; ++k) sum[k] += qp.weight * v[k];
      area += qp.weight;
    }
    const double scale = average ? 1.0 / area : 1.0;
    for (std::size_t k = 0; k < 4; ++k) out[4 * static_cast<std::size_t>(c) + k] = sum[k] * scale;
  }
  return out;
}

}  // namespace

std::vector<double> mms_source_integrals(const Mesh& mesh, const ManufacturedSolution& mms,
                                         int degree) {
  return cell_integrals(mesh, degree, false, [&](Vec2 p) { return mms.source(p); });
}

std::vector<double> mms_exact_cell_averages(const Mesh& mesh, const ManufacturedSolution& mms,
                                            int degree) {
  return cell_integrals(mesh, degree, true, [&](Vec2 p) { return mms.conserved(p); });
}

ErrorNorms discretization_error(const Mesh& mesh, std::span<const double> numerical,
                                std::span<const double> exact) {
  const Index n = mesh.num_cells();
  const std::size_t expected = 4 * static_cast<std::size_t>(n);
  if (numerical.size() != expected || exact.size() != expected) {
    throw InputError("mms", fmt::format("error norms need 4 values per cell ({} cells): got {} "
                                        "numerical and {} exact values",
                                        n, numerical.size(), exact.size()));
  }
  ErrorNorms e;
  double total_area = 0.0;
  for (Index c = 0; c < n; ++c) {
    const double area = cell_area(mesh, c);
    total_area += area;
    for (std::size_t k = 0; k < 4; ++k) {
      const std::size_t i = 4 * static_cast<std::size_t>(c) + k;
      const double d = std::abs(numerical[i] - exact[i]);
      e.l1[k] += d * area;
      e.l2[k] += d * d * area;
      e.linf[k] = std::max(e.linf[k], d);
    }
  }
  for (std::size_t k = 0; k < 4; ++k) {
    e.l1[k] /= total_area;
    e.l2[k] = std::sqrt(e.l2[k] / total_area);
  }
  return e;
}

double observed_order(double error_coarse, double error_fine, double h_coarse, double h_fine) {
  return std::log(error_coarse / error_fine) / std::log(h_coarse / h_fine);
}

double mesh_size(const Mesh& mesh) {
  double area = 0.0;
  for (Index c = 0; c < mesh.num_cells(); ++c) area += cell_area(mesh, c);
  return std::sqrt(area / static_cast<double>(mesh.num_cells()));
}

}  // namespace hymesh
