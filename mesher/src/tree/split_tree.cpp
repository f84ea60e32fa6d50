#include "hymesh/split_tree.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <initializer_list>

#include <fmt/format.h>

#include "hymesh/error.hpp"
#include "split_tree_units.hpp"

namespace hymesh {

using detail::contains_units;
using detail::h_of;
using detail::step_down;
using detail::w_of;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

void check_aspect_ratio_limit(double limit, const std::string& where) {
  if (!(limit >= 1.0 && limit <= kMaxAspectRatioLimit))
    throw InputError(where, fmt::format("'aspect_ratio_limit' must be between 1 and {}, got {}",
                                        kMaxAspectRatioLimit, limit));
}

int max_level_difference(const SplitTreeOptions& options) {
  check_aspect_ratio_limit(options.aspect_ratio_limit, "mesh options");
  return std::min(7, static_cast<int>(std::floor(std::log2(options.aspect_ratio_limit) + 1e-9)));
}

SplitTree::SplitTree(const Box& domain) {
  if (domain.empty() || !std::isfinite(domain.width()) || !std::isfinite(domain.height()))
    throw InputError("split tree", "the root box is empty or not finite");
  const double side = std::max(domain.width(), domain.height());
  if (!(side > 0.0)) throw InputError("split tree", "the root box has zero size");
  root_ = {domain.lo, {domain.lo.x + side, domain.lo.y + side}};
  unit_ = side / static_cast<double>(std::int64_t{1} << kTreeBits);
  nodes_.push_back(SplitNode{});
}

Box SplitTree::box(Index n) const {
  const SplitNode& s = nodes_[n];
  return {to_world(s.x0, s.y0),
          to_world(static_cast<double>(s.x0 + w_of(s)), static_cast<double>(s.y0 + h_of(s)))};
}

Index SplitTree::split(Index n, SplitCode axis) {
  SplitNode s = nodes_[n];
  if (s.split != SplitCode::none) return kNoNode;
  const bool along_x = axis == SplitCode::x;
  if ((along_x ? s.lx : s.ly) >= kMaxTreeLevel) return kNoNode;
  const Index c = static_cast<Index>(nodes_.size());
  SplitNode a;
  a.parent = n;
  a.x0 = s.x0;
  a.y0 = s.y0;
  a.lx = static_cast<std::uint8_t>(s.lx + (along_x ? 1 : 0));
  a.ly = static_cast<std::uint8_t>(s.ly + (along_x ? 0 : 1));
  SplitNode b = a;
  if (along_x)
    b.x0 = static_cast<std::uint32_t>(s.x0 + w_of(s) / 2);
  else
    b.y0 = static_cast<std::uint32_t>(s.y0 + h_of(s) / 2);
  nodes_.push_back(a);
  nodes_.push_back(b);
  nodes_[n].split = axis;
  nodes_[n].child = c;
  ++num_leaves_;
  return c;
}

Index SplitTree::locate_units(std::int64_t X, std::int64_t Y, Index start) const {
  const std::int64_t side = std::int64_t{1} << kTreeBits;
  if (X < 0 || Y < 0 || X >= side || Y >= side) return kNoNode;
  Index n = start;
  while (!contains_units(nodes_[n], X, Y)) n = nodes_[n].parent;
  for (;;) {
    // The two plain splits inline: this loop is most of the constraint pass.
    const SplitNode& s = nodes_[n];
    if (s.split == SplitCode::x)
      n = X >= s.x0 + w_of(s) / 2 ? s.child + 1 : s.child;
    else if (s.split == SplitCode::y)
      n = Y >= s.y0 + h_of(s) / 2 ? s.child + 1 : s.child;
    else if (s.split == SplitCode::none)
      return n;
    else if ((n = step_down(nodes_, n, X, Y)) == kNoNode)
      return kNoNode;
  }
}

Index SplitTree::locate(Vec2 p) const {
  const Vec2 u = to_units(p);
  const double side = static_cast<double>(std::int64_t{1} << kTreeBits);
  if (!(u.x >= 0.0 && u.y >= 0.0 && u.x < side && u.y < side)) return kNoNode;
  return locate_units(static_cast<std::int64_t>(u.x), static_cast<std::int64_t>(u.y), 0);
}

std::array<std::int64_t, 2> neighbour_point(const SplitNode& n, int k) {
  const std::int64_t x0 = n.x0, y0 = n.y0, w = w_of(n), h = h_of(n);
  const std::int64_t x1 = x0 + w, y1 = y0 + h;
  switch (k) {
    case 0: return {x1, y0 + 3 * h / 4};
    case 1: return {x1, y1};
    case 2: return {x0 + 3 * w / 4, y1};
    case 3: return {x0 + w / 4, y1};
    case 4: return {x0 - 1, y1};
    case 5: return {x0 - 1, y0 + 3 * h / 4};
    case 6: return {x0 - 1, y0 + h / 4};
    case 7: return {x0 - 1, y0 - 1};
    case 8: return {x0 + w / 4, y0 - 1};
    case 9: return {x0 + 3 * w / 4, y0 - 1};
    case 10: return {x1, y0 - 1};
    default: return {x1, y0 + h / 4};
  }
}

std::array<Index, 12> SplitTree::neighbours(Index n) const {
  // Consecutive places are adjacent, so each search starts from the previous place's leaf: the
  // climb is short, and zero when one big neighbour covers both places of a face.
  std::array<Index, 12> out;
  Index start = n;
  for (int k = 0; k < 12; ++k) {
    const auto p = neighbour_point(nodes_[n], k);
    out[k] = locate_units(p[0], p[1], start);
    start = out[k] != kNoNode ? out[k] : n;
  }
  return out;
}

std::vector<Index> SplitTree::leaves() const {
  std::vector<Index> out;
  out.reserve(num_leaves_);
  for (Index n = 0; n < num_nodes(); ++n)
    if (is_leaf(n)) out.push_back(n);
  return out;
}

int SplitTree::max_depth() const {
  int d = 0;
  for (const SplitNode& s : nodes_) d = std::max(d, s.lx + s.ly);
  return d;
}

namespace {

// Splits leaf n along `want`, keeping the aspect-ratio limit: when halving `want` would exceed
// it, the other (longer) side is halved first; with limit 1 (D = 0) the children are squared up
// at once (the thesis's "immediately refined in the appropriate cardinal direction").
Index refine_cell(SplitTree& tree, Index n, SplitCode want, int D) {
  const SplitNode s = tree.node(n);
  const int diff_after = want == SplitCode::x ? s.lx + 1 - s.ly : s.ly + 1 - s.lx;
  SplitCode axis = want;
  if (diff_after > D && D >= 1) axis = want == SplitCode::x ? SplitCode::y : SplitCode::x;
  const Index c = tree.split(n, axis);
  if (c == kNoNode) {
    if (axis != want) return tree.split(n, want);
    return kNoNode;
  }
  if (D == 0) {
    const SplitCode other = axis == SplitCode::x ? SplitCode::y : SplitCode::x;
    tree.split(c, other);
    tree.split(c + 1, other);
  }
  return c;
}

struct UnitSource {
  double x0, y0, x1, y1;  // extent, tree units
  double hx, hy;          // allowed x-aligned and y-aligned edge lengths, tree units
};

struct MetricRefiner {
  SplitTree& tree;
  const std::vector<UnitSource>& src;
  double hmin;  // tree units
  double hmax;
  int D;
  Index splits = 0;
  std::vector<Index> buffer;

