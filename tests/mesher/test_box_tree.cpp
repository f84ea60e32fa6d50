#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hymesh/box_tree.hpp"

using namespace hymesh;

namespace {

// Boxes of very different sizes and shapes, some degenerate (points and segments), some
// sharing sides exactly.
std::vector<Box> random_boxes(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> pos(-10.0, 10.0), size(0.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 4);
  std::vector<Box> out;
  for (int i = 0; i < n; ++i) {
    const Vec2 a{std::round(pos(rng) * 4.0) / 4.0, std::round(pos(rng) * 4.0) / 4.0};
    switch (kind(rng)) {
      case 0: out.push_back(box_of(a, a)); break;                                      // a point
      case 1: out.push_back(box_of(a, a + Vec2{3.0 * size(rng), 0.0})); break;          // a segment
      case 2: out.push_back(box_of(a, a + Vec2{0.25, 0.25})); break;                    // on the grid
      case 3: out.push_back(box_of(a, a + Vec2{8.0 * size(rng), 0.01 * size(rng)})); break;
      default: out.push_back(box_of(a, a + Vec2{size(rng), size(rng)})); break;
    }
  }
  return out;
}

std::vector<Index> brute_force(const std::vector<Box>& boxes, const Box& q) {
  std::vector<Index> out;
  for (Index i = 0; i < static_cast<Index>(boxes.size()); ++i)
    if (overlaps(boxes[i], q)) out.push_back(i);
  return out;
}

}  // namespace

// Every query returns exactly the overlapping boxes (closed: touching counts), each once.
TEST(BoxTree, QueriesEqualBruteForceOnRandomBoxes) {
  std::mt19937 rng(2026);
  for (int n : {0, 1, 7, 100, 3000}) {
    const std::vector<Box> boxes = random_boxes(rng, n);
    const BoxTree tree(boxes);
    EXPECT_EQ(tree.size(), n);
    const std::vector<Box> queries = random_boxes(rng, 300);
    for (const Box& q : queries) {
      std::vector<Index> got;
      tree.query(q, [&](Index i) { got.push_back(i); });
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, brute_force(boxes, q)) << n << " boxes";
    }
  }
}

TEST(BoxTree, TouchingBoxesOverlap) {
  const std::vector<Box> boxes{box_of({0, 0}, {1, 1}), box_of({2, 0}, {3, 1})};
  const BoxTree tree(boxes);
  std::vector<Index> got;
  tree.query(box_of({1, 1}, {2, 2}), [&](Index i) { got.push_back(i); });  // corner and side
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, (std::vector<Index>{0, 1}));
  got.clear();
  tree.query(box_of({1.0000001, 0.5}, {1.9999999, 0.5}), [&](Index i) { got.push_back(i); });
  EXPECT_TRUE(got.empty());
}

// visit_overlapping stops at the first false and says so; the order is the same every time.
TEST(BoxTree, VisitStopsEarlyAndTheOrderIsFixed) {
  std::mt19937 rng(7);
  const std::vector<Box> boxes = random_boxes(rng, 2000);
  const BoxTree tree(boxes);
  const Box everything = box_of({-100, -100}, {100, 100});
  std::vector<Index> all, again;
  EXPECT_TRUE(tree.visit_overlapping(everything, [&](Index i) {
    all.push_back(i);
    return true;
  }));
  ASSERT_EQ(all.size(), boxes.size());
  tree.query(everything, [&](Index i) { again.push_back(i); });
  EXPECT_EQ(all, again);
  int visited = 0;
  EXPECT_FALSE(tree.visit_overlapping(everything, [&](Index) { return ++visited < 5; }));
  EXPECT_EQ(visited, 5);
}

TEST(BoxTree, RebuildReplacesTheItems) {
  BoxTree tree(std::vector<Box>{box_of({0, 0}, {1, 1})});
  tree.build(std::vector<Box>{box_of({5, 5}, {6, 6}), box_of({7, 7}, {8, 8})});
  EXPECT_EQ(tree.size(), 2);
  std::vector<Index> got;
  tree.query(box_of({0, 0}, {1, 1}), [&](Index i) { got.push_back(i); });
  EXPECT_TRUE(got.empty());
  tree.query(box_of({7.5, 7.5}, {9, 9}), [&](Index i) { got.push_back(i); });
  EXPECT_EQ(got, (std::vector<Index>{1}));
}
