#include "hymesh/gradient.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hymesh/error.hpp"
#include "parallel.hpp"

namespace hymesh {

GradientStencil parse_gradient_stencil(std::string_view name, std::string_view where) {
  if (name == "node") return GradientStencil::node;
  if (name == "face") return GradientStencil::face;
  throw InputError(std::string(where), fmt::format("gradient stencil '{}' is not node or face", name));
}

std::string_view gradient_stencil_name(GradientStencil s) {
  return s == GradientStencil::node ? "node" : "face";
}

namespace {

// Stencil lists: own boundary faces first (as -(f+1)), then neighbour cells.
void build_stencils(const FvGeometry& g, GradientStencil stencil, const std::vector<char>& skip_marker,
                    LsqGradient& lsq) {
  const auto keep = [&](Index f) {
    const int m = g.faces.marker[f];
    return skip_marker.empty() || m < 0 || m >= static_cast<int>(skip_marker.size()) || !skip_marker[m];
  };
  const Index nc = g.num_cells();
  lsq.offsets.assign(static_cast<std::size_t>(nc) + 1, 0);
  lsq.neighbour.clear();
  if (stencil == GradientStencil::face) {
    for (Index c = 0; c < nc; ++c) {
      for (Index k = g.cell_face_offsets[c]; k < g.cell_face_offsets[c + 1]; ++k) {
        const Index f = g.cell_faces[k];
        const Index l = g.faces.left[f], r = g.faces.right[f];
        if (r != kNoCell)
          lsq.neighbour.push_back(l == c ? r : l);
        else if (keep(f))
          lsq.neighbour.push_back(-(f + 1));
      }
      lsq.offsets[c + 1] = static_cast<Index>(lsq.neighbour.size());
    }
    return;
  }
  const NodeCells node = build_node_cells(g);
  std::vector<Index> cells;
  for (Index c = 0; c < nc; ++c) {
    cells.clear();
    for (Index k = g.cell_face_offsets[c]; k < g.cell_face_offsets[c + 1]; ++k) {
      const Index f = g.cell_faces[k];
      if (g.faces.right[f] == kNoCell && keep(f)) lsq.neighbour.push_back(-(f + 1));
      for (Index a : g.faces.nodes[f])
        for (Index d : node.at(a))
          if (d != c) cells.push_back(d);
    }
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    lsq.neighbour.insert(lsq.neighbour.end(), cells.begin(), cells.end());
    lsq.offsets[c + 1] = static_cast<Index>(lsq.neighbour.size());
  }
}

}  // namespace

LsqGradient build_lsq_gradient(const FvGeometry& g, GradientStencil stencil,
                               const std::vector<char>& skip_marker) {
  LsqGradient lsq;
  build_stencils(g, stencil, skip_marker, lsq);
  lsq.coef.assign(lsq.neighbour.size(), Vec2{});
  const auto point = [&](Index e) { return e >= 0 ? g.centroid[e] : g.face_center[-(e + 1)]; };
  const Index nc = g.num_cells();
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
  for (Index c = 0; c < nc; ++c) {
    double a11 = 0.0, a12 = 0.0, a22 = 0.0;
    const Index b = lsq.offsets[c], e = lsq.offsets[c + 1];
    for (Index k = b; k < e; ++k) {
      const Vec2 d = point(lsq.neighbour[k]) - g.centroid[c];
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
      const Vec2 d = point(lsq.neighbour[k]) - g.centroid[c];
      const double w = 1.0 / dot(d, d);
      lsq.coef[k] = Vec2{(a22 * d.x - a12 * d.y) * w / det, (a11 * d.y - a12 * d.x) * w / det};
    }
  }
  return lsq;
}

void compute_gradients(const LsqGradient& lsq, std::span<const Primitive> W,
                       std::span<const Primitive> face_W, std::span<PrimitiveGradient> grad) {
  const Index nc = static_cast<Index>(lsq.offsets.size()) - 1;
#pragma omp parallel for schedule(static) if (nc > kMinParallelLoop)
  for (Index c = 0; c < nc; ++c) {
    PrimitiveGradient gr{};
    const Primitive& wc = W[c];
    for (Index k = lsq.offsets[c]; k < lsq.offsets[c + 1]; ++k) {
      const Index e = lsq.neighbour[k];
      const Primitive& wn = e >= 0 ? W[e] : face_W[-(e + 1)];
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
