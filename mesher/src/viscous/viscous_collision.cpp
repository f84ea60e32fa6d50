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

void resolve_front_conflicts(Plan& plan, const Geometry& geometry, const SegmentTree& geometry_tree,
                             const ViscousOptions& options) {
  const Index ns = plan.num_stacks();
  const NodeKey levels = NodeKey(plan.levels());  // L + 1
  const NodeKey stack_keys = plan.num_wall_nodes;
  auto key = [&](Index s, int level) -> NodeKey {
    return level == 0 ? NodeKey(plan.wall_node[s]) : stack_keys + NodeKey(s) * levels + level;
  };

  // All geometry segments take part in the checks, those of layered loops with their wall node
  // keys: a front may meet its own wall only at shared nodes, and an exposed segment (a front
  // edge with the same two keys) is the same edge, not a conflict.
  std::vector<Segment> bare;
  std::vector<std::array<NodeKey, 2>> bare_ids;
  {
    NodeKey next_id = stack_keys + NodeKey(ns) * levels;
    std::vector<Index> first_node(geometry.loops.size(), -1);
    for (const Body& b : plan.bodies) first_node[b.loop] = b.first_node;
    for (std::size_t li = 0; li < geometry.loops.size(); ++li) {
      const auto& pts = geometry.loops[li].points;
      const Index n = static_cast<Index>(pts.size());
      const NodeKey base = first_node[li] >= 0 ? NodeKey(first_node[li]) : next_id;
      for (Index i = 0; i < n; ++i) {
        bare.push_back({pts[i], pts[(i + 1) % n]});
        bare_ids.push_back({base + i, base + (i + 1) % n});
      }
      if (first_node[li] < 0) next_id += n;
    }
  }

  // Items [0, num_bare) are geometry (one tree, built once), items from num_bare on are the
  // current round's front edges. The front edges are indexed by two trees: `base_tree` holds the
  // first round's edges, and `delta_tree` (rebuilt each round, small) the current edges at stacks
  // that changed since then. A first-round edge between unchanged stacks is still an edge, in the
  // same walk order, so base item j maps to the current edge base_to_current[j] (-1: gone).
  // Rebuilding one tree over all 10^5 front edges every round cost more than all the queries.
  // `bare` lists the segments in the order of geometry_segment_tree's items.
  const Index num_bare = static_cast<Index>(bare.size());
  if (geometry_tree.size() != num_bare)
    throw std::logic_error("viscous front checks: the geometry tree is not this geometry's");
  std::vector<Segment> segs = bare;
  std::vector<std::array<NodeKey, 2>> ids = bare_ids;
  std::vector<Index> owner_stack(bare.size(), -1);
  std::vector<Index> owner_strip(bare.size(), -1);
  std::vector<std::uint8_t> dirty_edge;
  std::vector<std::uint8_t> changed_edge;  // an end on a stack changed since the base round
  std::vector<std::array<Index, 2>> base_stacks;  // the stacks at the ends of each base edge
  SegmentTree base_tree, delta_tree;
  std::vector<Segment> delta_segs;
  std::vector<std::array<Index, 2>> edge_stacks;
  std::vector<Index> base_to_current, delta_to_current;
  // Rounds after the first re-query only the edges at stacks whose layers changed: two edges
  // that both stayed in place were already found clear of each other.
  std::vector<int> last_stack_layers, last_strip_layers;
  std::vector<std::uint8_t> dirty(ns, 1);
  std::vector<std::uint8_t> changed(ns, 0);

  const int max_rounds = 64;
  for (int round = 0;; ++round) {
    settle(plan);
    plan.stats.front_iterations = round + 1;
    if (round > 0) {
      for (Index s = 0; s < ns; ++s) {
        const Index p = plan.prev_stack(s);
        dirty[s] = plan.stack_layers[s] != last_stack_layers[s] ||
                   plan.strip_layers[s] != last_strip_layers[s] ||
                   plan.strip_layers[p] != last_strip_layers[p];
        changed[s] = changed[s] || dirty[s];
      }
    }
    last_stack_layers = plan.stack_layers;
    last_strip_layers = plan.strip_layers;

    // Front edges of all bodies, each with what to shorten if it is in a conflict.
    segs.resize(num_bare);
    ids.resize(num_bare);
    owner_stack.resize(num_bare);
    owner_strip.resize(num_bare);
    dirty_edge.assign(num_bare, 0);
    changed_edge.assign(num_bare, 0);
    edge_stacks.clear();
    for (Index b = 0; b < static_cast<Index>(plan.bodies.size()); ++b) {
      const std::vector<FrontNode> front = walk_front(plan, b);
      const std::size_t m = front.size();
      if (m < 2) continue;
      for (std::size_t j = 0; j < m; ++j) {
        const FrontNode& from = front[(j + m - 1) % m];
        const FrontNode& to = front[j];
        segs.push_back({plan.node_at(from.stack, from.level), plan.node_at(to.stack, to.level)});
        ids.push_back({key(from.stack, from.level), key(to.stack, to.level)});
        owner_stack.push_back(to.edge_stack);
        dirty_edge.push_back(dirty[from.stack] || dirty[to.stack] ? 1 : 0);
        changed_edge.push_back(changed[from.stack] || changed[to.stack] ? 1 : 0);
        edge_stacks.push_back({from.stack, to.stack});
        owner_strip.push_back(to.edge_strip >= 0 && to.level > 0 ? to.edge_strip : -1);
      }
    }
    const Index count = static_cast<Index>(segs.size());
    bool rebase = round == 0;
    if (!rebase) {
      // Match the unchanged edges to the base round's, in order. An edge's ends depend only on
      // the layer counts of its two stacks and of the strips beside them, which `changed`
      // covers, so the unchanged edges are the base's unchanged ones; a mismatch would be a bug
      // and falls back to a fresh base rather than miss a conflict. Base edges left unmatched
      // no longer exist (-1).
      std::fill(base_to_current.begin(), base_to_current.end(), -1);
      delta_segs.clear();
      delta_to_current.clear();
      std::size_t j = 0;
      for (Index i = num_bare; i < count && !rebase; ++i) {
        if (changed_edge[i]) {
          delta_segs.push_back(segs[i]);
          delta_to_current.push_back(i);
          continue;
        }
        while (j < base_stacks.size() &&
               (changed[base_stacks[j][0]] || changed[base_stacks[j][1]]))
          ++j;
        if (j == base_stacks.size() || !(base_tree.segment(Index(j)).a == segs[i].a) ||
            !(base_tree.segment(Index(j)).b == segs[i].b))
          rebase = true;
        else
          base_to_current[j++] = i;
      }
      if (!rebase) delta_tree.build(delta_segs);
    }
    if (rebase) {
      base_stacks = edge_stacks;
      base_to_current.resize(base_stacks.size());
      for (std::size_t j = 0; j < base_stacks.size(); ++j)
        base_to_current[j] = num_bare + static_cast<Index>(j);
      base_tree.build(std::span<const Segment>(segs).subspan(num_bare));
      delta_segs.clear();
      delta_to_current.clear();
      delta_tree.build(delta_segs);
      std::fill(changed.begin(), changed.end(), 0);
    }
    // visit(item) over the three trees, in the current item numbering.
    auto visit_near = [&](const Segment& q, auto&& visit) {
      if (!geometry_tree.visit_near(q, visit)) return false;
      if (!base_tree.visit_near(q, [&](Index j) {
            return base_to_current[j] < 0 || visit(base_to_current[j]);
          }))
        return false;
      return delta_tree.visit_near(q, [&](Index j) { return visit(delta_to_current[j]); });
    };

    std::vector<std::uint8_t> cut_stack(plan.num_stacks(), 0);
    std::vector<std::uint8_t> cut_strip(plan.num_stacks(), 0);
    bool any = false;
    // Height of what would be shortened for an edge: its stack, or its strip's top; -1 for
    // geometry, which cannot move.
    auto owner_height = [&](Index item) {
      if (owner_stack[item] >= 0)
        return plan.height(owner_stack[item], plan.stack_layers[owner_stack[item]]);
      if (owner_strip[item] >= 0)
        return plan.height(owner_strip[item], plan.strip_layers[owner_strip[item]]);
      return -1.0;
    };
    auto cut = [&](Index item) {
      if (owner_stack[item] >= 0) cut_stack[owner_stack[item]] = 1, any = true;
      if (owner_strip[item] >= 0) cut_strip[owner_strip[item]] = 1, any = true;
    };
    // Shorten the taller of the two (both when equal): cutting both by the reduction factor at
    // every conflict over-shortens one side, e.g. the two walls of a concave corner.
    auto blame = [&](Index i, Index j) {
      const double hi = owner_height(i), hj = owner_height(j);
      if (hi >= hj) cut(i);
      if (hj >= hi) cut(j);
    };
    // Queries in parallel, each thread listing its conflicts; cuts are applied serially.
    // Geometry is validated input: its segments are only checked against front edges, and the
    // queries start from front edges (items from num_bare on).
    std::vector<std::array<Index, 2>> conflicts;
#pragma omp parallel
    {
      std::vector<std::array<Index, 2>> mine;
#pragma omp for schedule(static) nowait
      for (Index i = num_bare; i < count; ++i) {
        if (!dirty_edge[i]) continue;
        visit_near(segs[i], [&](Index j) {
          if ((j > i || !dirty_edge[j]) &&
              segments_conflict(segs[i].a, segs[i].b, ids[i][0], ids[i][1], segs[j].a, segs[j].b,
                                ids[j][0], ids[j][1]))
            mine.push_back({i, j});
          return true;
        });
      }
#pragma omp critical
      conflicts.insert(conflicts.end(), mine.begin(), mine.end());
    }
    for (const auto& [i, j] : conflicts) blame(i, j);

    // Room for stitching: the extension of each stack beyond its top must not reach any front.
    // hit[s]: the first front edge the extension of stack s meets, or -1.
    if (options.front_clearance > 0.0) {
      std::vector<Index> hit(ns, -1);
#pragma omp parallel for schedule(static)
      for (Index s = 0; s < ns; ++s) {
        const int n = plan.stack_layers[s];
        // A spacing rule, not validity: later rounds re-check moved stacks only.
        if (n == 0 || !dirty[s]) continue;
        const Vec2 top = plan.node_at(s, n);
        const NodeKey top_id = key(s, n);
        const Segment ext{top, top + options.front_clearance * plan.height(s, n) * plan.dir[s]};
        visit_near(ext, [&](Index j) {
          if (ids[j][0] == top_id || ids[j][1] == top_id) return true;
          if (!segments_intersect(ext.a, ext.b, segs[j].a, segs[j].b)) return true;
          hit[s] = j;
          return false;
        });
      }
      for (Index s = 0; s < ns; ++s) {
        if (hit[s] < 0) continue;
        const double h = plan.height(s, plan.stack_layers[s]);
        const double other = owner_height(hit[s]);
        if (h >= other) cut_stack[s] = 1, any = true;
        if (other >= h) cut(hit[s]);
      }
    }
    if (!any) break;

    // Divide the offending heights by the reduction factor; after many rounds (a pathological
    // tangle) drop them outright so the loop always ends.
    const bool drastic = round >= max_rounds;
    for (Index s = 0; s < plan.num_stacks(); ++s) {
      if (cut_stack[s]) {
        const double h = plan.height(s, plan.stack_layers[s]) / options.reduction;
        plan.wanted[s] = drastic ? 0 : std::min(plan.wanted[s], plan.layers_within(s, h));
        ++plan.stats.reduced_by_fronts;
      }
      if (cut_strip[s]) {
        const double h = plan.height(s, plan.strip_layers[s]) / options.reduction;
        plan.strip_cap[s] = drastic ? 0 : std::min(plan.strip_cap[s], plan.layers_within(s, h));
        ++plan.stats.reduced_by_fronts;
      }
    }
  }
}

}  // namespace hymesh::viscous_detail
