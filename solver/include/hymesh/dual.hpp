#pragma once
// Forward-mode automatic differentiation with N directional derivatives carried alongside the
// value. Exact to round-off: used to take the divergence of the Euler flux of a manufactured
// solution without deriving the source terms by hand (Roy et al., IJNMF 44, 2004, derive them
// symbolically; the chain rule applied here gives the same expressions).
//
// Only the operations the manufactured solutions need are provided: + - * /, sin, cos, sqrt.
#include <array>
#include <cmath>

namespace hymesh {

template <int N>
struct Dual {
  double value = 0.0;
  std::array<double, N> grad{};  // d value / d (input k)

  constexpr Dual() = default;
  constexpr Dual(double v) : value(v) {}  // NOLINT: constants promote implicitly, as in math
  // The k-th independent variable with value v.
  static constexpr Dual variable(double v, int k) {
    Dual d(v);
    d.grad[static_cast<std::size_t>(k)] = 1.0;
    return d;
  }

  constexpr Dual& operator+=(const Dual& o) {
    value += o.value;
    for (int k = 0; k < N; ++k) grad[k] += o.grad[k];
    return *this;
  }
  constexpr Dual& operator-=(const Dual& o) {
    value -= o.value;
    for (int k = 0; k < N; ++k) grad[k] -= o.grad[k];
    return *this;
  }
  constexpr Dual& operator*=(const Dual& o) {
    for (int k = 0; k < N; ++k) grad[k] = grad[k] * o.value + value * o.grad[k];
    value *= o.value;
    return *this;
  }
  constexpr Dual& operator/=(const Dual& o) {
    const double inv = 1.0 / o.value;
    const double q = value * inv;
    for (int k = 0; k < N; ++k) grad[k] = (grad[k] - q * o.grad[k]) * inv;
    value = q;
    return *this;
  }

  friend constexpr Dual operator+(Dual a, const Dual& b) { return a += b; }
  friend constexpr Dual operator-(Dual a, const Dual& b) { return a -= b; }
  friend constexpr Dual operator*(Dual a, const Dual& b) { return a *= b; }
  friend constexpr Dual operator/(Dual a, const Dual& b) { return a /= b; }
  friend constexpr Dual operator-(Dual a) {
    a.value = -a.value;
    for (int k = 0; k < N; ++k) a.grad[k] = -a.grad[k];
    return a;
  }
};

template <int N>
Dual<N> sin(const Dual<N>& a) {
  Dual<N> r(std::sin(a.value));
  const double d = std::cos(a.value);
  for (int k = 0; k < N; ++k) r.grad[k] = d * a.grad[k];
  return r;
}

template <int N>
Dual<N> cos(const Dual<N>& a) {
  Dual<N> r(std::cos(a.value));
  const double d = -std::sin(a.value);
  for (int k = 0; k < N; ++k) r.grad[k] = d * a.grad[k];
  return r;
}

template <int N>
Dual<N> sqrt(const Dual<N>& a) {
  Dual<N> r(std::sqrt(a.value));
  const double d = 0.5 / r.value;
  for (int k = 0; k < N; ++k) r.grad[k] = d * a.grad[k];
  return r;
}

// Value of a plain double or of a dual number, for code templated on the scalar type.
inline double value_of(double a) { return a; }
template <int N>
double value_of(const Dual<N>& a) {
  return a.value;
}

}  // namespace hymesh
