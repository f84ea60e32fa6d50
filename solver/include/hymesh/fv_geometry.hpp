#pragma once
// The finite-volume view of a mesh: faces with unit normals, lengths and midpoints, cell areas
// and centroids, and the cell -> face lists (CSR) used to gather face fluxes per cell.
//
// Normals point out of faces.left[f] (into faces.right[f] for interior faces, out of the domain
// for boundary faces). cell_face_sign[k] is +1 where the cell is the face's left cell, -1 where
// it is its right cell, so the outward flux of a cell through its k-th face is sign * flux.
#include <vector>

#include "hymesh/adjacency.hpp"
#include "hymesh/mesh.hpp"

namespace hymesh {

struct FvGeometry {
  Faces faces;
  std::vector<Vec2> normal;       // unit, per face
  std::vector<double> length;     // per face
  std::vector<Vec2> face_center;  // per face
  std::vector<double> area;       // per cell, > 0
  std::vector<Vec2> centroid;     // per cell
  std::vector<Index> cell_face_offsets;  // CSR, size num_cells + 1
  std::vector<Index> cell_faces;
  std::vector<signed char> cell_face_sign;
  std::vector<std::string> markers;  // copied from the mesh: marker id -> name
  // On one rank's part of a mesh (subdomain.hpp): the cells [0, owned_cells) are the rank's own,
  // the rest its halo, whose residuals, forces and norms are another rank's. -1: all cells.
  Index owned_cells = -1;

  Index num_cells() const { return static_cast<Index>(area.size()); }
  Index num_owned() const { return owned_cells < 0 ? num_cells() : owned_cells; }
  Index num_faces() const { return faces.num_faces(); }
};

// Throws InputError naming the cell for a cell of zero or negative area and, through
// build_faces, for broken connectivity or unmarked boundary edges.
FvGeometry build_fv_geometry(const Mesh& mesh);

// The cell -> face lists (cell_face_offsets, cell_faces, cell_face_sign) from g.faces and the
// cell count (g.area's size): each cell's faces in increasing face order, so the gather order
// (and so the round-off) does not depend on threading.
void build_cell_faces(FvGeometry& g);

// The cells around every node of the faces, from the faces alone (no Mesh needed): a cell is
// listed once for each of its faces at the node, so twice at its corners; interior faces list
// both their cells, boundary faces their one.
NodeCells build_node_cells(const FvGeometry& g);

// visit(d) for every cell d sharing a node with cell c (c itself included, and a cell once per
// shared face end: callers that need each once deduplicate or mark).
template <class Visit>
void for_each_node_neighbour(const FvGeometry& g, const NodeCells& node, Index c, Visit&& visit) {
  for (Index k = g.cell_face_offsets[c]; k < g.cell_face_offsets[c + 1]; ++k)
    for (Index a : g.faces.nodes[g.cell_faces[k]])
      for (Index d : node.at(a)) visit(d);
}

}  // namespace hymesh
