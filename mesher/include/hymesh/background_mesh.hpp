#pragma once
// Leaves of the split-tree become the cells of the background mesh (thesis Figures 1.1, 1.2).
//
// Output forms:
//  - polygon:   one cell per leaf: its four corners plus every node of a smaller neighbour that
//               hangs on its sides (a quad with mid-edge nodes: the "pentagons and hexagons" of
//               Figure 1.1, up to eight nodes).
//  - triangles: every leaf is split into triangles of the regular form of Figure 1.2: a leaf
//               without hanging nodes into two along its diagonal, a leaf with hanging nodes into
//               a fan around a new node at its centre (one triangle per side piece, so half sides
//               give right isosceles triangles in square leaves).
//  - mixed:     quads where no node hangs (most of the mesh), and the centre fan of triangles only
//               in leaves with hanging nodes: a conforming triangle/quad mesh for solvers and
//               formats without polygons.
// All forms are conforming (hanging nodes are shared by both sides) and counter-clockwise; the
// sides of the root box are marked boundary edges. Cells have Region::background.
#include <optional>
#include <string>
#include <string_view>

#include "hymesh/mesh.hpp"
#include "hymesh/split_tree.hpp"

namespace hymesh {

enum class OutputForm { polygon, mixed, triangles };
std::string_view output_form_name(OutputForm f);
std::optional<OutputForm> output_form_from_name(std::string_view name);

struct BackgroundOptions {
  OutputForm form = OutputForm::polygon;
  std::string boundary_marker = "farfield";  // marker of the root box's sides
};

Mesh background_mesh(const SplitTree& tree, const BackgroundOptions& options = {});

// Nodes of each leaf's outline in counter-clockwise order, as tree-unit coordinates, with the
// hanging nodes of its neighbours: the polygon form before node numbering. Exposed for tests.
std::vector<std::array<std::int64_t, 2>> leaf_outline(const SplitTree& tree, Index leaf);

}  // namespace hymesh
