#include "hymesh/limiter.hpp"

#include <algorithm>
#include <cmath>
#include "parallel.hpp"

namespace hymesh {

namespace {
inline std::array<double, 4> as_array(const Primitive& w) { return {w.rho, w.u, w.v, w.p}; }

inline double venkat(double d1, double d2, double eps2) {
  const double num = d1 * d1 + eps2 + 2.0 * d1 * d2;
  const double den = d1 * d1 + 2.0 * d2 * d2 + d1 * d2 + eps2;
  return num / den;
}
}  // namespace

void venkatakrishnan_limiter(const FvGeometry& g, std::span<const Primitive> W,
                             std::span<const Primitive> face_W, std::span<const PrimitiveGradient> grad,
                             double kappa, const std::array<double, 4>& q_ref,
                             std::span<LimiterValues> phi) {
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
    LimiterValues p{1.0, 1.0, 1.0, 1.0};
    for (Index k = b; k < e; ++k) {
      const Vec2 d = g.face_center[g.cell_faces[k]] - g.centroid[c];
      for (int v = 0; v < 4; ++v) {
        const double d2 = dot(grad[c][v], d);
        if (d2 == 0.0) continue;
        const double d1 = d2 > 0.0 ? qmax[v] - qc[v] : qmin[v] - qc[v];
        const double eps2 = kappa * kappa * q_ref[v] * q_ref[v];
        p[v] = std::min(p[v], venkat(d1, d2, eps2));
      }
    }
    phi[c] = p;
  }
}

}  // namespace hymesh
