#include "hymesh/split_tree.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

#include "hymesh/box_tree.hpp"
#include "hymesh/error.hpp"

namespace hymesh {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::int64_t w_of(const SplitNode& n) { return std::int64_t{1} << (kTreeBits - n.lx); }
std::int64_t h_of(const SplitNode& n) { return std::int64_t{1} << (kTreeBits - n.ly); }

bool contains_units(const SplitNode& n, std::int64_t X, std::int64_t Y) {
  return X >= n.x0 && X < n.x0 + w_of(n) && Y >= n.y0 && Y < n.y0 + h_of(n);
}

// One step down toward (X, Y); kNoNode when the way is removed, or n itself for a leaf.
Index step_down(std::span<const SplitNode> nodes, Index n, std::int64_t X, std::int64_t Y) {
  const SplitNode& s = nodes[n];
  switch (s.split) {
    case SplitCode::none: return n;
    case SplitCode::x: return X >= s.x0 + w_of(s) / 2 ? s.child + 1 : s.child;
    case SplitCode::y: return Y >= s.y0 + h_of(s) / 2 ? s.child + 1 : s.child;
    case SplitCode::left_only:
    case SplitCode::right_only: {
      const bool upper = s.axis == 1 ? X >= s.x0 + w_of(s) / 2 : Y >= s.y0 + h_of(s) / 2;
      const bool kept_upper = s.split == SplitCode::right_only;
      if (upper != kept_upper) return kNoNode;
      return kept_upper ? s.child + 1 : s.child;
    }
    case SplitCode::childless: return kNoNode;
  }
  return kNoNode;
}

}  // namespace

int max_level_difference(const SplitTreeOptions& options) {
  if (!(options.aspect_ratio_limit >= 1.0))
    throw InputError("mesh options", fmt::format("aspect_ratio_limit must be at least 1, got {}",
                                                 options.aspect_ratio_limit));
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
    const Index next = step_down(nodes_, n, X, Y);
    if (next == n || next == kNoNode) return next;
    n = next;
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
  const int D = max_level_difference(options);
  Index splits = 0;
  // Every leaf checks its own twelve places (the pull form: the larger voxel splits); a split
  // queues the new leaves and the neighbours found. A flag per node keeps a leaf in the queue
  // once, however many of its neighbours split before it is looked at again.
  std::vector<Index> work;
  std::vector<std::uint8_t> queued(static_cast<std::size_t>(tree.num_nodes()), 0);
  auto push = [&](Index n) {
    if (static_cast<std::size_t>(n) >= queued.size()) queued.resize(2 * static_cast<std::size_t>(n) + 2, 0);
    if (queued[n]) return;
    queued[n] = 1;
    work.push_back(n);
  };
  for (Index n = 0; n < tree.num_nodes(); ++n)
    if (tree.is_leaf(n)) push(n);
  int round = 0;
  for (;;) {
    ++round;
    while (!work.empty()) {
      const Index n = work.back();
      work.pop_back();
      queued[n] = 0;
      if (!tree.is_leaf(n)) continue;
      const std::array<Index, 12> nb = tree.neighbours(n);
      const SplitCode want = constraint_split(tree, n, nb, options, D);
      if (want == SplitCode::none) continue;
      const Index before = tree.num_nodes();
      if (refine_cell(tree, n, want, D) == kNoNode) continue;
      ++splits;
      for (Index c = before; c < tree.num_nodes(); ++c)
        if (tree.is_leaf(c)) push(c);
      for (const Index m : nb)
        if (m != kNoNode) push(m);
    }
    // A split can upset leaves that are not among its twelve neighbours (small leaves along a
    // face): sweep every leaf until a sweep finds nothing.
    for (Index n = 0; n < tree.num_nodes(); ++n)
      if (tree.is_leaf(n) &&
          constraint_split(tree, n, tree.neighbours(n), options, D) != SplitCode::none)
        push(n);
    if (work.empty()) break;
  }
  if (rounds) *rounds = round;
  return splits;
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

// ---------------------------------------------------------------------------------------------
// Checker: independent neighbour search (descent from the root) and range counting.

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

Index locate_from_root(const SplitTree& tree, std::int64_t X, std::int64_t Y) {
  const std::int64_t side = std::int64_t{1} << kTreeBits;
  if (X < 0 || Y < 0 || X >= side || Y >= side) return kNoNode;
  Index n = 0;
  for (;;) {
    const Index next = step_down(tree.nodes(), n, X, Y);
    if (next == n || next == kNoNode) return next;
    n = next;
  }
}

// Leaves whose closed box meets the closed box [x0, x1] x [y0, y1] (tree units).
void leaves_meeting(const SplitTree& tree, Index n, std::int64_t x0, std::int64_t y0,
                    std::int64_t x1, std::int64_t y1, std::vector<Index>& out) {
  const SplitNode& s = tree.node(n);
  if (s.x0 > x1 || s.x0 + w_of(s) < x0 || s.y0 > y1 || s.y0 + h_of(s) < y0) return;
  switch (s.split) {
    case SplitCode::none: out.push_back(n); return;
    case SplitCode::x:
    case SplitCode::y:
      leaves_meeting(tree, s.child, x0, y0, x1, y1, out);
      leaves_meeting(tree, s.child + 1, x0, y0, x1, y1, out);
      return;
    case SplitCode::left_only: leaves_meeting(tree, s.child, x0, y0, x1, y1, out); return;
    case SplitCode::right_only: leaves_meeting(tree, s.child + 1, x0, y0, x1, y1, out); return;
    case SplitCode::childless: return;
  }
}

}  // namespace

