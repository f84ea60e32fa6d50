#include "hymesh/background_mesh.hpp"

#include <algorithm>
#include <cstdint>

#include "point_key.hpp"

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

namespace {

using UnitPoint = std::array<std::int64_t, 2>;

// Appends the outline of `leaf` (see leaf_outline) to `out`.
void append_leaf_outline(const SplitTree& tree, Index leaf, std::vector<UnitPoint>& out) {
  const SplitNode& s = tree.node(leaf);
  const std::int64_t x0 = s.x0, y0 = s.y0;
  const std::int64_t x1 = x0 + SplitTree::width_units(s), y1 = y0 + SplitTree::height_units(s);
  // Walk each side, stepping from one neighbour leaf to the next; every neighbour corner strictly
  // inside the side is a hanging node. Each search starts at the previous neighbour: the next
  // one is close to it.
  out.push_back({x0, y0});
  Index near = leaf;
  for (std::int64_t x = x0;;) {
    const Index nb = tree.locate_units(x, y0 - 1, near);
    if (nb == kNoNode) break;
    const std::int64_t xe = tree.node(nb).x0 + SplitTree::width_units(tree.node(nb));
    if (xe >= x1) break;
    out.push_back({xe, y0});
    x = xe;
    near = nb;
  }
  out.push_back({x1, y0});
  near = leaf;
  for (std::int64_t y = y0;;) {
    const Index nb = tree.locate_units(x1, y, near);
    if (nb == kNoNode) break;
    const std::int64_t ye = tree.node(nb).y0 + SplitTree::height_units(tree.node(nb));
    if (ye >= y1) break;
    out.push_back({x1, ye});
    y = ye;
    near = nb;
  }
  out.push_back({x1, y1});
  near = leaf;
  for (std::int64_t x = x1;;) {
    const Index nb = tree.locate_units(x - 1, y1, near);
    if (nb == kNoNode) break;
    const std::int64_t xs = tree.node(nb).x0;
    if (xs <= x0) break;
    out.push_back({xs, y1});
    x = xs;
    near = nb;
  }
  out.push_back({x0, y1});
  near = leaf;
  for (std::int64_t y = y1;;) {
    const Index nb = tree.locate_units(x0 - 1, y - 1, near);
    if (nb == kNoNode) break;
    const std::int64_t ys = tree.node(nb).y0;
    if (ys <= y0) break;
    out.push_back({x0, ys});
    y = ys;
    near = nb;
  }
}

// Tree-unit positions -> node ids, numbered in order of first use: open addressing with linear
// probing over a power-of-two table at most half full (a node per entry, as in
// std::unordered_map, made this the slowest part of the stage).
class UnitPointIndex {
public:
  explicit UnitPointIndex(std::size_t expected) {
    std::size_t size = 16;
    while (size < 2 * expected) size *= 2;
    keys_.assign(size, kEmpty);
    ids_.resize(size);
  }
  // The id of p; a new one (the count so far) when p was not seen; `fresh` tells which.
  Index find_or_add(const UnitPoint& p, bool& fresh) {
    if (2 * (count_ + 1) > keys_.size()) grow();
    const std::uint64_t key = key_of(p);
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t i = slot_of(key);; i = (i + 1) & mask) {
      if (keys_[i] == key) {
        fresh = false;
        return ids_[i];
      }
      if (keys_[i] == kEmpty) {
        keys_[i] = key;
        ids_[i] = static_cast<Index>(count_++);
        fresh = true;
        return ids_[i];
      }
    }
  }

private:
  // Unit coordinates are below 2^31 (the root side is 2^kTreeBits), so every key differs from
  // kEmpty.
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static std::uint64_t key_of(const UnitPoint& p) {
    return (static_cast<std::uint64_t>(p[0]) << 32) | static_cast<std::uint64_t>(p[1]);
  }
  std::size_t slot_of(std::uint64_t key) const {
    return static_cast<std::size_t>(detail::mix_bits(key)) & (keys_.size() - 1);
  }
  void grow() {
    std::vector<std::uint64_t> keys(2 * keys_.size(), kEmpty);
    std::vector<Index> ids(keys.size());
    keys.swap(keys_);
    ids.swap(ids_);
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (keys[k] == kEmpty) continue;
      std::size_t i = slot_of(keys[k]);
      while (keys_[i] != kEmpty) i = (i + 1) & mask;
      keys_[i] = keys[k];
      ids_[i] = ids[k];
    }
  }
  std::vector<std::uint64_t> keys_;
  std::vector<Index> ids_;
  std::size_t count_ = 0;
};

}  // namespace

std::vector<std::array<std::int64_t, 2>> leaf_outline(const SplitTree& tree, Index leaf) {
  std::vector<UnitPoint> out;
  append_leaf_outline(tree, leaf, out);
  return out;
}

