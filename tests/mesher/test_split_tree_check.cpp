// The split-tree's invariant checker (check_split_tree, split_tree_check.cpp) against a
// brute-force reading of the invariants on random trees.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "hymesh/split_tree.hpp"

using namespace hymesh;

namespace {

// A tree of `splits` splits of random leaves along random axes (no constraint enforced).
SplitTree random_tree(std::mt19937& rng, int splits) {
  SplitTree t(Box{{0, 0}, {1, 1}});
  std::uniform_int_distribution<int> axis(0, 1);
  for (int k = 0; k < splits; ++k) {
    const std::vector<Index> leaves = t.leaves();
    std::uniform_int_distribution<std::size_t> pick(0, leaves.size() - 1);
    t.split(leaves[pick(rng)], axis(rng) ? SplitCode::x : SplitCode::y);
  }
  return t;
}

struct Rect {
  std::int64_t x0, y0, x1, y1;
};
Rect rect(const SplitTree& t, Index n) {
  const SplitNode& s = t.node(n);
  return {s.x0, s.y0, s.x0 + SplitTree::width_units(s), s.y0 + SplitTree::height_units(s)};
}

// Length of the overlap of [a0, a1] and [b0, b1].
std::int64_t overlap(std::int64_t a0, std::int64_t a1, std::int64_t b0, std::int64_t b1) {
  return std::max<std::int64_t>(0, std::min(a1, b1) - std::max(a0, b0));
}

// The leaves with more than two leaves across one face, by comparing every pair of leaves.
std::set<Index> crowded_faces(const SplitTree& t) {
  const std::vector<Index> leaves = t.leaves();
  std::set<Index> out;
  for (Index a : leaves) {
    const Rect r = rect(t, a);
    int right = 0, left = 0, top = 0, bottom = 0;
    for (Index b : leaves) {
      const Rect q = rect(t, b);
      right += q.x0 == r.x1 && overlap(r.y0, r.y1, q.y0, q.y1) > 0;
      left += q.x1 == r.x0 && overlap(r.y0, r.y1, q.y0, q.y1) > 0;
      top += q.y0 == r.y1 && overlap(r.x0, r.x1, q.x0, q.x1) > 0;
      bottom += q.y1 == r.y0 && overlap(r.x0, r.x1, q.x0, q.x1) > 0;
    }
    if (std::max({right, left, top, bottom}) > 2) out.insert(a);
  }
  return out;
}

std::set<Index> leaves_of_kind(const std::vector<TreeViolation>& v, TreeViolationKind kind) {
  std::set<Index> out;
  for (const TreeViolation& x : v)
    if (x.kind == kind) out.insert(x.leaf);
  return out;
}

SplitTreeOptions required_only(double limit) {
  SplitTreeOptions o;
  o.aspect_ratio_limit = limit;
  o.corner_gradation = o.anisotropic_gradation = o.cross_cell_gradation = false;
  return o;
}

}  // namespace

// On random trees the checker finds exactly the leaves past the aspect-ratio limit and exactly
// those with more than two neighbours across a face, and nothing else.
TEST(SplitTreeCheck, RequiredConstraintsMatchBruteForceOnRandomTrees) {
  std::mt19937 rng(17);
  int aspect_found = 0, faces_found = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const SplitTree t = random_tree(rng, 150);
    const std::set<Index> crowded = crowded_faces(t);
    faces_found += static_cast<int>(crowded.size());
    for (double limit : {1.0, 4.0, 8.0}) {
      const auto v = check_split_tree(t, required_only(limit));
      std::set<Index> steep;
      const int max_diff = max_level_difference(required_only(limit));
      for (Index n : t.leaves())
        if (std::abs(int(t.node(n).lx) - int(t.node(n).ly)) > max_diff) steep.insert(n);
      EXPECT_EQ(leaves_of_kind(v, TreeViolationKind::aspect_ratio), steep) << trial << " " << limit;
      EXPECT_EQ(leaves_of_kind(v, TreeViolationKind::face_neighbours), crowded) << trial;
      for (const TreeViolation& x : v)
        EXPECT_TRUE(x.kind == TreeViolationKind::aspect_ratio || x.kind == TreeViolationKind::face_neighbours)
            << x.describe();
      aspect_found += static_cast<int>(steep.size());
    }
  }
  // The random trees break both constraints often: the comparison is not of empty sets.
  EXPECT_GT(aspect_found, 100);
  EXPECT_GT(faces_found, 100);
}

// After enforce_constraints the checker, asked for everything, finds nothing, and the brute
// force agrees on the required constraints.
TEST(SplitTreeCheck, EnforcedTreesAreClean) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 3; ++trial) {
    SplitTree t = random_tree(rng, 200);
    const SplitTreeOptions o;
    enforce_constraints(t, o);
    const auto v = check_split_tree(t, o);
    EXPECT_TRUE(v.empty()) << v.front().describe();
    EXPECT_TRUE(crowded_faces(t).empty());
  }
}

// A leaf with a side below min_spacing / 2 is an overshoot of the refinement.
TEST(SplitTreeCheck, LeavesBelowHalfTheMinimumSpacingAreReported) {
  SplitTree t(Box{{0, 0}, {1, 1}});
  Index n = 0;
  for (int k = 0; k < 6; ++k) n = t.split(n, k % 2 ? SplitCode::y : SplitCode::x);  // 1/8 x 1/8
  SplitTreeOptions o = required_only(128.0);
  o.min_spacing = 0.3;  // the three leaves with a side of 1/8 < 0.15 overshoot
  std::set<Index> small;
  for (Index leaf : t.leaves())
    if (std::min(t.width(leaf), t.height(leaf)) < 0.5 * o.min_spacing) small.insert(leaf);
  ASSERT_EQ(small.size(), 3u);
  EXPECT_EQ(leaves_of_kind(check_split_tree(t, o), TreeViolationKind::min_spacing), small);
  o.min_spacing = 0.2;  // 1/8 > 0.1
  EXPECT_TRUE(leaves_of_kind(check_split_tree(t, o), TreeViolationKind::min_spacing).empty());
}

TEST(SplitTreeCheck, ViolationsDescribeThemselves) {
  const TreeViolation v{TreeViolationKind::face_neighbours, 12, 40, 3.0};
  EXPECT_EQ(v.describe(), "face_neighbours: leaf 12 (other 40, value 3)");
  EXPECT_EQ(violation_name(TreeViolationKind::metric), "metric");
}
