#include "hymesh/limiter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include "parallel.hpp"

namespace hymesh {

namespace {
inline std::array<double, 4> as_array(const Primitive& w) { return {w.rho, w.u, w.v, w.p}; }

inline double venkat(double d1, double d2, double eps2) {
  const double num = d1 * d1 + eps2 + 2.0 * d1 * d2;
  const double den = d1 * d1 + 2.0 * d2 * d2 + d1 * d2 + eps2;
  return num / den;
}

// The soft minimum's power (limiter.hpp) and its root, by squaring.
inline double pow8(double x) {
  const double x2 = x * x, x4 = x2 * x2;
  return x4 * x4;
}
inline double root8(double x) { return std::sqrt(std::sqrt(std::sqrt(x))); }
}  // namespace

void venkatakrishnan_limiter(const FvGeometry& g, std::span<const Primitive> W,
                             std::span<const Primitive> face_W, std::span<const PrimitiveGradient> grad,
                             double kappa, double velocity_scale, std::span<LimiterValues> phi) {
  const Index nc = g.num_cells();
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
  for (Index c = 0; c < nc; ++c) {
    const auto qc = as_array(W[c]);
    auto qmax = qc, qmin = qc;
    const Index b = g.cell_face_offsets[c], e = g.cell_face_offsets[c + 1];
    for (Index k = b; k < e; ++k) {
      const Index f = g.cell_faces[k];
      const Index r = g.faces.right[f];
      const auto qn = as_array(r == kNoCell ? face_W[f] : W[g.faces.left[f] == c ? r : g.faces.left[f]]);
      for (int v = 0; v < 4; ++v) {
        qmax[v] = std::max(qmax[v], qn[v]);
        qmin[v] = std::min(qmin[v], qn[v]);
      }
    }
    const std::array<double, 4> eps{kappa * qc[0], kappa * velocity_scale, kappa * velocity_scale,
                                    kappa * kGamma * qc[3]};
    // Per variable, the sum over faces of r_f^8, r_f = (1 - phi_f) / phi_f where phi_f < 1;
    // infinite where some phi_f is 0 (a strict extremum without threshold).
    std::array<double, 4> excess{0.0, 0.0, 0.0, 0.0};
    for (Index k = b; k < e; ++k) {
      const Vec2 d = g.face_center[g.cell_faces[k]] - g.centroid[c];
      for (int v = 0; v < 4; ++v) {
        const double d2 = dot(grad[c][v], d);
        if (d2 == 0.0) continue;
        const double d1 = d2 > 0.0 ? qmax[v] - qc[v] : qmin[v] - qc[v];
        const double phi_f = venkat(d1, d2, eps[v] * eps[v]);
        if (phi_f <= 0.0)
          excess[v] = std::numeric_limits<double>::infinity();
        else if (phi_f < 1.0)
          excess[v] += pow8((1.0 - phi_f) / phi_f);
      }
    }
    for (int v = 0; v < 4; ++v) phi[c][v] = 1.0 / (1.0 + root8(excess[v]));
  }
}

}  // namespace hymesh
