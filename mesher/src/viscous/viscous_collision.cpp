// Collision avoidance: test vectors against the geometry (thesis Figures 5.5-5.7), then exact
// checks of the outer fronts of all stacks against each other until none touches another.
#include <algorithm>
#include <stdexcept>

#include "hymesh/predicates.hpp"
#include "hymesh/segment_tree.hpp"
#include "viscous_detail.hpp"

namespace hymesh::viscous_detail {

namespace {

struct GeometrySegments {
  std::vector<Segment> segments;
  std::vector<Index> loop;
  std::vector<Index> index;  // segment index within its loop
};

GeometrySegments all_geometry_segments(const Geometry& geometry) {
  GeometrySegments g;
  for (Index li = 0; li < static_cast<Index>(geometry.loops.size()); ++li) {
    const auto& pts = geometry.loops[li].points;
    const Index n = static_cast<Index>(pts.size());
    for (Index i = 0; i < n; ++i) {
      g.segments.push_back({pts[i], pts[(i + 1) % n]});
      g.loop.push_back(li);
      g.index.push_back(i);
    }
  }
  return g;
}

// A node of the fronts or the geometry, the same in every round of the front checks (final node
// ids shift whenever a stack's layer count changes): wall nodes keep their ids, level k >= 1 of
// stack s is (number of wall nodes) + s (L + 1) + k with L the most layers a stack may have, and
// the nodes of loops without layers come after all of those. 64 bits: 10^6 stacks of 1000 layers.
using NodeKey = std::int64_t;

// True when closed segments (a0, a1) and (b0, b1), whose node ids are given, meet anywhere other
// than at the nodes they share: shared nodes are where neighbouring front edges are meant to meet.
bool segments_conflict(Vec2 a0, Vec2 a1, NodeKey ia0, NodeKey ia1, Vec2 b0, Vec2 b1, NodeKey ib0,
                       NodeKey ib1) {
  const bool s00 = ia0 == ib0, s01 = ia0 == ib1, s10 = ia1 == ib0, s11 = ia1 == ib1;
  const int shared = int(s00) + int(s01) + int(s10) + int(s11);
  if (shared >= 2) return false;  // the same edge
  if (shared == 0) return segments_intersect(a0, a1, b0, b1);
  // One shared node: the two edges meet elsewhere only if they overlap along a common line.
  const Vec2 c = (s00 || s01) ? a0 : a1;
  const Vec2 pa = (s00 || s01) ? a1 : a0;
  const Vec2 pb = (s00 || s10) ? b1 : b0;
  return orient2d(c, pa, pb) == 0 && dot(pa - c, pb - c) > 0.0;
}

}  // namespace

SegmentTree geometry_segment_tree(const Geometry& geometry) {
  return SegmentTree(all_geometry_segments(geometry).segments);
}

void reduce_by_test_vectors(Plan& plan, const Geometry& geometry, const SegmentTree& tree,
                            const ViscousOptions& options) {
  const GeometrySegments g = all_geometry_segments(geometry);
  const Index ns = plan.num_stacks();
  Index reduced_stacks = 0;
#pragma omp parallel for schedule(static) reduction(+ : reduced_stacks)
  for (Index s = 0; s < ns; ++s) {
    if (plan.wanted[s] == 0) continue;
    const Index loop = plan.bodies[plan.body[s]].loop;
    const Index n = static_cast<Index>(geometry.loops[loop].points.size());
    const Index i = plan.loop_point[s];
    const Index before = (i + n - 1) % n;
    bool reduced = false;
    while (plan.wanted[s] > 0) {
      const double h = plan.height(s, plan.wanted[s]);
      const Segment test{plan.base[s], plan.base[s] + options.test_vector_factor * h * plan.dir[s]};
      const bool clear = tree.visit_near(test, [&](Index item) {
        // The two segments at the base touch the vector at its start by construction.
        if (g.loop[item] == loop && (g.index[item] == i || g.index[item] == before)) return true;
        const Segment& q = g.segments[item];
        return !segments_intersect(test.a, test.b, q.a, q.b);
      });
      if (clear) break;
      plan.wanted[s] = plan.layers_within(s, h / options.reduction);
      reduced = true;
    }
    reduced_stacks += reduced ? 1 : 0;
  }
  plan.stats.reduced_by_geometry += reduced_stacks;
}

namespace {

// The rounds of resolve_front_conflicts and what they keep from one round to the next.
//
// Items [0, num_bare) are geometry (one tree, built once), items from num_bare on are the
// current round's front edges. The front edges are indexed by two trees: `base_tree_` holds the
// first round's edges, and `delta_tree_` (rebuilt each round, small) the current edges at stacks
// that changed since then. A first-round edge between unchanged stacks is still an edge, in the
// same walk order, so base item j maps to the current edge base_to_current_[j] (-1: gone).
// Rebuilding one tree over all 10^5 front edges every round cost more than all the queries.
// Rounds after the first re-query only the edges at stacks whose layers changed: two edges that
// both stayed in place were already found clear of each other.
class FrontChecks {
public:
  FrontChecks(Plan& plan, const Geometry& geometry, const SegmentTree& geometry_tree,
              const ViscousOptions& options)
      : plan_(plan), geometry_tree_(geometry_tree), options_(options), ns_(plan.num_stacks()),
        levels_(NodeKey(plan.levels())), stack_keys_(plan.num_wall_nodes), dirty_(ns_, 1),
        changed_(ns_, 0) {
    add_geometry(geometry);
    if (geometry_tree.size() != num_bare_)
      throw std::logic_error("viscous front checks: the geometry tree is not this geometry's");
    segs_ = bare_;
    ids_ = bare_ids_;
    owner_stack_.assign(bare_.size(), -1);
    owner_strip_.assign(bare_.size(), -1);
  }