  // Sources [begin, end) of `buffer` touch node n; hx, hy are their smallest allowed lengths.
  void refine(Index n, std::size_t begin, std::size_t end, double hx, double hy) {
    for (;;) {
      const SplitNode s = tree.node(n);
      if (s.split == SplitCode::x || s.split == SplitCode::y) {
        for (Index c = s.child; c <= s.child + 1; ++c) {
          const SplitNode& cs = tree.node(c);
          const double cx0 = cs.x0, cy0 = cs.y0;
          const double cx1 = cx0 + static_cast<double>(w_of(cs));
          const double cy1 = cy0 + static_cast<double>(h_of(cs));
          const std::size_t cb = buffer.size();
          double chx = std::numeric_limits<double>::infinity(), chy = chx;
          for (std::size_t k = begin; k < end; ++k) {
            const UnitSource& u = src[buffer[k]];
            if (u.x0 <= cx1 && cx0 <= u.x1 && u.y0 <= cy1 && cy0 <= u.y1) {
              buffer.push_back(buffer[k]);
              chx = std::min(chx, u.hx);
              chy = std::min(chy, u.hy);
            }
          }
          refine(c, cb, buffer.size(), chx, chy);
          buffer.resize(cb);
        }
        return;
      }
      if (s.split != SplitCode::none) return;  // removed parts are not refined
      const double w = static_cast<double>(w_of(s)), h = static_cast<double>(h_of(s));
      // Relative slack so that an edge exactly at the target length is accepted.
      const double rx = w > hmax ? 2.0 : (0.5 * w >= hmin ? w / hx : 0.0);
      const double ry = h > hmax ? 2.0 : (0.5 * h >= hmin ? h / hy : 0.0);
      constexpr double slack = 1.0 + 1e-12;
      const bool need_x = rx > slack, need_y = ry > slack;
      if (!need_x && !need_y) return;
      const SplitCode want = need_x && (!need_y || rx >= ry) ? SplitCode::x : SplitCode::y;
      if (refine_cell(tree, n, want, D) == kNoNode) return;
      ++splits;
    }
  }
};

// What the constraints ask of leaf n, given its twelve neighbours: SplitCode::x or ::y, or none.
SplitCode constraint_split(const SplitTree& tree, Index n, const std::array<Index, 12>& nb,
                           const SplitTreeOptions& o, int D) {
  const SplitNode& s = tree.node(n);
  const std::int64_t w = w_of(s), h = h_of(s);
  if (s.lx - s.ly > D) return SplitCode::y;  // too tall
  if (s.ly - s.lx > D) return SplitCode::x;  // too wide
  auto W = [&](Index k) { return w_of(tree.node(nb[k])); };
  auto H = [&](Index k) { return h_of(tree.node(nb[k])); };
  // Required: at most two neighbours across each face (Figure 4.10): the neighbours' extent
  // along the face at least half of ours.
  for (int k : {0, 11, 5, 6})
    if (nb[k] != kNoNode && 4 * H(k) <= h) return SplitCode::y;
  for (int k : {2, 3, 8, 9})
    if (nb[k] != kNoNode && 4 * W(k) <= w) return SplitCode::x;
  if (o.anisotropic_gradation) {  // Figure 4.13: sizes across the face
    for (int k : {0, 11, 5, 6})
      if (nb[k] != kNoNode && 4 * W(k) <= w) return SplitCode::x;
    for (int k : {2, 3, 8, 9})
      if (nb[k] != kNoNode && 4 * H(k) <= h) return SplitCode::y;
  }
  if (o.corner_gradation) {  // Figure 4.12
    for (int k : {1, 4, 7, 10}) {
      if (nb[k] == kNoNode) continue;
      if (4 * W(k) <= w) return SplitCode::x;
      if (4 * H(k) <= h) return SplitCode::y;
    }
  }
  if (o.cross_cell_gradation) {  // Figure 4.14: no two jumps in a row across the voxel
    static constexpr int pairs[4][2] = {{0, 5}, {11, 6}, {3, 8}, {2, 9}};
    for (const auto& p : pairs) {
      if (nb[p[0]] == kNoNode || nb[p[1]] == kNoNode) continue;
      const std::int64_t wa = W(p[0]), wb = W(p[1]), ha = H(p[0]), hb = H(p[1]);
      if (4 * std::min(wa, wb) <= std::max(wa, wb) && w > std::min(wa, wb)) return SplitCode::x;
      if (4 * std::min(ha, hb) <= std::max(ha, hb) && h > std::min(ha, hb)) return SplitCode::y;
    }
  }
  return SplitCode::none;
}

// Appends the leaves holding a unit point of [fx0, fx1] x [fy0, fy1] (tree units) that pass
// keep(node); keep must fail for every descendant of a node it fails, so that whole subtrees
// are skipped. The search starts at the smallest ancestor of `near` holding the region.
template <class Keep>
void leaves_in_region(const SplitTree& tree, Index near, std::int64_t fx0, std::int64_t fy0,
                      std::int64_t fx1, std::int64_t fy1, Keep&& keep, std::vector<Index>& out) {
  while (near != 0 && !(contains_units(tree.node(near), fx0, fy0) &&
                        contains_units(tree.node(near), fx1, fy1)))
    near = tree.node(near).parent;
  Index stack[2 * (2 * kMaxTreeLevel + 2)];
  int top = 0;
  stack[top++] = near;
  while (top > 0) {
    const Index n = stack[--top];
    const SplitNode& s = tree.node(n);
    if (s.x0 > fx1 || s.x0 + w_of(s) <= fx0 || s.y0 > fy1 || s.y0 + h_of(s) <= fy0) continue;
    if (!keep(s)) continue;
    switch (s.split) {
      case SplitCode::none: out.push_back(n); break;
      case SplitCode::x:
      case SplitCode::y:
        stack[top++] = s.child;
        stack[top++] = s.child + 1;
        break;
      case SplitCode::left_only: stack[top++] = s.child; break;
      case SplitCode::right_only: stack[top++] = s.child + 1; break;
      case SplitCode::childless: break;
    }
  }
}

// The bookkeeping of enforce_constraints.
//
// Work list: every leaf checks its own twelve places (the pull form: the larger voxel splits); a
// split queues the new leaves and the neighbours found, in that order. A flag per node keeps a
// leaf in the queue once, however many of its neighbours split before it is looked at again.
//
// Stale flags: every rule asks a leaf to split because a neighbour is small, so halving voxel n
// along x can only upset a leaf m at least as wide as n (along y: as high): m compares n's new
// width with its own (4 W <= w needs w >= 2 W; cross-cell gradation, w > min, needs w >= W). A
// leaf popped or swept that is not stale would pass its check, so it is skipped: the work
// order, and so the tree, is the one of checking every leaf every time.
//
// Which leaves a split can upset: only leaves touching the voxel can see it from a place. Those
// across a face all hold one of the voxel's quarter points unless it had more than two across
// that face (each leaf's extent along a face is a power of two aligned to it); only then is the
// face searched.
//
// Neighbour lists: the new leaves of a split take their places from the split voxel's list
// (inside it: a descent of one or two steps; outside: the parent's neighbour when it holds the
// place) and keep them until they are checked, repairing a place whose leaf has been split in
// the meantime by a descent from that leaf (leaves only split, so it still holds the place).
// Other leaves use the point-location search of Figure 4.9. A list lives only until its leaf
// is checked; the work list being LIFO, the benchmarks never hold more than a few hundred.
class ConstraintPass {
public:
  ConstraintPass(SplitTree& tree, const SplitTreeOptions& options)
      : tree_(tree), options_(options), D_(max_level_difference(options)) {}

