#include "hymesh/background_mesh.hpp"

#include <algorithm>
#include <cstdint>
#if defined(_OPENMP)
#include <omp.h>
#endif

#include "core/point_key.hpp"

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

// A tree-unit position as one word: unit coordinates are at most 2^kTreeBits (the root's far
// sides), so each fits in 32 bits, and no key equals ~0 (UnitPointIndex's empty slot).
static_assert(kTreeBits < 32);
inline std::uint64_t unit_key(std::int64_t x, std::int64_t y) {
  return (static_cast<std::uint64_t>(x) << 32) | static_cast<std::uint64_t>(y);
}
inline UnitPoint unit_point(std::uint64_t key) {
  return {static_cast<std::int64_t>(key >> 32), static_cast<std::int64_t>(key & 0xffffffffULL)};
}

// Calls emit(x, y) for each node of the outline of `leaf` (see leaf_outline), in order.
template <class Emit>
void walk_leaf_outline(const SplitTree& tree, Index leaf, Emit&& emit) {
  const SplitNode& s = tree.node(leaf);
  const std::int64_t x0 = s.x0, y0 = s.y0;
  const std::int64_t x1 = x0 + SplitTree::width_units(s), y1 = y0 + SplitTree::height_units(s);
  // Walk each side, stepping from one neighbour leaf to the next; every neighbour corner strictly
  // inside the side is a hanging node. Each search starts at the previous neighbour: the next
  // one is close to it.
  emit(x0, y0);
  Index near = leaf;
  for (std::int64_t x = x0;;) {
    const Index nb = tree.locate_units(x, y0 - 1, near);
    if (nb == kNoNode) break;
    const std::int64_t xe = tree.node(nb).x0 + SplitTree::width_units(tree.node(nb));
    if (xe >= x1) break;
    emit(xe, y0);
    x = xe;
    near = nb;
  }
  emit(x1, y0);
  near = leaf;
  for (std::int64_t y = y0;;) {
    const Index nb = tree.locate_units(x1, y, near);
    if (nb == kNoNode) break;
    const std::int64_t ye = tree.node(nb).y0 + SplitTree::height_units(tree.node(nb));
    if (ye >= y1) break;
    emit(x1, ye);
    y = ye;
    near = nb;
  }
  emit(x1, y1);
  near = leaf;
  for (std::int64_t x = x1;;) {
    const Index nb = tree.locate_units(x - 1, y1, near);
    if (nb == kNoNode) break;
    const std::int64_t xs = tree.node(nb).x0;
    if (xs <= x0) break;
    emit(xs, y1);
    x = xs;
    near = nb;
  }
  emit(x0, y1);
  near = leaf;
  for (std::int64_t y = y1;;) {
    const Index nb = tree.locate_units(x0 - 1, y - 1, near);
    if (nb == kNoNode) break;
    const std::int64_t ys = tree.node(nb).y0;
    if (ys <= y0) break;
    emit(x0, ys);
    y = ys;
    near = nb;
  }
}

