// The split-tree's invariant checker: its own neighbour search (descent from the root, or from
// a verified ancestor) and range counting, independent of the builder's search.
#include "hymesh/split_tree.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <initializer_list>

#include <fmt/format.h>

#include "hymesh/box_tree.hpp"
#include "tree/split_tree_units.hpp"

namespace hymesh {

using detail::contains_units;
using detail::h_of;
using detail::step_down;
using detail::w_of;

std::string_view violation_name(TreeViolationKind k) {
  switch (k) {
    case TreeViolationKind::structure: return "structure";
    case TreeViolationKind::aspect_ratio: return "aspect_ratio";
    case TreeViolationKind::face_neighbours: return "face_neighbours";
    case TreeViolationKind::anisotropic_gradation: return "anisotropic_gradation";
    case TreeViolationKind::corner_gradation: return "corner_gradation";
    case TreeViolationKind::cross_cell_gradation: return "cross_cell_gradation";
    case TreeViolationKind::min_spacing: return "min_spacing";
    case TreeViolationKind::metric: return "metric";
  }
  return "unknown";
}

std::string TreeViolation::describe() const {
  return fmt::format("{}: leaf {} (other {}, value {})", violation_name(kind), leaf, other, value);
}

namespace {

// Where the checker's searches start. On a tree whose links are verified (below), a search
// from the smallest ancestor of the leaf whose open box strictly holds the query finds exactly
// what the descent from the root finds: every leaf meeting the closed query lies in that
// ancestor (leaves outside it cannot reach its interior), and the root's path to any point of it
// passes through it. That cuts the ~40-level descents of a 10^6-leaf tree to a few steps. On a
// tree whose links fail the verification, every search starts at the root.
class CheckSearch {
public:
  CheckSearch(const SplitTree& tree, bool links_verified)
      : tree_(tree), from_ancestor_(links_verified) {}

  // The leaf holding the unit point (X, Y); kNoNode outside the root or in a removed part.
  Index locate(Index near, std::int64_t X, std::int64_t Y) const {
    const std::int64_t side = std::int64_t{1} << kTreeBits;
    if (X < 0 || Y < 0 || X >= side || Y >= side) return kNoNode;
    Index n = start(near, X, Y, X, Y);
    for (;;) {
      const Index next = step_down(tree_.nodes(), n, X, Y);
      if (next == n || next == kNoNode) return next;
      n = next;
    }
  }

  // Leaves whose closed box meets the closed box [x0, x1] x [y0, y1] (tree units).
  void leaves_meeting(Index near, std::int64_t x0, std::int64_t y0, std::int64_t x1,
                      std::int64_t y1, std::vector<Index>& out) const {
    // Depth-first: at most one pending sibling per level, well inside the stack.
    Index stack[2 * (2 * kMaxTreeLevel + 2)];
    int top = 0;
    stack[top++] = start(near, x0 - 1, y0 - 1, x1 + 1, y1 + 1);
    while (top > 0) {
      const Index n = stack[--top];
      const SplitNode& s = tree_.node(n);
      if (s.x0 > x1 || s.x0 + w_of(s) < x0 || s.y0 > y1 || s.y0 + h_of(s) < y0) continue;
      // Children pushed second-first, so leaves come out in the order of a recursive descent.
      switch (s.split) {
        case SplitCode::none: out.push_back(n); break;
        case SplitCode::x:
        case SplitCode::y:
          stack[top++] = s.child + 1;
          stack[top++] = s.child;
          break;
        case SplitCode::left_only: stack[top++] = s.child; break;
        case SplitCode::right_only: stack[top++] = s.child + 1; break;
        case SplitCode::childless: break;
      }
    }
  }

private:
  // The smallest ancestor of `near` whose half-open box holds the unit points (ax0, ay0) and
  // (ax1, ay1) (for a closed query widened by one unit: its open box holds the query), or the
  // root.
  Index start(Index near, std::int64_t ax0, std::int64_t ay0, std::int64_t ax1,
              std::int64_t ay1) const {
    if (!from_ancestor_) return 0;
    Index n = near;
    while (n != 0 && !(contains_units(tree_.node(n), ax0, ay0) &&
                       contains_units(tree_.node(n), ax1, ay1)))
      n = tree_.node(n).parent;
    return n;
  }