  Index run(int* rounds) {
    for (Index n = 0; n < tree_.num_nodes(); ++n)
      if (tree_.is_leaf(n)) {
        grow(n);
        flags_[n] |= kStale;
        push(n);
      }
    // The first check of every leaf, on the threads (the tree is only read): a leaf that passes
    // in the tree as it is now is not stale, and stays so until a split that may upset it marks
    // it again, exactly as if the work loop had checked it first. Most leaves pass, so the loop
    // below only visits them.
    const Index first_leaves = tree_.num_nodes();
#pragma omp parallel for schedule(dynamic, 4096)
    for (Index n = 0; n < first_leaves; ++n)
      if (tree_.is_leaf(n) &&
          constraint_split(tree_, n, tree_.neighbours(n), options_, D_) == SplitCode::none)
        flags_[n] &= static_cast<std::uint8_t>(~kStale);
    Index splits = 0;
    int round = 0;
    for (;;) {
      ++round;
      while (!work_.empty()) {
        const auto [n, slot] = work_.back();
        work_.pop_back();
        flags_[n] &= static_cast<std::uint8_t>(~kQueued);
        if (!tree_.is_leaf(n) || !(flags_[n] & kStale)) {
          release(slot);
          continue;
        }
        const std::array<Index, 12> nb = neighbours_of(n, slot);
        release(slot);
        const SplitCode want = constraint_split(tree_, n, nb, options_, D_);
        flags_[n] &= static_cast<std::uint8_t>(~kStale);
        if (want == SplitCode::none) continue;
        const SplitNode old = tree_.node(n);
        const Index first_new = tree_.num_nodes();
        if (refine_cell(tree_, n, want, D_) == kNoNode) continue;
        ++splits;
        after_split(n, old, nb, first_new);
      }
      // A split can upset leaves that are not among its twelve neighbours (small leaves along a
      // face): they are stale but not queued. Sweep until a sweep finds nothing.
      for (Index n = 0; n < tree_.num_nodes(); ++n) {
        if (!tree_.is_leaf(n) || !(flags_[n] & kStale)) continue;
        if (constraint_split(tree_, n, tree_.neighbours(n), options_, D_) != SplitCode::none)
          push(n);
        else
          flags_[n] &= static_cast<std::uint8_t>(~kStale);
      }
      if (work_.empty()) break;
    }
    if (rounds) *rounds = round;
    return splits;
  }

private:
  static constexpr std::uint8_t kQueued = 1, kStale = 2;
  using Places = std::array<Index, 12>;

