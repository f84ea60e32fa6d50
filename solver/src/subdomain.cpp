#include "hymesh/subdomain.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <stdexcept>

namespace hymesh {

namespace {

// Cells of `global` marked ring by ring (0 owned, k the k-th ring, -1 outside), each ring
// listed in increasing order.
std::vector<std::vector<Index>> halo_rings(const FvGeometry& global, std::span<const int> part, int rank,
                                           int rings, std::vector<int>& ring_of) {
  const Index nc = global.num_cells();
  ring_of.assign(static_cast<std::size_t>(nc), -1);
  std::vector<std::vector<Index>> out(static_cast<std::size_t>(rings) + 1);
  for (Index c = 0; c < nc; ++c)
    if (part[c] == rank) {
      ring_of[c] = 0;
      out[0].push_back(c);
    }
  const NodeCells node = build_node_cells(global);
  for (int k = 1; k <= rings; ++k) {
    for (Index c : out[k - 1])
      for_each_node_neighbour(global, node, c, [&](Index d) {
        if (ring_of[d] < 0) {
          ring_of[d] = k;
          out[k].push_back(d);
        }
      });
    std::sort(out[k].begin(), out[k].end());
  }
  return out;
}

// Appends global face f to the local faces, as (l, r) with r = kNoCell for a boundary face;
// `flip` reverses it (its left cell outside the subdomain).
void add_face(const FvGeometry& global, Index f, Index l, Index r, int marker, bool flip, Subdomain& s) {
  FvGeometry& g = s.geometry;
  std::array<Index, 2> nodes = global.faces.nodes[f];
  Vec2 n = global.normal[f];
  if (flip) {
    std::swap(nodes[0], nodes[1]);
    n = -1.0 * n;
  }
  g.faces.nodes.push_back(nodes);
  g.faces.left.push_back(l);
  g.faces.right.push_back(r);
  g.faces.marker.push_back(marker);
  g.normal.push_back(n);
  g.length.push_back(global.length[f]);
  g.face_center.push_back(global.face_center[f]);
  s.global_face.push_back(f);
}

}  // namespace

Subdomain build_subdomain(const FvGeometry& global, std::span<const int> part, int rank, int rings) {
  const Index nc = global.num_cells();
  if (static_cast<Index>(part.size()) != nc) throw std::invalid_argument("build_subdomain: one part per cell");
  std::vector<int> ring_of;
  const std::vector<std::vector<Index>> ring = halo_rings(global, part, rank, rings, ring_of);
  if (ring[0].empty()) throw std::invalid_argument(fmt::format("build_subdomain: rank {} owns no cell", rank));
  Subdomain s;
  s.rank = rank;
  s.num_owned = static_cast<Index>(ring[0].size());
  s.geometry.owned_cells = s.num_owned;
  for (const auto& r : ring) s.global_cell.insert(s.global_cell.end(), r.begin(), r.end());
  std::vector<Index> local_of(static_cast<std::size_t>(nc), kNoCell);
  const Index nl = static_cast<Index>(s.global_cell.size());
  FvGeometry& g = s.geometry;
  g.area.resize(nl);
  g.centroid.resize(nl);
  s.owner.resize(nl);
  for (Index c = 0; c < nl; ++c) {
    const Index G = s.global_cell[c];
    local_of[G] = c;
    g.area[c] = global.area[G];
    g.centroid[c] = global.centroid[G];
    s.owner[c] = part[G];
  }
  g.markers = global.markers;
  g.markers.emplace_back(kCutMarkerName);
  s.cut_marker = static_cast<int>(g.markers.size()) - 1;
  // Interior faces first (both cells local), then boundary faces: the whole mesh's boundary
  // faces of local cells and the cut faces, in the whole mesh's face order.
  const Index nf = global.num_faces(), ni = global.faces.num_interior;
  for (Index f = 0; f < ni; ++f) {
    const Index l = local_of[global.faces.left[f]], r = local_of[global.faces.right[f]];
    if (l != kNoCell && r != kNoCell) add_face(global, f, l, r, global.faces.marker[f], false, s);
  }
  g.faces.num_interior = g.faces.num_faces();
  for (Index f = 0; f < nf; ++f) {
    const Index l = local_of[global.faces.left[f]];
    const Index r = f < ni ? local_of[global.faces.right[f]] : kNoCell;
    if (f >= ni && l != kNoCell)
      add_face(global, f, l, kNoCell, global.faces.marker[f], false, s);
    else if (f < ni && (l == kNoCell) != (r == kNoCell))
      add_face(global, f, l != kNoCell ? l : r, kNoCell, s.cut_marker, l == kNoCell, s);
  }
  build_cell_faces(g);
  return s;
}

EulerProblem localize_problem(const EulerProblem& global, const Subdomain& s) {
  const FvGeometry& g = s.geometry;
  EulerProblem p = global;
  p.geometry = &g;
  for (BoundaryCondition& bc : p.boundary) {
    if (bc.face_state.empty()) continue;
    std::vector<Conserved> local(static_cast<std::size_t>(g.num_faces()));
    for (Index f = 0; f < g.num_faces(); ++f)
      if (g.faces.marker[f] != s.cut_marker) local[f] = bc.face_state[s.global_face[f]];
    bc.face_state = std::move(local);
  }
  BoundaryCondition cut;
  cut.kind = BcKind::supersonic_outflow;
  if (p.boundary.size() != static_cast<std::size_t>(s.cut_marker))
    throw std::invalid_argument("localize_problem: one boundary condition per marker of the mesh");
  p.boundary.push_back(cut);
  if (!global.cell_source.empty()) {
    p.cell_source.assign(4 * static_cast<std::size_t>(g.num_cells()), 0.0);
    for (Index c = 0; c < g.num_cells(); ++c)
      for (int k = 0; k < 4; ++k)
        p.cell_source[4 * static_cast<std::size_t>(c) + k] =
            global.cell_source[4 * static_cast<std::size_t>(s.global_cell[c]) + k];
  }
  return p;
}

}  // namespace hymesh