std::vector<TreeViolation> check_split_tree(const SplitTree& tree,
                                            const SplitTreeOptions& options) {
  const int D = max_level_difference(options);
  std::vector<TreeViolation> out;
  auto add = [&](TreeViolationKind k, Index leaf, Index other, double value) {
    out.push_back({k, leaf, other, value});
  };
  // Structure: each split node's children are its two halves and point back to it.
  for (Index n = 0; n < tree.num_nodes(); ++n) {
    const SplitNode& s = tree.node(n);
    if (s.split != SplitCode::x && s.split != SplitCode::y) continue;
    if (s.child <= n || s.child + 1 >= tree.num_nodes()) {
      add(TreeViolationKind::structure, n, s.child, 0.0);
      continue;
    }
    const SplitNode& a = tree.node(s.child);
    const SplitNode& b = tree.node(s.child + 1);
    const bool x = s.split == SplitCode::x;
    const bool ok = a.parent == n && b.parent == n && a.x0 == s.x0 && a.y0 == s.y0 &&
                    a.lx == s.lx + (x ? 1 : 0) && a.ly == s.ly + (x ? 0 : 1) && b.lx == a.lx &&
                    b.ly == a.ly &&
                    (x ? (b.x0 == s.x0 + w_of(a) && b.y0 == s.y0)
                       : (b.y0 == s.y0 + h_of(a) && b.x0 == s.x0));
    if (!ok) add(TreeViolationKind::structure, n, s.child, 0.0);
  }
  std::vector<Index> found;
  const double half_min = 0.5 * options.min_spacing * (1.0 - 1e-12);
  for (Index n = 0; n < tree.num_nodes(); ++n) {
    if (!tree.is_leaf(n)) continue;
    const SplitNode& s = tree.node(n);
    const std::int64_t w = w_of(s), h = h_of(s);
    const std::int64_t x0 = s.x0, y0 = s.y0, x1 = x0 + w, y1 = y0 + h;
    if (std::abs(s.lx - s.ly) > D)
      add(TreeViolationKind::aspect_ratio, n, kNoNode, std::ldexp(1.0, std::abs(s.lx - s.ly)));
    if (std::min(tree.width(n), tree.height(n)) < half_min)
      add(TreeViolationKind::min_spacing, n, kNoNode, std::min(tree.width(n), tree.height(n)));
    // Faces: right, top, left, bottom. Count leaves sharing a piece of positive length, and
    // check their size across the face.
    for (int f = 0; f < 4; ++f) {
      found.clear();
      const bool vertical = f == 0 || f == 2;
      const std::int64_t fx = f == 0 ? x1 : x0, fy = f == 1 ? y1 : y0;
      if (vertical)
        leaves_meeting(tree, 0, fx, y0, fx, y1, found);
      else
        leaves_meeting(tree, 0, x0, fy, x1, fy, found);
      Index count = 0;
      for (const Index m : found) {
        if (m == n) continue;
        const SplitNode& t = tree.node(m);
        const std::int64_t tx0 = t.x0, ty0 = t.y0, tx1 = tx0 + w_of(t), ty1 = ty0 + h_of(t);
        const bool across = vertical ? (f == 0 ? tx0 == x1 : tx1 == x0) && ty0 < y1 && ty1 > y0
                                     : (f == 1 ? ty0 == y1 : ty1 == y0) && tx0 < x1 && tx1 > x0;
        if (!across) continue;
        ++count;
        if (options.anisotropic_gradation) {
          const std::int64_t mine = vertical ? w : h, theirs = vertical ? w_of(t) : h_of(t);
          if (4 * theirs <= mine)
            add(TreeViolationKind::anisotropic_gradation, n, m,
                static_cast<double>(mine) / static_cast<double>(theirs));
        }
      }
      if (count > 2) add(TreeViolationKind::face_neighbours, n, kNoNode, static_cast<double>(count));
    }
    std::array<Index, 12> nb;
    for (int k = 0; k < 12; ++k) {
      const auto p = neighbour_point(s, k);
      nb[k] = locate_from_root(tree, p[0], p[1]);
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
  }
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
  std::vector<TreeViolation> out;
  for (Index n = 0; n < tree.num_nodes(); ++n) {
    if (!tree.is_leaf(n)) continue;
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
  }
  return out;
}

}  // namespace hymesh