Mesh background_mesh(const SplitTree& tree, const BackgroundOptions& options) {
  Mesh mesh;
  const int marker = mesh.marker_id(options.boundary_marker);
  const std::int64_t side = std::int64_t{1} << kTreeBits;
  std::vector<Index> leaves;
  leaves.reserve(static_cast<std::size_t>(tree.num_leaves()));
  for (Index n = 0; n < tree.num_nodes(); ++n)
    if (tree.is_leaf(n)) leaves.push_back(n);
  const auto nl = static_cast<Index>(leaves.size());

  // The outlines, found in parallel (the tree is only read): blocks of leaves, each with its
  // own list, joined in leaf order.
  constexpr Index kBlock = 4096;
  const Index blocks = (nl + kBlock - 1) / kBlock;
  std::vector<std::vector<UnitPoint>> block_points(static_cast<std::size_t>(blocks));
  std::vector<Index> outline_offsets(static_cast<std::size_t>(nl) + 1, 0);
#pragma omp parallel for schedule(dynamic, 1)
  for (Index b = 0; b < blocks; ++b) {
    std::vector<UnitPoint>& pts = block_points[static_cast<std::size_t>(b)];
    pts.reserve(static_cast<std::size_t>(kBlock) * 5);
    for (Index k = b * kBlock; k < std::min(nl, (b + 1) * kBlock); ++k) {
      const std::size_t before = pts.size();
      append_leaf_outline(tree, leaves[static_cast<std::size_t>(k)], pts);
      outline_offsets[static_cast<std::size_t>(k) + 1] = static_cast<Index>(pts.size() - before);
    }
  }
  for (Index k = 0; k < nl; ++k) outline_offsets[k + 1] += outline_offsets[k];

  // Node ids in order of first use, leaf by leaf, as a serial walk would number them.
  const auto total = static_cast<std::size_t>(outline_offsets.back());
  std::vector<Index> ids(total);
  UnitPointIndex index(static_cast<std::size_t>(nl) + static_cast<std::size_t>(nl) / 8 + 16);
  mesh.points.reserve(static_cast<std::size_t>(nl) + static_cast<std::size_t>(nl) / 8);
  {
    std::size_t at = 0;
    for (const std::vector<UnitPoint>& pts : block_points)
      for (const UnitPoint& p : pts) {
        bool fresh = false;
        ids[at++] = index.find_or_add(p, fresh);
        if (fresh)
          mesh.points.push_back(tree.to_world(static_cast<double>(p[0]), static_cast<double>(p[1])));
      }
  }

  // Cells (and the root box's sides: they carry no hanging nodes; marked in the cells'
  // direction).
  const bool polygons = options.form == OutputForm::polygon;
  if (polygons) {
    mesh.cell_nodes = ids;
    mesh.cell_offsets = outline_offsets;
    mesh.cell_region.assign(static_cast<std::size_t>(nl), Region::background);
  }
  std::size_t at = 0;
  for (Index b = 0; b < blocks; ++b) {
    const std::vector<UnitPoint>& pts = block_points[static_cast<std::size_t>(b)];
    for (Index k = b * kBlock; k < std::min(nl, (b + 1) * kBlock); ++k) {
      const std::size_t first = static_cast<std::size_t>(outline_offsets[k]);
      const std::size_t m = static_cast<std::size_t>(outline_offsets[k + 1]) - first;
      const UnitPoint* outline = pts.data() + (first - at);
      const Index* cell = ids.data() + first;
      const SplitNode& s = tree.node(leaves[static_cast<std::size_t>(k)]);
      const bool on_root_side = s.x0 == 0 || s.y0 == 0 ||
                                s.x0 + SplitTree::width_units(s) == static_cast<std::uint64_t>(side) ||
                                s.y0 + SplitTree::height_units(s) == static_cast<std::uint64_t>(side);
      if (on_root_side)
        for (std::size_t i = 0; i < m; ++i) {
          const UnitPoint& a = outline[i];
          const UnitPoint& c = outline[(i + 1) % m];
          const bool on_root = (a[1] == 0 && c[1] == 0) || (a[0] == side && c[0] == side) ||
                               (a[1] == side && c[1] == side) || (a[0] == 0 && c[0] == 0);
          if (on_root) mesh.add_boundary_edge(cell[i], cell[(i + 1) % m], marker);
        }
      if (polygons) continue;
      if (m == 4 && options.form == OutputForm::mixed) {
        mesh.add_cell(std::span<const Index>(cell, m));
      } else if (m == 4) {
        mesh.add_cell({cell[0], cell[1], cell[2]});
        mesh.add_cell({cell[0], cell[2], cell[3]});
      } else {
        const Index centre = mesh.add_point(
            tree.to_world(static_cast<double>(s.x0) + 0.5 * SplitTree::width_units(s),
                          static_cast<double>(s.y0) + 0.5 * SplitTree::height_units(s)));
        for (std::size_t i = 0; i < m; ++i) mesh.add_cell({cell[i], cell[(i + 1) % m], centre});
      }
    }
    at += pts.size();
  }
  return mesh;
}

}  // namespace hymesh
