#include "hymesh/background_mesh.hpp"

#include <unordered_map>

namespace hymesh {

std::string_view output_form_name(OutputForm f) {
  switch (f) {
    case OutputForm::polygon: return "polygon";
    case OutputForm::mixed: return "mixed";
    case OutputForm::triangles: return "triangles";
  }
  return "unknown";
}

std::optional<OutputForm> output_form_from_name(std::string_view name) {
  for (OutputForm f : {OutputForm::polygon, OutputForm::mixed, OutputForm::triangles})
    if (output_form_name(f) == name) return f;
  return std::nullopt;
}

std::vector<std::array<std::int64_t, 2>> leaf_outline(const SplitTree& tree, Index leaf) {
  const SplitNode& s = tree.node(leaf);
  const std::int64_t x0 = s.x0, y0 = s.y0;
  const std::int64_t x1 = x0 + SplitTree::width_units(s), y1 = y0 + SplitTree::height_units(s);
  std::vector<std::array<std::int64_t, 2>> out;
  // Walk each side, stepping from one neighbour leaf to the next; every neighbour corner strictly
  // inside the side is a hanging node.
  out.push_back({x0, y0});
  for (std::int64_t x = x0;;) {
    const Index nb = tree.locate_units(x, y0 - 1, leaf);
    if (nb == kNoNode) break;
    const std::int64_t xe = tree.node(nb).x0 + SplitTree::width_units(tree.node(nb));
    if (xe >= x1) break;
    out.push_back({xe, y0});
    x = xe;
  }
  out.push_back({x1, y0});
  for (std::int64_t y = y0;;) {
    const Index nb = tree.locate_units(x1, y, leaf);
    if (nb == kNoNode) break;
    const std::int64_t ye = tree.node(nb).y0 + SplitTree::height_units(tree.node(nb));
    if (ye >= y1) break;
    out.push_back({x1, ye});
    y = ye;
  }
  out.push_back({x1, y1});
  for (std::int64_t x = x1;;) {
    const Index nb = tree.locate_units(x - 1, y1, leaf);
    if (nb == kNoNode) break;
    const std::int64_t xs = tree.node(nb).x0;
    if (xs <= x0) break;
    out.push_back({xs, y1});
    x = xs;
  }
  out.push_back({x0, y1});
  for (std::int64_t y = y1;;) {
    const Index nb = tree.locate_units(x0 - 1, y - 1, leaf);
    if (nb == kNoNode) break;
    const std::int64_t ys = tree.node(nb).y0;
    if (ys <= y0) break;
    out.push_back({x0, ys});
    y = ys;
  }
  return out;
}

Mesh background_mesh(const SplitTree& tree, const BackgroundOptions& options) {
  Mesh mesh;
  const int marker = mesh.marker_id(options.boundary_marker);
  const std::int64_t side = std::int64_t{1} << kTreeBits;
  std::unordered_map<std::uint64_t, Index> node_of;
  node_of.reserve(static_cast<std::size_t>(tree.num_leaves()) * 2);
  mesh.points.reserve(static_cast<std::size_t>(tree.num_leaves()) * 2);
  auto node_id = [&](const std::array<std::int64_t, 2>& p) {
    const std::uint64_t key = (static_cast<std::uint64_t>(p[0]) << 32) | static_cast<std::uint64_t>(p[1]);
    auto [it, fresh] = node_of.emplace(key, mesh.num_points());
    if (fresh) mesh.points.push_back(tree.to_world(static_cast<double>(p[0]), static_cast<double>(p[1])));
    return it->second;
  };
  std::vector<Index> ids;
  for (Index n = 0; n < tree.num_nodes(); ++n) {
    if (!tree.is_leaf(n)) continue;
    const auto outline = leaf_outline(tree, n);
    ids.clear();
    for (const auto& p : outline) ids.push_back(node_id(p));
    const std::size_t m = ids.size();
    // Sides on the root box carry no hanging nodes; mark them in the cells' direction.
    for (std::size_t k = 0; k < m; ++k) {
      const auto& a = outline[k];
      const auto& b = outline[(k + 1) % m];
      const bool on_root = (a[1] == 0 && b[1] == 0) || (a[0] == side && b[0] == side) ||
                           (a[1] == side && b[1] == side) || (a[0] == 0 && b[0] == 0);
      if (on_root) mesh.add_boundary_edge(ids[k], ids[(k + 1) % m], marker);
    }
    const bool plain_quad = m == 4;
    if (options.form == OutputForm::polygon || (options.form == OutputForm::mixed && plain_quad)) {
      mesh.add_cell(ids);
    } else if (plain_quad) {
      mesh.add_cell({ids[0], ids[1], ids[2]});
      mesh.add_cell({ids[0], ids[2], ids[3]});
    } else {
      const SplitNode& s = tree.node(n);
      const Index centre = mesh.add_point(
          tree.to_world(static_cast<double>(s.x0) + 0.5 * SplitTree::width_units(s),
                        static_cast<double>(s.y0) + 0.5 * SplitTree::height_units(s)));
      for (std::size_t k = 0; k < m; ++k) mesh.add_cell({ids[k], ids[(k + 1) % m], centre});
    }
  }
  return mesh;
}

}  // namespace hymesh