  // One round: settles the plan, checks its fronts and shortens what conflicts. False when
  // nothing had to be shortened (the fronts are clear).
  bool run_round(int round) {
    settle(plan_);
    plan_.stats.front_iterations = round + 1;
    mark_dirty(round);
    collect_front_edges();
    index_front_edges(round == 0);
    cut_stack_.assign(static_cast<std::size_t>(plan_.num_stacks()), 0);
    cut_strip_.assign(static_cast<std::size_t>(plan_.num_stacks()), 0);
    any_ = false;
    find_conflicts();
    if (options_.front_clearance > 0.0) check_clearance();
    if (!any_) return false;
    apply_cuts(round);
    return true;
  }

private:
  static constexpr int kMaxRounds = 64;

  NodeKey key(Index s, int level) const {
    return level == 0 ? NodeKey(plan_.wall_node[s]) : stack_keys_ + NodeKey(s) * levels_ + level;
  }

  // All geometry segments take part in the checks, those of layered loops with their wall node
  // keys: a front may meet its own wall only at shared nodes, and an exposed segment (a front
  // edge with the same two keys) is the same edge, not a conflict. `bare_` lists the segments in
  // the order of geometry_segment_tree's items.
  void add_geometry(const Geometry& geometry) {
    NodeKey next_id = stack_keys_ + NodeKey(ns_) * levels_;
    std::vector<Index> first_node(geometry.loops.size(), -1);
    for (const Body& b : plan_.bodies) first_node[b.loop] = b.first_node;
    for (std::size_t li = 0; li < geometry.loops.size(); ++li) {
      const auto& pts = geometry.loops[li].points;
      const Index n = static_cast<Index>(pts.size());
      const NodeKey base = first_node[li] >= 0 ? NodeKey(first_node[li]) : next_id;
      for (Index i = 0; i < n; ++i) {
        bare_.push_back({pts[i], pts[(i + 1) % n]});
        bare_ids_.push_back({base + i, base + (i + 1) % n});
      }
      if (first_node[li] < 0) next_id += n;
    }
    num_bare_ = static_cast<Index>(bare_.size());
  }

  void mark_dirty(int round) {
    if (round > 0) {
      for (Index s = 0; s < ns_; ++s) {
        const Index p = plan_.prev_stack(s);
        dirty_[s] = plan_.stack_layers[s] != last_stack_layers_[s] ||
                    plan_.strip_layers[s] != last_strip_layers_[s] ||
                    plan_.strip_layers[p] != last_strip_layers_[p];
        changed_[s] = changed_[s] || dirty_[s];
      }
    }
    last_stack_layers_ = plan_.stack_layers;
    last_strip_layers_ = plan_.strip_layers;
  }