  void grow(Index n) {
    const auto k = static_cast<std::size_t>(n);
    if (k < flags_.size()) return;
    const std::size_t size =
        std::max<std::size_t>(2 * k + 2, static_cast<std::size_t>(tree_.num_nodes()));
    flags_.resize(size, 0);
  }

  // Queues leaf n with its neighbour list (a slot of slots_) if it has one. Only new leaves,
  // never queued before, have lists, so a list is never dropped by the queued test.
  void push(Index n, Index slot = kNoNode) {
    if (flags_[n] & kQueued) return;
    flags_[n] |= kQueued;
    work_.push_back({n, slot});
  }

  // The twelve places of leaf n: from its list when it has one, repaired where a listed leaf has
  // been split since (leaves only split, so the listed voxel still contains the place).
  Places neighbours_of(Index n, Index slot) {
    if (slot == kNoNode) return tree_.neighbours(n);
    Places& e = slots_[slot];
    for (int k = 0; k < 12; ++k)
      if (e[k] != kNoNode && !tree_.is_leaf(e[k])) {
        const auto p = neighbour_point(tree_.node(n), k);
        e[k] = tree_.locate_units(p[0], p[1], e[k]);
      }
    return e;
  }

  Index store(const Places& nb) {
    if (free_slots_.empty()) {
      slots_.push_back(nb);
      return static_cast<Index>(slots_.size()) - 1;
    }
    const Index slot = free_slots_.back();
    free_slots_.pop_back();
    slots_[slot] = nb;
    return slot;
  }

