#include "hymesh/gradient.hpp"

#include <cmath>
#include "parallel.hpp"

namespace hymesh {

namespace {
Vec2 neighbour_point(const FvGeometry& g, Index c, Index f) {
  const Index l = g.faces.left[f], r = g.faces.right[f];
  if (r == kNoCell) return g.face_center[f];
  return g.centroid[l == c ? r : l];
}
}  // namespace

LsqGradient build_lsq_gradient(const FvGeometry& g) {
  LsqGradient lsq;
  lsq.coef.assign(g.cell_faces.size(), Vec2{});
  const Index nc = g.num_cells();
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
  for (Index c = 0; c < nc; ++c) {
    double a11 = 0.0, a12 = 0.0, a22 = 0.0;
    const Index b = g.cell_face_offsets[c], e = g.cell_face_offsets[c + 1];
    for (Index k = b; k < e; ++k) {
      const Vec2 d = neighbour_point(g, c, g.cell_faces[k]) - g.centroid[c];
      const double w = 1.0 / dot(d, d);
      a11 += w * d.x * d.x;
      a12 += w * d.x * d.y;
      a22 += w * d.y * d.y;
    }
    const double det = a11 * a22 - a12 * a12;
    // Relative test: the weighted directions are unit vectors, so a well-posed system has a
    // determinant of order (number of neighbours)^2.
    if (!(det > 1e-10 * (a11 + a22) * (a11 + a22))) continue;
    for (Index k = b; k < e; ++k) {
      const Vec2 d = neighbour_point(g, c, g.cell_faces[k]) - g.centroid[c];
      const double w = 1.0 / dot(d, d);
      lsq.coef[k] = Vec2{(a22 * d.x - a12 * d.y) * w / det, (a11 * d.y - a12 * d.x) * w / det};
    }
  }
  return lsq;
}

void compute_gradients(const FvGeometry& g, const LsqGradient& lsq, std::span<const Primitive> W,
                       std::span<const Primitive> face_W, std::span<PrimitiveGradient> grad) {
  const Index nc = g.num_cells();
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
  for (Index c = 0; c < nc; ++c) {
    PrimitiveGradient gr{};
    const Primitive& wc = W[c];
    for (Index k = g.cell_face_offsets[c]; k < g.cell_face_offsets[c + 1]; ++k) {
      const Index f = g.cell_faces[k];
      const Index r = g.faces.right[f];
      const Primitive& wn = r == kNoCell ? face_W[f] : W[g.faces.left[f] == c ? r : g.faces.left[f]];
      const Vec2 w = lsq.coef[k];
      gr[0] += (wn.rho - wc.rho) * w;
      gr[1] += (wn.u - wc.u) * w;
      gr[2] += (wn.v - wc.v) * w;
      gr[3] += (wn.p - wc.p) * w;
    }
    grad[c] = gr;
  }
}

}  // namespace hymesh