  // Front edges of all bodies, each with what to shorten if it is in a conflict.
  void collect_front_edges() {
    segs_.resize(num_bare_);
    ids_.resize(num_bare_);
    owner_stack_.resize(num_bare_);
    owner_strip_.resize(num_bare_);
    dirty_edge_.assign(num_bare_, 0);
    changed_edge_.assign(num_bare_, 0);
    edge_stacks_.clear();
    for (Index b = 0; b < static_cast<Index>(plan_.bodies.size()); ++b) {
      const std::vector<FrontNode> front = walk_front(plan_, b);
      const std::size_t m = front.size();
      if (m < 2) continue;
      for (std::size_t j = 0; j < m; ++j) {
        const FrontNode& from = front[(j + m - 1) % m];
        const FrontNode& to = front[j];
        segs_.push_back({plan_.node_at(from.stack, from.level), plan_.node_at(to.stack, to.level)});
        ids_.push_back({key(from.stack, from.level), key(to.stack, to.level)});
        owner_stack_.push_back(to.edge_stack);
        dirty_edge_.push_back(dirty_[from.stack] || dirty_[to.stack] ? 1 : 0);
        changed_edge_.push_back(changed_[from.stack] || changed_[to.stack] ? 1 : 0);
        edge_stacks_.push_back({from.stack, to.stack});
        owner_strip_.push_back(to.edge_strip >= 0 && to.level > 0 ? to.edge_strip : -1);
      }
    }
    count_ = static_cast<Index>(segs_.size());
  }

  void index_front_edges(bool first_round) {
    bool rebase = first_round;
    if (!rebase) {
      // Match the unchanged edges to the base round's, in order. An edge's ends depend only on
      // the layer counts of its two stacks and of the strips beside them, which `changed_`
      // covers, so the unchanged edges are the base's unchanged ones; a mismatch would be a bug
      // and falls back to a fresh base rather than miss a conflict. Base edges left unmatched
      // no longer exist (-1).
      std::fill(base_to_current_.begin(), base_to_current_.end(), -1);
      delta_segs_.clear();
      delta_to_current_.clear();
      std::size_t j = 0;
      for (Index i = num_bare_; i < count_ && !rebase; ++i) {
        if (changed_edge_[i]) {
          delta_segs_.push_back(segs_[i]);
          delta_to_current_.push_back(i);
          continue;
        }
        while (j < base_stacks_.size() &&
               (changed_[base_stacks_[j][0]] || changed_[base_stacks_[j][1]]))
          ++j;
        if (j == base_stacks_.size() || !(base_tree_.segment(Index(j)).a == segs_[i].a) ||
            !(base_tree_.segment(Index(j)).b == segs_[i].b))
          rebase = true;
        else
          base_to_current_[j++] = i;
      }
      if (!rebase) delta_tree_.build(delta_segs_);
    }
    if (rebase) {
      base_stacks_ = edge_stacks_;
      base_to_current_.resize(base_stacks_.size());
      for (std::size_t j = 0; j < base_stacks_.size(); ++j)
        base_to_current_[j] = num_bare_ + static_cast<Index>(j);
      base_tree_.build(std::span<const Segment>(segs_).subspan(num_bare_));
      delta_segs_.clear();
      delta_to_current_.clear();
      delta_tree_.build(delta_segs_);
      std::fill(changed_.begin(), changed_.end(), 0);
    }
  }

  // visit(item) over the three trees, in the current item numbering.
  template <class Visit>
  bool visit_near(const Segment& q, Visit&& visit) const {
    if (!geometry_tree_.visit_near(q, visit)) return false;
    if (!base_tree_.visit_near(q, [&](Index j) {
          return base_to_current_[j] < 0 || visit(base_to_current_[j]);
        }))
      return false;
    return delta_tree_.visit_near(q, [&](Index j) { return visit(delta_to_current_[j]); });
  }

  // Height of what would be shortened for an edge: its stack, or its strip's top; -1 for
  // geometry, which cannot move.
  double owner_height(Index item) const {
    if (owner_stack_[item] >= 0)
      return plan_.height(owner_stack_[item], plan_.stack_layers[owner_stack_[item]]);
    if (owner_strip_[item] >= 0)
      return plan_.height(owner_strip_[item], plan_.strip_layers[owner_strip_[item]]);
    return -1.0;
  }

  void cut(Index item) {
    if (owner_stack_[item] >= 0) cut_stack_[owner_stack_[item]] = 1, any_ = true;
    if (owner_strip_[item] >= 0) cut_strip_[owner_strip_[item]] = 1, any_ = true;
  }

