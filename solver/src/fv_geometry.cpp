#include "hymesh/fv_geometry.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "hymesh/error.hpp"

namespace hymesh {

FvGeometry build_fv_geometry(const Mesh& mesh) {
  FvGeometry g;
  g.faces = build_faces(mesh);
  g.markers = mesh.markers;
  const Index nc = mesh.num_cells();
  const Index nf = g.faces.num_faces();
  g.area.resize(nc);
  g.centroid.resize(nc);
  for (Index c = 0; c < nc; ++c) {
    g.area[c] = cell_area(mesh, c);
    if (!(g.area[c] > 0.0))
      throw InputError(fmt::format("cell {}", c),
                       fmt::format("area {:.3e} is not positive (clockwise or degenerate cell)", g.area[c]));
    g.centroid[c] = cell_centroid(mesh, c);
  }
  g.normal.resize(nf);
  g.length.resize(nf);
  g.face_center.resize(nf);
  for (Index f = 0; f < nf; ++f) {
    const Vec2 a = mesh.points[g.faces.nodes[f][0]], b = mesh.points[g.faces.nodes[f][1]];
    const Vec2 d = b - a;
    g.length[f] = norm(d);
    // a -> b runs counter-clockwise around the left cell, so its outward side is to the right.
    g.normal[f] = Vec2{d.y, -d.x} / g.length[f];
    g.face_center[f] = 0.5 * (a + b);
  }
  build_cell_faces(g);
  return g;
}

void build_cell_faces(FvGeometry& g) {
  const Index nc = g.num_cells(), nf = g.num_faces();
  // Two-pass CSR build: count, then fill, keeping each cell's faces in increasing face order so
  // the gather order (and so the round-off) is independent of threading.
  g.cell_face_offsets.assign(static_cast<std::size_t>(nc) + 1, 0);
  for (Index f = 0; f < nf; ++f) {
    ++g.cell_face_offsets[g.faces.left[f] + 1];
    if (g.faces.right[f] != kNoCell) ++g.cell_face_offsets[g.faces.right[f] + 1];
  }
  for (Index c = 0; c < nc; ++c) g.cell_face_offsets[c + 1] += g.cell_face_offsets[c];
  g.cell_faces.resize(g.cell_face_offsets[nc]);
  g.cell_face_sign.resize(g.cell_face_offsets[nc]);
  std::vector<Index> fill(g.cell_face_offsets.begin(), g.cell_face_offsets.end() - 1);
  for (Index f = 0; f < nf; ++f) {
    const Index l = g.faces.left[f], r = g.faces.right[f];
    g.cell_faces[fill[l]] = f;
    g.cell_face_sign[fill[l]++] = 1;
    if (r != kNoCell) {
      g.cell_faces[fill[r]] = f;
      g.cell_face_sign[fill[r]++] = -1;
    }
  }
}

NodeCells build_node_cells(const FvGeometry& g) {
  Index nn = 0;
  for (const auto& e : g.faces.nodes) nn = std::max({nn, e[0] + 1, e[1] + 1});
  const Index nf = g.num_faces(), ni = g.faces.num_interior;
  NodeCells out;
  out.offsets.assign(static_cast<std::size_t>(nn) + 1, 0);
  for (Index f = 0; f < nf; ++f)
    for (Index a : g.faces.nodes[f]) out.offsets[a + 1] += f < ni ? 2 : 1;
  for (Index a = 0; a < nn; ++a) out.offsets[a + 1] += out.offsets[a];
  out.cells.resize(out.offsets[nn]);
  std::vector<Index> fill(out.offsets.begin(), out.offsets.end() - 1);
  for (Index f = 0; f < nf; ++f)
    for (Index a : g.faces.nodes[f]) {
      out.cells[fill[a]++] = g.faces.left[f];
      if (f < ni) out.cells[fill[a]++] = g.faces.right[f];
    }
  return out;
}

}  // namespace hymesh