  const SplitTree& tree_;
  const bool from_ancestor_;
};

// Every node but the root is a child of its parent, which was made before it and split in two
// (x or y), and the structure check found nothing: then parent links and boxes nest exactly.
bool links_verified(const SplitTree& tree, bool structure_ok) {
  if (!structure_ok || tree.node(0).parent != kNoNode) return false;
  for (Index c = 1; c < tree.num_nodes(); ++c) {
    const Index p = tree.node(c).parent;
    if (p < 0 || p >= c) return false;
    const SplitNode& s = tree.node(p);
    if ((s.split != SplitCode::x && s.split != SplitCode::y) || (c != s.child && c != s.child + 1))
      return false;
  }
  return true;
}

// Runs check(n, out) for n in [0, count) on the OpenMP threads and returns the findings in the
// order of a serial loop: each block of nodes collects its own list and the lists are joined
// in block order, so the result is the same for any thread count (and the blocks are taken
// dynamically, so a thread that loses its core on a shared machine holds up nobody).
template <class Check>
std::vector<TreeViolation> collect_in_order(Index count, Check&& check) {
  constexpr Index kBlock = 8192;
  const Index blocks = (count + kBlock - 1) / kBlock;
  std::vector<std::vector<TreeViolation>> parts(static_cast<std::size_t>(blocks));
#pragma omp parallel for schedule(dynamic, 1)
  for (Index b = 0; b < blocks; ++b)
    for (Index n = b * kBlock; n < std::min(count, (b + 1) * kBlock); ++n)
      check(n, parts[static_cast<std::size_t>(b)]);
  std::vector<TreeViolation> out;
  for (std::vector<TreeViolation>& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

}  // namespace

std::vector<TreeViolation> check_split_tree(const SplitTree& tree,
                                            const SplitTreeOptions& options) {
  const int D = max_level_difference(options);
  // Structure: each split node's children are its two halves and point back to it.
  std::vector<TreeViolation> out = collect_in_order(tree.num_nodes(), [&](Index n,
                                                                          std::vector<TreeViolation>& o) {
    const SplitNode& s = tree.node(n);
    if (s.split != SplitCode::x && s.split != SplitCode::y) return;
    if (s.child <= n || s.child + 1 >= tree.num_nodes()) {
      o.push_back({TreeViolationKind::structure, n, s.child, 0.0});
      return;
    }
    const SplitNode& a = tree.node(s.child);
    const SplitNode& b = tree.node(s.child + 1);
    const bool x = s.split == SplitCode::x;
    const bool ok = a.parent == n && b.parent == n && a.x0 == s.x0 && a.y0 == s.y0 &&
                    a.lx == s.lx + (x ? 1 : 0) && a.ly == s.ly + (x ? 0 : 1) && b.lx == a.lx &&
                    b.ly == a.ly &&
                    (x ? (b.x0 == s.x0 + w_of(a) && b.y0 == s.y0)
                       : (b.y0 == s.y0 + h_of(a) && b.x0 == s.x0));
    if (!ok) o.push_back({TreeViolationKind::structure, n, s.child, 0.0});
  });
  const bool verified = links_verified(tree, out.empty());
  const double half_min = 0.5 * options.min_spacing * (1.0 - 1e-12);
  std::vector<TreeViolation> leaves = collect_in_order(tree.num_nodes(), [&](Index n,
                                                                             std::vector<TreeViolation>& o) {
    if (!tree.is_leaf(n)) return;
    // One search object and list per call: cheap next to the searches, and thread-local.
    thread_local std::vector<Index> found;
    const CheckSearch search(tree, verified);
    auto add = [&](TreeViolationKind k, Index leaf, Index other, double value) {
      o.push_back({k, leaf, other, value});
    };
    const SplitNode& s = tree.node(n);
    const std::int64_t w = w_of(s), h = h_of(s);
    const std::int64_t x0 = s.x0, y0 = s.y0, x1 = x0 + w, y1 = y0 + h;
    if (std::abs(s.lx - s.ly) > D)
      add(TreeViolationKind::aspect_ratio, n, kNoNode, std::ldexp(1.0, std::abs(s.lx - s.ly)));
    if (std::min(tree.width(n), tree.height(n)) < half_min)
      add(TreeViolationKind::min_spacing, n, kNoNode, std::min(tree.width(n), tree.height(n)));
    // Faces: right, top, left, bottom. Count leaves sharing a piece of positive length, and
    // check their size across the face. The leaves across a face also hold its two quarter-point
    // places of Figure 4.8 (a leaf holding such a point cannot reach into this one), so only the
    // four diagonal places need a point location.
    static constexpr int face_places[4][2] = {{0, 11}, {2, 3}, {5, 6}, {8, 9}};
    std::array<Index, 12> nb;
    nb.fill(kNoNode);
    for (int f = 0; f < 4; ++f) {
      found.clear();
      const bool vertical = f == 0 || f == 2;
      const std::int64_t fx = f == 0 ? x1 : x0, fy = f == 1 ? y1 : y0;
      if (vertical)
        search.leaves_meeting(n, fx, y0, fx, y1, found);
      else
        search.leaves_meeting(n, x0, fy, x1, fy, found);
      Index count = 0;
      for (const Index m : found) {
        if (m == n) continue;
        const SplitNode& t = tree.node(m);
        const std::int64_t tx0 = t.x0, ty0 = t.y0, tx1 = tx0 + w_of(t), ty1 = ty0 + h_of(t);
        const bool across = vertical ? (f == 0 ? tx0 == x1 : tx1 == x0) && ty0 < y1 && ty1 > y0
                                     : (f == 1 ? ty0 == y1 : ty1 == y0) && tx0 < x1 && tx1 > x0;
        if (!across) continue;
        ++count;
        for (const int k : face_places[f]) {
          const auto p = neighbour_point(s, k);
          const bool holds = vertical ? ty0 <= p[1] && p[1] < ty1 : tx0 <= p[0] && p[0] < tx1;
          if (holds) nb[k] = m;
        }
        if (options.anisotropic_gradation) {
          const std::int64_t mine = vertical ? w : h, theirs = vertical ? w_of(t) : h_of(t);
          if (4 * theirs <= mine)
            add(TreeViolationKind::anisotropic_gradation, n, m,
                static_cast<double>(mine) / static_cast<double>(theirs));
        }
      }
      if (count > 2) add(TreeViolationKind::face_neighbours, n, kNoNode, static_cast<double>(count));
    }
    for (const int k : {1, 4, 7, 10}) {
      const auto p = neighbour_point(s, k);
      nb[k] = search.locate(n, p[0], p[1]);
    }
    if (options.corner_gradation) {
      for (int k : {1, 4, 7, 10}) {
        if (nb[k] == kNoNode) continue;
        const SplitNode& t = tree.node(nb[k]);
        if (4 * w_of(t) <= w || 4 * h_of(t) <= h)
          add(TreeViolationKind::corner_gradation, n, nb[k],
              std::max(static_cast<double>(w) / static_cast<double>(w_of(t)),
                       static_cast<double>(h) / static_cast<double>(h_of(t))));
      }
    }
    if (options.cross_cell_gradation) {
      static constexpr int pairs[4][2] = {{0, 5}, {11, 6}, {3, 8}, {2, 9}};
      for (const auto& p : pairs) {
        if (nb[p[0]] == kNoNode || nb[p[1]] == kNoNode) continue;
        const SplitNode& a = tree.node(nb[p[0]]);
        const SplitNode& b = tree.node(nb[p[1]]);
        const std::int64_t wmin = std::min(w_of(a), w_of(b)), wmax = std::max(w_of(a), w_of(b));
        const std::int64_t hmin = std::min(h_of(a), h_of(b)), hmax = std::max(h_of(a), h_of(b));
        if ((4 * wmin <= wmax && w > wmin) || (4 * hmin <= hmax && h > hmin))
          add(TreeViolationKind::cross_cell_gradation, n, nb[p[0]],
              std::max(static_cast<double>(wmax) / static_cast<double>(wmin),
                       static_cast<double>(hmax) / static_cast<double>(hmin)));
      }
    }
  });
  out.insert(out.end(), leaves.begin(), leaves.end());
  return out;
}

std::vector<TreeViolation> check_metric_conformity(const SplitTree& tree,
                                                   std::span<const MetricSource> sources,
                                                   const SplitTreeOptions& options, double tol) {
  // Boxes in tree units, converted exactly as refine_to_metric does, so that "touches" is decided
  // identically for extents that end on a voxel side.
  std::vector<Box> boxes;
  boxes.reserve(sources.size());
  for (const MetricSource& s : sources) boxes.push_back({tree.to_units(s.extent.lo), tree.to_units(s.extent.hi)});
  const BoxTree index(boxes);
  return collect_in_order(tree.num_nodes(), [&](Index n, std::vector<TreeViolation>& out) {
    if (!tree.is_leaf(n)) return;
    const SplitNode& s = tree.node(n);
    const Box cell{{static_cast<double>(s.x0), static_cast<double>(s.y0)},
                   {static_cast<double>(s.x0 + w_of(s)), static_cast<double>(s.y0 + h_of(s))}};
    const double w = tree.width(n), h = tree.height(n);
    const bool x_exempt = 0.5 * w < options.min_spacing;
    const bool y_exempt = 0.5 * h < options.min_spacing;
    index.query(cell, [&](Index k) {
      const double dx = metric_length(sources[k].m, {w, 0.0});
      const double dy = metric_length(sources[k].m, {0.0, h});
      if (!x_exempt && dx > 1.0 + tol) out.push_back({TreeViolationKind::metric, n, k, dx});
      if (!y_exempt && dy > 1.0 + tol) out.push_back({TreeViolationKind::metric, n, k, dy});
    });
  });
}

}  // namespace hymesh