  // Queries in parallel, each thread listing its conflicts; cuts are applied serially.
  // Geometry is validated input: its segments are only checked against front edges, and the
  // queries start from front edges (items from num_bare_ on).
  void find_conflicts() {
    std::vector<std::array<Index, 2>> conflicts;
#pragma omp parallel
    {
      std::vector<std::array<Index, 2>> mine;
#pragma omp for schedule(static) nowait
      for (Index i = num_bare_; i < count_; ++i) {
        if (!dirty_edge_[i]) continue;
        visit_near(segs_[i], [&](Index j) {
          if ((j > i || !dirty_edge_[j]) &&
              segments_conflict(segs_[i].a, segs_[i].b, ids_[i][0], ids_[i][1], segs_[j].a,
                                segs_[j].b, ids_[j][0], ids_[j][1]))
            mine.push_back({i, j});
          return true;
        });
      }
#pragma omp critical
      conflicts.insert(conflicts.end(), mine.begin(), mine.end());
    }
    // Shorten the taller of the two (both when equal): cutting both by the reduction factor at
    // every conflict over-shortens one side, e.g. the two walls of a concave corner.
    for (const auto& [i, j] : conflicts) {
      const double hi = owner_height(i), hj = owner_height(j);
      if (hi >= hj) cut(i);
      if (hj >= hi) cut(j);
    }
  }

  // Room for stitching: the extension of each stack beyond its top must not reach any front.
  // hit[s]: the first front edge the extension of stack s meets, or -1.
  void check_clearance() {
    std::vector<Index> hit(ns_, -1);
#pragma omp parallel for schedule(static)
    for (Index s = 0; s < ns_; ++s) {
      const int n = plan_.stack_layers[s];
      // A spacing rule, not validity: later rounds re-check moved stacks only.
      if (n == 0 || !dirty_[s]) continue;
      const Vec2 top = plan_.node_at(s, n);
      const NodeKey top_id = key(s, n);
      const Segment ext{top, top + options_.front_clearance * plan_.height(s, n) * plan_.dir[s]};
      visit_near(ext, [&](Index j) {
        if (ids_[j][0] == top_id || ids_[j][1] == top_id) return true;
        if (!segments_intersect(ext.a, ext.b, segs_[j].a, segs_[j].b)) return true;
        hit[s] = j;
        return false;
      });
    }
    for (Index s = 0; s < ns_; ++s) {
      if (hit[s] < 0) continue;
      const double h = plan_.height(s, plan_.stack_layers[s]);
      const double other = owner_height(hit[s]);
      if (h >= other) cut_stack_[s] = 1, any_ = true;
      if (other >= h) cut(hit[s]);
    }
  }

  // Divide the offending heights by the reduction factor; after many rounds (a pathological
  // tangle) drop them outright so the loop always ends.
  void apply_cuts(int round) {
    const bool drastic = round >= kMaxRounds;
    for (Index s = 0; s < plan_.num_stacks(); ++s) {
      if (cut_stack_[s]) {
        const double h = plan_.height(s, plan_.stack_layers[s]) / options_.reduction;
        plan_.wanted[s] = drastic ? 0 : std::min(plan_.wanted[s], plan_.layers_within(s, h));
        ++plan_.stats.reduced_by_fronts;
      }
      if (cut_strip_[s]) {
        const double h = plan_.height(s, plan_.strip_layers[s]) / options_.reduction;
        plan_.strip_cap[s] = drastic ? 0 : std::min(plan_.strip_cap[s], plan_.layers_within(s, h));
        ++plan_.stats.reduced_by_fronts;
      }
    }
  }

  Plan& plan_;
  const SegmentTree& geometry_tree_;
  const ViscousOptions& options_;
  const Index ns_;
  const NodeKey levels_;      // L + 1
  const NodeKey stack_keys_;  // the wall nodes' keys come first
  std::vector<Segment> bare_;
  std::vector<std::array<NodeKey, 2>> bare_ids_;
  Index num_bare_ = 0, count_ = 0;
  std::vector<Segment> segs_;
  std::vector<std::array<NodeKey, 2>> ids_;
  std::vector<Index> owner_stack_, owner_strip_;
  std::vector<std::uint8_t> dirty_edge_;
  std::vector<std::uint8_t> changed_edge_;         // an end on a stack changed since the base round
  std::vector<std::array<Index, 2>> base_stacks_;  // the stacks at the ends of each base edge
  SegmentTree base_tree_, delta_tree_;
  std::vector<Segment> delta_segs_;
  std::vector<std::array<Index, 2>> edge_stacks_;
  std::vector<Index> base_to_current_, delta_to_current_;
  std::vector<int> last_stack_layers_, last_strip_layers_;
  std::vector<std::uint8_t> dirty_, changed_;
  std::vector<std::uint8_t> cut_stack_, cut_strip_;
  bool any_ = false;
};

}  // namespace

void resolve_front_conflicts(Plan& plan, const Geometry& geometry, const SegmentTree& geometry_tree,
                             const ViscousOptions& options) {
  FrontChecks checks(plan, geometry, geometry_tree, options);
  for (int round = 0; checks.run_round(round); ++round) {
  }
}

}  // namespace hymesh::viscous_detail