  void release(Index slot) {
    if (slot != kNoNode) free_slots_.push_back(slot);
  }

  // Leaf n, with box `old` and places nb, was split (new nodes from first_new on).
  void after_split(Index n, const SplitNode& old, const Places& nb, Index first_new) {
    const SplitCode axis = tree_.node(n).split;
    const bool x_changed = axis == SplitCode::x || D_ == 0;
    const bool y_changed = axis == SplitCode::y || D_ == 0;
    const std::int64_t w = w_of(old), h = h_of(old);
    const std::int64_t x0 = old.x0, y0 = old.y0, x1 = x0 + w, y1 = y0 + h;
    auto may_upset = [&](const SplitNode& t) {
      return (x_changed && w_of(t) >= w) || (y_changed && h_of(t) >= h);
    };
    for (const Index m : nb)
      if (m != kNoNode && may_upset(tree_.node(m))) flags_[m] |= kStale;
    auto crowded = [&](int a, int b, bool vertical) {
      for (const int k : {a, b}) {
        if (nb[k] == kNoNode) continue;
        const SplitNode& t = tree_.node(nb[k]);
        if (vertical ? 4 * h_of(t) <= h : 4 * w_of(t) <= w) return true;
      }
      return false;
    };
    found_.clear();
    auto search = [&](std::int64_t fx0, std::int64_t fy0, std::int64_t fx1, std::int64_t fy1) {
      leaves_in_region(tree_, n, fx0, fy0, fx1, fy1, may_upset, found_);
    };
    if (crowded(0, 11, true)) search(x1, y0, x1, y1 - 1);
    if (crowded(5, 6, true)) search(x0 - 1, y0, x0 - 1, y1 - 1);
    if (crowded(2, 3, false)) search(x0, y1, x1 - 1, y1);
    if (crowded(8, 9, false)) search(x0, y0 - 1, x1 - 1, y0 - 1);
    for (const Index m : found_) flags_[m] |= kStale;
    for (Index c = first_new; c < tree_.num_nodes(); ++c) {
      if (!tree_.is_leaf(c)) continue;
      grow(c);
      Places e;
      Index prev = c;
      for (int k = 0; k < 12; ++k) {
        const auto p = neighbour_point(tree_.node(c), k);
        if (contains_units(old, p[0], p[1]))
          e[k] = tree_.locate_units(p[0], p[1], n);
        else if (nb[k] != kNoNode && contains_units(tree_.node(nb[k]), p[0], p[1]))
          e[k] = nb[k];
        else
          e[k] = tree_.locate_units(p[0], p[1], prev);
        if (e[k] != kNoNode) prev = e[k];
      }
      flags_[c] |= kStale;
      push(c, store(e));
    }
    for (const Index m : nb)
      if (m != kNoNode) push(m);
  }

