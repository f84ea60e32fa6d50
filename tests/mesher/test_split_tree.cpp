#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "hymesh/error.hpp"
#include "hymesh/split_tree.hpp"

#include <omp.h>

using namespace hymesh;

namespace {

const Box kUnit{{0, 0}, {1, 1}};

// Sources of a circle of n segments (radius r about (0.5, 0.5)), each segment's own tensor.
std::vector<MetricSource> circle_sources(int n, double r, ExtentKind kind = ExtentKind::circle) {
  Geometry g;
  Loop l;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / n;
    l.points.push_back({0.5 + r * std::cos(t), 0.5 + r * std::sin(t)});
  }
  g.loops.push_back(l);
  SegmentMetricOptions o;
  o.extent.kind = kind;
  return sources_from_geometry(g, o);
}

// An anisotropic band along y = 0.5: spacing h_along in x, h_across in y.
std::vector<MetricSource> band(double h_along, double h_across) {
  return {source_from_spacing_box({{{0.0, 0.45}, {1.0, 0.55}}, h_along, h_across, 0.0})};
}

void expect_clean(const SplitTree& t, std::span<const MetricSource> s, const SplitTreeOptions& o) {
  const auto v = check_split_tree(t, o);
  EXPECT_TRUE(v.empty()) << v.size() << " violations, first: " << v.front().describe();
  const auto m = check_metric_conformity(t, s, o);
  EXPECT_TRUE(m.empty()) << m.size() << " metric violations, first: " << m.front().describe();
}

}  // namespace

TEST(SplitTree, SplitCodesAndChildren) {
  SplitTree t(kUnit);
  EXPECT_EQ(t.num_leaves(), 1);
  const Index c = t.split(0, SplitCode::x);
  EXPECT_EQ(t.node(0).split, SplitCode::x);
  EXPECT_EQ(static_cast<int>(SplitCode::x), 1);  // Table 4.2 values
  EXPECT_EQ(static_cast<int>(SplitCode::y), 2);
  EXPECT_EQ(static_cast<int>(SplitCode::childless), 5);
  EXPECT_DOUBLE_EQ(t.box(c).hi.x, 0.5);
  EXPECT_DOUBLE_EQ(t.box(c + 1).lo.x, 0.5);
  EXPECT_EQ(t.node(c).parent, 0);
  const Index d = t.split(c + 1, SplitCode::y);
  EXPECT_DOUBLE_EQ(t.box(d + 1).lo.y, 0.5);
  EXPECT_DOUBLE_EQ(t.box(d + 1).lo.x, 0.5);
  EXPECT_EQ(t.num_leaves(), 3);
  EXPECT_EQ(t.split(0, SplitCode::y), kNoNode);  // not a leaf
  EXPECT_EQ(t.locate({0.75, 0.75}), d + 1);
  EXPECT_EQ(t.locate({0.5, 0.25}), d);  // a point on a shared side goes right / up
  EXPECT_EQ(t.locate({1.5, 0.5}), kNoNode);
}

TEST(SplitTree, TwelveNeighboursInFigure48Order) {
  // A uniform 8 x 8 grid; leaf (3, 3) has one neighbour per place.
  SplitTree t(kUnit);
  for (int level = 0; level < 6; ++level) {
    const Index n = t.num_nodes();
    for (Index k = 0; k < n; ++k)
      if (t.is_leaf(k)) t.split(k, level % 2 == 0 ? SplitCode::x : SplitCode::y);
  }
  ASSERT_EQ(t.num_leaves(), 64);
  const double h = 1.0 / 8;
  const Index me = t.locate({3.5 * h, 3.5 * h});
  const auto nb = t.neighbours(me);
  // Cell offsets (di, dj) of each place: 0 right, 1 upper-right, 2-3 top, 4 upper-left, 5-6 left,
  // 7 lower-left, 8-9 bottom, 10 lower-right, 11 right.
  const int off[12][2] = {{1, 0}, {1, 1}, {0, 1}, {0, 1}, {-1, 1}, {-1, 0},
                          {-1, 0}, {-1, -1}, {0, -1}, {0, -1}, {1, -1}, {1, 0}};
  for (int k = 0; k < 12; ++k)
    EXPECT_EQ(nb[k], t.locate({(3.5 + off[k][0]) * h, (3.5 + off[k][1]) * h})) << "place " << k;
  // A leaf in the corner of the root has no neighbours outside.
  const auto corner = t.neighbours(t.locate({0.01, 0.01}));
  for (int k : {4, 5, 6, 7, 8, 9, 10}) EXPECT_EQ(corner[k], kNoNode) << k;
  // Against a bigger neighbour, both places of a face find the same leaf; against two smaller
  // ones, different leaves.
  SplitTree u(kUnit);
  const Index c = u.split(0, SplitCode::x);
  const Index r = u.split(c + 1, SplitCode::y);
  const auto left = u.neighbours(c);
  EXPECT_EQ(left[0], r + 1);
  EXPECT_EQ(left[11], r);
  const auto right_low = u.neighbours(r);
  EXPECT_EQ(right_low[5], c);
  EXPECT_EQ(right_low[6], c);
}