// Tree-unit positions (unit_key) -> node ids, numbered in order of first use: open addressing
// with linear probing over a power-of-two table at most half full (a node per entry, as in
// std::unordered_map, made this the slowest part of the stage).
class UnitPointIndex {
public:
  explicit UnitPointIndex(std::size_t expected) {
    std::size_t size = 16;
    while (size < 2 * expected) size *= 2;
    keys_.assign(size, kEmpty);
    ids_.resize(size);
  }
  // The id of `key`; a new one (the count so far) when it was not seen; `fresh` tells which.
  Index find_or_add(std::uint64_t key, bool& fresh) {
    if (2 * (count_ + 1) > keys_.size()) grow();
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
  // A hint that `key` is looked up soon: the table is far larger than the caches and the slots
  // are scattered, so each lookup would otherwise wait for memory.
  void prefetch(std::uint64_t key) const {
#if defined(__GNUC__)
    const std::size_t i = slot_of(key);
    __builtin_prefetch(keys_.data() + i);
    __builtin_prefetch(ids_.data() + i);
#else
    (void)key;
#endif
  }

private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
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
  walk_leaf_outline(tree, leaf, [&](std::int64_t x, std::int64_t y) { out.push_back({x, y}); });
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

  // The outlines are found in parallel (the tree is only read), in blocks of leaves, as packed
  // unit positions, and their nodes numbered in order of first use, leaf by leaf, as a serial
  // walk would number them. With threads, all blocks are walked in one parallel loop (one join:
  // on a loaded machine each join waits for a descheduled thread). On one thread, each block is
  // numbered right after its walk and its buffer reused: fresh memory (a page fault per 4 KiB
  // on first touch) cost more than the walk itself at 10^5 cells.
  constexpr Index kBlock = 4096;
  const Index blocks = (nl + kBlock - 1) / kBlock;
#if defined(_OPENMP)
  const Index window = omp_get_max_threads() > 1 ? std::max<Index>(blocks, 1) : 1;
#else
  const Index window = 1;
#endif
  std::vector<std::vector<std::uint64_t>> outlines(
      static_cast<std::size_t>(std::min(window, std::max<Index>(blocks, 1))));
  std::vector<Index> offsets(static_cast<std::size_t>(nl) + 1, 0);
  std::vector<Index> ids;  // every outline's node ids, leaf by leaf (CSR with `offsets`)
  ids.reserve(static_cast<std::size_t>(nl) * 5);
  UnitPointIndex index(static_cast<std::size_t>(nl) + static_cast<std::size_t>(nl) / 8 + 16);
  mesh.points.reserve(static_cast<std::size_t>(nl) + static_cast<std::size_t>(nl) / 8);
  for (Index w0 = 0; w0 < blocks; w0 += window) {
    const Index w1 = std::min(blocks, w0 + window);
#pragma omp parallel for schedule(dynamic, 1) if (w1 - w0 > 1)
    for (Index b = w0; b < w1; ++b) {
      std::vector<std::uint64_t>& keys = outlines[static_cast<std::size_t>(b - w0)];
      keys.clear();
      keys.reserve(static_cast<std::size_t>(kBlock) * 5);
      for (Index k = b * kBlock; k < std::min(nl, (b + 1) * kBlock); ++k) {
        const std::size_t before = keys.size();
        walk_leaf_outline(tree, leaves[static_cast<std::size_t>(k)],
                          [&](std::int64_t x, std::int64_t y) { keys.push_back(unit_key(x, y)); });
        offsets[static_cast<std::size_t>(k) + 1] = static_cast<Index>(keys.size() - before);
      }
    }
    for (Index b = w0; b < w1; ++b) {
      const std::vector<std::uint64_t>& keys = outlines[static_cast<std::size_t>(b - w0)];
      constexpr std::size_t kAhead = 8;
      for (std::size_t i = 0; i < std::min(kAhead, keys.size()); ++i) index.prefetch(keys[i]);
      for (std::size_t i = 0; i < keys.size(); ++i) {
        if (i + kAhead < keys.size()) index.prefetch(keys[i + kAhead]);
        bool fresh = false;
        ids.push_back(index.find_or_add(keys[i], fresh));
        if (fresh) {
          const UnitPoint p = unit_point(keys[i]);
          mesh.points.push_back(tree.to_world(static_cast<double>(p[0]), static_cast<double>(p[1])));
        }
      }
    }
  }
  for (Index k = 0; k < nl; ++k) offsets[k + 1] += offsets[k];

  // Cells (and the root box's sides: they carry no hanging nodes; marked in the cells'
  // direction).
  const bool polygons = options.form == OutputForm::polygon;
  if (polygons) {
    mesh.cell_nodes = std::move(ids);
    mesh.cell_offsets = std::move(offsets);
    mesh.cell_region.assign(static_cast<std::size_t>(nl), Region::background);
  }
  const std::vector<Index>& cell_nodes = polygons ? mesh.cell_nodes : ids;
  const std::vector<Index>& cell_offsets = polygons ? mesh.cell_offsets : offsets;
  std::vector<UnitPoint> outline;
  for (Index k = 0; k < nl; ++k) {
    const std::size_t first = static_cast<std::size_t>(cell_offsets[k]);
    const std::size_t m = static_cast<std::size_t>(cell_offsets[k + 1]) - first;
    const Index* cell = cell_nodes.data() + first;
    const SplitNode& s = tree.node(leaves[static_cast<std::size_t>(k)]);
    const bool on_root_side = s.x0 == 0 || s.y0 == 0 ||
                              s.x0 + SplitTree::width_units(s) == static_cast<std::uint64_t>(side) ||
                              s.y0 + SplitTree::height_units(s) == static_cast<std::uint64_t>(side);
    if (on_root_side) {
      // The few leaves on the root's sides walk their outline again for its unit positions.
      outline.clear();
      walk_leaf_outline(tree, leaves[static_cast<std::size_t>(k)],
                        [&](std::int64_t x, std::int64_t y) { outline.push_back({x, y}); });
      for (std::size_t i = 0; i < m; ++i) {
        const UnitPoint& a = outline[i];
        const UnitPoint& c = outline[(i + 1) % m];
        const bool on_root = (a[1] == 0 && c[1] == 0) || (a[0] == side && c[0] == side) ||
                             (a[1] == side && c[1] == side) || (a[0] == 0 && c[0] == 0);
        if (on_root) mesh.add_boundary_edge(cell[i], cell[(i + 1) % m], marker);
      }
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
  return mesh;
}

}  // namespace hymesh