  SplitTree& tree_;
  const SplitTreeOptions& options_;
  const int D_;
  std::vector<std::uint8_t> flags_;
  struct Task {
    Index node, slot;
  };
  std::vector<Task> work_;
  std::vector<Places> slots_;
  std::vector<Index> free_slots_, found_;
};

}  // namespace

Index refine_to_metric(SplitTree& tree, std::span<const MetricSource> sources,
                       const SplitTreeOptions& options) {
  const int D = max_level_difference(options);
  if (!(options.min_spacing >= 0.0) || !(options.max_spacing > 0.0))
    throw InputError("mesh options", "min_spacing must be >= 0 and max_spacing > 0");
  std::vector<UnitSource> src;
  src.reserve(sources.size());
  const double u = tree.unit();
  for (std::size_t k = 0; k < sources.size(); ++k) {
    const MetricSource& s = sources[k];
    if (!is_spd(s.m) || s.extent.empty())
      throw InputError(fmt::format("metric source {}", k),
                       "the tensor is not symmetric positive definite or its extent is empty");
    const Vec2 lo = tree.to_units(s.extent.lo), hi = tree.to_units(s.extent.hi);
    src.push_back({lo.x, lo.y, hi.x, hi.y, x_spacing(s.m) / u, y_spacing(s.m) / u});
  }
  MetricRefiner r{tree, src, options.min_spacing / u, options.max_spacing / u, D, 0, {}};
  const double side = static_cast<double>(std::int64_t{1} << kTreeBits);
  double hx = std::numeric_limits<double>::infinity(), hy = hx;
  for (std::size_t k = 0; k < src.size(); ++k) {
    const UnitSource& s = src[k];
    if (s.x0 <= side && 0.0 <= s.x1 && s.y0 <= side && 0.0 <= s.y1) {
      r.buffer.push_back(static_cast<Index>(k));
      hx = std::min(hx, s.hx);
      hy = std::min(hy, s.hy);
    }
  }
  r.refine(0, 0, r.buffer.size(), hx, hy);
  return r.splits;
}

Index enforce_constraints(SplitTree& tree, const SplitTreeOptions& options, int* rounds) {
  return ConstraintPass(tree, options).run(rounds);
}

SplitTreeStats tree_stats(const SplitTree& tree) {
  SplitTreeStats st;
  st.leaves = tree.num_leaves();
  st.nodes = tree.num_nodes();
  st.min_leaf_size = std::numeric_limits<double>::infinity();
  for (Index n = 0; n < tree.num_nodes(); ++n) {
    const SplitNode& s = tree.node(n);
    st.max_depth = std::max(st.max_depth, s.lx + s.ly);
    if (!tree.is_leaf(n)) continue;
    st.max_level_x = std::max<int>(st.max_level_x, s.lx);
    st.max_level_y = std::max<int>(st.max_level_y, s.ly);
    st.min_leaf_size = std::min({st.min_leaf_size, tree.width(n), tree.height(n)});
    const int k = std::abs(s.lx - s.ly);
    ++st.leaves_by_aspect[std::min(k, 7)];
  }
  st.memory_bytes = tree.memory_bytes();
  return st;
}

SplitTree build_split_tree(const Box& domain, std::span<const MetricSource> sources,
                           const SplitTreeOptions& options, SplitTreeStats* stats) {
  SplitTree tree(domain);
  const auto t0 = Clock::now();
  const Index metric_splits = refine_to_metric(tree, sources, options);
  const double t_metric = seconds_since(t0);
  const auto t1 = Clock::now();
  int rounds = 0;
  const Index constraint_splits = enforce_constraints(tree, options, &rounds);
  const double t_constraints = seconds_since(t1);
  if (stats) {
    *stats = tree_stats(tree);
    stats->metric_splits = metric_splits;
    stats->constraint_splits = constraint_splits;
    stats->constraint_rounds = rounds;
    stats->metric_seconds = t_metric;
    stats->constraint_seconds = t_constraints;
  }
  return tree;
}

}  // namespace hymesh