TEST(SplitTree, CheckerFindsBrokenConstraints) {
  SplitTreeOptions o;
  o.aspect_ratio_limit = 4;
  // Three x-splits in a row: a leaf of aspect ratio 8.
  SplitTree t(kUnit);
  Index n = 0;
  for (int k = 0; k < 3; ++k) n = t.split(n, SplitCode::x);
  bool aspect = false, faces = false;
  for (const auto& v : check_split_tree(t, o)) {
    aspect = aspect || v.kind == TreeViolationKind::aspect_ratio;
    faces = faces || v.kind == TreeViolationKind::face_neighbours;
  }
  EXPECT_TRUE(aspect);
  // A quad-tree refined deep toward the centre: many small leaves against the faces of the big
  // leaves around them.
  SplitTree q(kUnit);
  for (int k = 0; k < 10; ++k) q.split(q.locate({0.499, 0.499}), k % 2 ? SplitCode::y : SplitCode::x);
  for (const auto& v : check_split_tree(q, o)) faces = faces || v.kind == TreeViolationKind::face_neighbours;
  EXPECT_TRUE(faces);
  // enforce_constraints repairs both.
  enforce_constraints(t, o);
  enforce_constraints(q, o);
  EXPECT_TRUE(check_split_tree(t, o).empty());
  EXPECT_TRUE(check_split_tree(q, o).empty());
}

TEST(SplitTree, MetricCheckerFindsCoarseLeaves) {
  const auto s = circle_sources(64, 0.3);
  SplitTree t(kUnit);
  const SplitTreeOptions o;
  EXPECT_FALSE(check_metric_conformity(t, s, o).empty());
}

TEST(SplitTree, ConformingAndConstrainedForEveryLimit) {
  const auto s = circle_sources(200, 0.3);
  for (double limit : {1.0, 2.0, 4.0, 8.0}) {
    SplitTreeOptions o;
    o.aspect_ratio_limit = limit;
    SplitTreeStats st;
    const SplitTree t = build_split_tree(kUnit, s, o, &st);
    SCOPED_TRACE(limit);
    expect_clean(t, s, o);
    EXPECT_GT(st.leaves, 1000);
    EXPECT_EQ(st.leaves, t.num_leaves());
  }
}

TEST(SplitTree, ExactExtentsAndNoDesiredGradation) {
  const auto s = circle_sources(100, 0.3, ExtentKind::exact);
  SplitTreeOptions o;
  o.corner_gradation = o.anisotropic_gradation = o.cross_cell_gradation = false;
  const SplitTree t = build_split_tree(kUnit, s, o);
  expect_clean(t, s, o);
  // The desired gradations add leaves on top of the required constraints.
  const SplitTree g = build_split_tree(kUnit, s, SplitTreeOptions{});
  EXPECT_GT(g.num_leaves(), t.num_leaves());
  EXPECT_FALSE(check_split_tree(t, SplitTreeOptions{}).empty());
}

TEST(SplitTree, LimitOneGivesOnlySquareLeaves) {
  const auto s = circle_sources(150, 0.25);
  SplitTreeOptions o;
  o.aspect_ratio_limit = 1;
  const SplitTree t = build_split_tree(kUnit, s, o);
  for (Index n = 0; n < t.num_nodes(); ++n)
    if (t.is_leaf(n)) {
      ASSERT_EQ(t.node(n).lx, t.node(n).ly) << "leaf " << n;
    }
  // Limit 4 makes non-square leaves for the same input (Figure 4.15).
  o.aspect_ratio_limit = 4;
  const SplitTreeStats st = tree_stats(build_split_tree(kUnit, s, o));
  EXPECT_GT(st.leaves_by_aspect[1] + st.leaves_by_aspect[2], 0);
  EXPECT_EQ(st.leaves_by_aspect[3], 0);
}

TEST(SplitTree, MinimumSpacingStopsRefinement) {
  // Spacing 1e-4 asked for; the minimum spacing 1/100 stops it.
  std::vector<MetricSource> s{{isotropic_metric(1e-4), {{0.4, 0.4}, {0.6, 0.6}}}};
  SplitTreeOptions o;
  o.min_spacing = 0.01;
  const SplitTree t = build_split_tree(kUnit, s, o);
  const SplitTreeStats st = tree_stats(t);
  EXPECT_GE(st.min_leaf_size, 0.01 / 2);
  EXPECT_LT(st.min_leaf_size, 0.02 + 1e-12);
  expect_clean(t, s, o);  // exempt at minimum spacing
  SplitTreeOptions strict = o;
  strict.min_spacing = 0.0;
  EXPECT_FALSE(check_metric_conformity(t, s, strict).empty());
}

TEST(SplitTree, MaxSpacing) {
  SplitTreeOptions o;
  o.max_spacing = 0.1;
  const SplitTree t = build_split_tree(kUnit, {}, o);
  for (Index n = 0; n < t.num_nodes(); ++n)
    if (t.is_leaf(n)) {
      EXPECT_LE(std::max(t.width(n), t.height(n)), 0.1);
    }
}

TEST(SplitTree, RefiningAgainKeepsTheTreeAndAddsTheNewSources) {
  const auto s1 = circle_sources(60, 0.3);
  const SplitTreeOptions o;
  SplitTree t = build_split_tree(kUnit, s1, o);
  const Index before = t.num_leaves();
  const auto s2 = band(0.01, 0.002);
  refine_to_metric(t, s2, o);
  enforce_constraints(t, o);
  EXPECT_GT(t.num_leaves(), before);
  expect_clean(t, s1, o);
  expect_clean(t, s2, o);
}

TEST(SplitTree, AnisotropyWinOnAThinBand) {
  // Spacing 0.032 along the band and 0.002 across: a quad-tree must use 0.002 squares, the
  // split-tree with limit 4 cells four times longer.
  const auto s = band(0.032, 0.002);
  SplitTreeOptions iso, aniso;
  iso.aspect_ratio_limit = 1;
  aniso.aspect_ratio_limit = 4;
  const SplitTree ti = build_split_tree(kUnit, s, iso);
  const SplitTree ta = build_split_tree(kUnit, s, aniso);
  expect_clean(ti, s, iso);
  expect_clean(ta, s, aniso);
  const double ratio = static_cast<double>(ti.num_leaves()) / ta.num_leaves();
  std::printf("anisotropy win (thin band): limit 1 %d leaves, limit 4 %d leaves, ratio %.2f\n",
              ti.num_leaves(), ta.num_leaves(), ratio);
  EXPECT_GE(ratio, 2.0);
}

TEST(SplitTree, AnisotropyWinOnAStretchedMeshMetric) {
  // The implied metrics of a structured mesh stretched toward y = 0.5 (cells 1/40 long,
  // 1/2000 .. 1/40 high): a new background mimicking its gradation (Figures 3.6-3.9).
  Mesh m;
  std::vector<double> ys{0.5};
  for (double h = 1.0 / 2000; ys.back() < 1.0;) {
    ys.push_back(std::min(1.0, ys.back() + h));
    h = std::min(h * 1.3, 1.0 / 40);
  }
  std::vector<double> yall;
  for (auto it = ys.rbegin(); it != ys.rend(); ++it) yall.push_back(1.0 - *it);
  for (std::size_t k = 1; k < ys.size(); ++k) yall.push_back(ys[k]);
  const int nx = 40;
  for (double y : yall)
    for (int i = 0; i <= nx; ++i) m.add_point({static_cast<double>(i) / nx, y});
  for (std::size_t j = 0; j + 1 < yall.size(); ++j)
    for (int i = 0; i < nx; ++i) {
      const Index a = static_cast<Index>(j * (nx + 1) + i);
      m.add_cell({a, a + 1, a + nx + 2, a + nx + 1});
    }
  const auto s = sources_from_mesh(m);
  SplitTreeOptions iso, aniso;
  iso.aspect_ratio_limit = 1;
  aniso.aspect_ratio_limit = 4;
  const SplitTree ti = build_split_tree(kUnit, s, iso);
  const SplitTree ta = build_split_tree(kUnit, s, aniso);
  expect_clean(ti, s, iso);
  expect_clean(ta, s, aniso);
  const double ratio = static_cast<double>(ti.num_leaves()) / ta.num_leaves();
  std::printf("anisotropy win (stretched mesh): limit 1 %d leaves, limit 4 %d leaves, ratio %.2f\n",
              ti.num_leaves(), ta.num_leaves(), ratio);
  EXPECT_GE(ratio, 2.0);
}

TEST(SplitTree, ConstraintPassOnRandomAnisotropicFields) {
  // Rotated anisotropic spacing boxes over an elliptic body with stretched segment tensors: many
  // thin leaves meet wide ones, so faces with more than two small leaves across them occur while
  // the constraints are enforced. The pass skips checks of leaves that no split can have upset
  // and searches such faces for the ones it can; a leaf wrongly skipped is left violating a
  // constraint, which the checker (its own neighbour search) finds, and a second pass would
  // split it.
  std::mt19937 rng(2011);
  auto uniform = [&] { return std::ldexp(static_cast<double>(rng() >> 5), -27); };
  Index total = 0;
  for (int trial = 0; trial < 16; ++trial) {
    std::vector<MetricSource> s;
    for (int b = 0; b < 1 + trial % 4; ++b) {
      const double x = uniform(), y = uniform(), w = 0.02 + 0.4 * uniform();
      const double h = 0.02 + 0.4 * uniform();
      const double h1 = std::pow(10.0, -1.5 - 1.2 * uniform());
      const double h2 = h1 * std::pow(2.0, 4 * uniform());
      s.push_back(source_from_spacing_box({{{x, y}, {x + w, y + h}}, h2, h1, 180 * uniform()}));
    }
    Geometry g;
    Loop l;
    const int n = 40 + 10 * trial;
    const double cx = 0.3 + 0.4 * uniform(), cy = 0.3 + 0.4 * uniform(), r = 0.05 + 0.2 * uniform();
    for (int k = 0; k < n; ++k) {
      const double t = 2 * M_PI * k / n;
      l.points.push_back({cx + r * std::cos(t), cy + 0.5 * r * std::sin(t)});
    }
    g.loops.push_back(l);
    SegmentMetricOptions so;
    so.normal_ratio = trial % 3 == 0 ? 0.25 : 1.0;
    const auto gs = sources_from_geometry(g, so);
    s.insert(s.end(), gs.begin(), gs.end());
    SplitTreeOptions o;
    o.aspect_ratio_limit = std::ldexp(1.0, trial % 4);
    o.corner_gradation = trial % 5 != 1;
    o.cross_cell_gradation = trial % 6 != 3;
    SplitTree t = build_split_tree(kUnit, s, o);
    SCOPED_TRACE(trial);
    expect_clean(t, s, o);
    EXPECT_EQ(enforce_constraints(t, o), 0);
    total += t.num_leaves();
  }
  EXPECT_GT(total, 100000);
}

TEST(SplitTree, BadInput) {
  EXPECT_THROW(SplitTree{Box{}}, InputError);
  SplitTreeOptions o;
  o.aspect_ratio_limit = 0.5;
  SplitTree t(kUnit);
  EXPECT_THROW(refine_to_metric(t, {}, o), InputError);
  std::vector<MetricSource> bad{{{1.0, 2.0, 1.0}, kUnit}};  // not positive definite
  EXPECT_THROW(refine_to_metric(t, bad, SplitTreeOptions{}), InputError);
}

TEST(SplitTree, SameTreeAndFindingsForAnyThreadCount) {
  // The constraint pass checks every leaf first on the OpenMP threads, and the checker spreads
  // its leaves over them: the tree, and the checker's list in order, must not depend on how
  // many threads there are. A tree with violations (refined without the constraint pass) gives
  // the checker something to list.
  std::vector<MetricSource> s = circle_sources(400, 0.3);
  const std::vector<MetricSource> b = band(0.05, 0.002);
  s.insert(s.end(), b.begin(), b.end());
  SplitTreeOptions o;
  const int threads = omp_get_max_threads();
  auto build = [&](int n) {
    omp_set_num_threads(n);
    SplitTree t = build_split_tree(kUnit, s, o);
    SplitTree raw(kUnit);
    refine_to_metric(raw, s, o);
    std::vector<TreeViolation> v = check_split_tree(raw, o);
    omp_set_num_threads(threads);
    return std::pair{std::move(t), std::move(v)};
  };
  const auto [one, one_v] = build(1);
  const auto [two, two_v] = build(2);
  ASSERT_GT(one.num_leaves(), 10000);
  ASSERT_EQ(one.num_nodes(), two.num_nodes());
  for (Index n = 0; n < one.num_nodes(); ++n) {
    const SplitNode& a = one.node(n);
    const SplitNode& c = two.node(n);
    ASSERT_TRUE(a.parent == c.parent && a.child == c.child && a.split == c.split && a.x0 == c.x0 &&
                a.y0 == c.y0)
        << "node " << n;
  }
  ASSERT_GT(one_v.size(), 100u);
  ASSERT_EQ(one_v.size(), two_v.size());
  for (std::size_t k = 0; k < one_v.size(); ++k)
    ASSERT_TRUE(one_v[k].kind == two_v[k].kind && one_v[k].leaf == two_v[k].leaf &&
                one_v[k].other == two_v[k].other)
        << "finding " << k;
}
