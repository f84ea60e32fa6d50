#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hymesh/adapt_config.hpp"
#include "hymesh/adapt_loop.hpp"
#include "hymesh/background_mesh.hpp"
#include "hymesh/error.hpp"
#include "hymesh/split_tree.hpp"
#include "hymesh/validity.hpp"

using namespace hymesh;

namespace {

// A stand-in for a shock: density jumps across the oblique line x = 0.5 + 0.1 y over a width of
// 0.01. The "forces" are integrals of the density, which converge as the front is resolved.
double front_distance(Vec2 p) { return (p.x - 0.5 - 0.1 * p.y) / std::sqrt(1.01); }
double density(Vec2 p) { return 1.5 + 0.5 * std::tanh(front_distance(p) / 0.01); }

struct Harness {
  SplitTreeOptions tree;
  std::vector<Mesh> meshes;
  std::vector<bool> entry_state_ok;
  std::vector<bool> request_ok;  // per cycle: the previous mesh and its metric field came along
  AdaptCallbacks callbacks;

  Harness() {
    tree.aspect_ratio_limit = 4.0;
    tree.max_spacing = 1.0 / 16.0;  // cycle 0: a uniform 16 x 16 background
    callbacks.make_mesh = [this](int cycle, const MeshRequest& request) {
      SplitTreeOptions o = tree;
      if (cycle > 0) o.max_spacing = 0.25;  // adapted meshes may coarsen away from the front
      request_ok.push_back(
          cycle == 0 ? request.previous_mesh == nullptr && request.metric.empty() &&
                           request.sources.empty()
                     : request.previous_mesh != nullptr && !request.sources.empty() &&
                           request.previous_mesh->num_cells() == meshes.back().num_cells() &&
                           request.metric.size() ==
                               static_cast<std::size_t>(request.previous_mesh->num_cells()));
      const SplitTree t = build_split_tree(Box{{0.0, 0.0}, {1.0, 1.0}}, request.sources, o);
      Mesh m = background_mesh(t);
      meshes.push_back(m);
      return m;
    };
    callbacks.solve = [this](int cycle, const Mesh& m, std::vector<Conserved>& state) {
      bool ok = cycle == 0 ? state.empty() : static_cast<Index>(state.size()) == m.num_cells();
      for (const auto& u : state) ok = ok && is_physical(u);
      entry_state_ok.push_back(ok);
      state.resize(m.num_cells());
      SolveOutcome out;
      for (Index c = 0; c < m.num_cells(); ++c) {
        // Cell averages of the front by a 4x4 sub-sampling of the cell's bounding box.
        const auto nodes = m.cell(c);
        Box b;
        for (Index v : nodes) b.include(m.points[v]);
        double avg = 0.0;
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j)
            avg += density({b.lo.x + (i + 0.5) / 4 * b.width(), b.lo.y + (j + 0.5) / 4 * b.height()});
        avg /= 16.0;
        state[c] = to_conserved({avg, 0.0, 0.0, 1.0});
        out.cl += avg * cell_area(m, c);
        out.cd += avg * avg * cell_area(m, c);
      }
      out.converged = true;
      return out;
    };
  }
};

double fraction_near_front(const Mesh& m, double band) {
  Index near = 0;
  for (Index c = 0; c < m.num_cells(); ++c)
    if (std::fabs(front_distance(cell_centroid(m, c))) < band) ++near;
  return static_cast<double>(near) / m.num_cells();
}

}  // namespace

TEST(AdaptLoop, CellsGatherAtTheFrontAndFollowTheSchedule) {
  Harness h;
  AdaptOptions o;
  o.complexities = {500.0, 1000.0, 2000.0};
  o.max_cycles = 4;
  o.force_tolerance = 0.0;
  o.metric.h_min = 1e-3;
  o.metric.h_max = 0.25;
  o.metric.max_aspect = 8.0;
  o.metric.gradation = 1.5;
  std::vector<int> seen;
  AdaptCallbacks cb = h.callbacks;
  cb.progress = [&](const CycleRecord& r) { seen.push_back(r.cycle); };
  const AdaptResult r = run_adaptation(o, cb);

  ASSERT_EQ(r.cycles.size(), 4u);
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3}));
  for (bool ok : h.entry_state_ok) EXPECT_TRUE(ok);
  for (bool ok : h.request_ok) EXPECT_TRUE(ok);
  for (const Mesh& m : h.meshes) EXPECT_TRUE(check_mesh(m).ok()) << check_mesh(m).problems.size();

  // A uniform mesh has about 2 * 0.05 = 10% of its cells within 0.05 of the front. The first
  // adapted mesh follows a Hessian smeared by the coarse uniform mesh; from the second on, the
  // front is resolved and most cells sit at it.
  const double uniform = fraction_near_front(h.meshes[0], 0.05);
  EXPECT_LT(uniform, 0.2);
  EXPECT_GT(fraction_near_front(h.meshes[1], 0.05), 1.5 * uniform);
  for (std::size_t k = 2; k < h.meshes.size(); ++k)
    EXPECT_GT(fraction_near_front(h.meshes[k], 0.05), 0.6) << "cycle " << k;

  // The metric meets each target complexity after bounds and gradation, and once the front is
  // resolved, doubling the complexity roughly doubles the cell count.
  for (std::size_t k = 0; k + 1 < r.cycles.size(); ++k)
    EXPECT_NEAR(r.cycles[k].metric_stats.complexity, o.complexities[k], 0.05 * o.complexities[k]);
  for (std::size_t k = 2; k < r.cycles.size(); ++k) {
    const double ratio = static_cast<double>(r.cycles[k].cells) / r.cycles[k - 1].cells;
    EXPECT_GT(ratio, 1.3) << "cycle " << k;
    EXPECT_LT(ratio, 3.0) << "cycle " << k;
  }
  // The integral of the density converges toward its exact value (1.5 on the unit square, the
  // tanh being odd about the front, up to the small asymmetry of the slanted line in the box).
  const double exact = 1.5;
  EXPECT_LT(std::fabs(r.cycles.back().cl - exact), std::fabs(r.cycles[0].cl - exact) + 1e-3);
}

TEST(AdaptLoop, StopsWhenForcesSettle) {
  Harness h;
  AdaptOptions o;
  o.complexities = {800.0, 800.0, 800.0, 800.0};
  o.max_cycles = 5;
  o.force_tolerance = 1e-2;  // loose: the second adapted cycle changes the integrals less
  o.metric.h_min = 1e-3;
  o.metric.h_max = 0.25;
  const AdaptResult r = run_adaptation(o, h.callbacks);
  EXPECT_EQ(r.stop_reason, "forces settled");
  EXPECT_LT(r.cycles.size(), 5u);
}

// The drag goal's metric needs the adjoint from the solve: a solver that does not return one is
// a programming error, not silently a density metric.
TEST(AdaptLoop, DragGoalWithoutAnAdjointIsALogicError) {
  Harness h;
  AdaptOptions o;
  o.goal = MetricGoal::drag;
  o.complexities = {500.0};
  o.metric.h_min = 1e-3;
  o.metric.h_max = 0.25;
  EXPECT_THROW(run_adaptation(o, h.callbacks), std::logic_error);
}

// Options built by hand meet the [adapt] reader's own checks (adapt_config.cpp): the same
// bounds and messages, at "adapt" instead of file:line.
TEST(AdaptLoop, RejectsBadSchedulesWithTheReadersChecks) {
  Harness h;
  const auto loop_message = [&](const AdaptOptions& o) {
    try {
      run_adaptation(o, h.callbacks);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto reader_message = [](const std::string& adapt_table) {
    try {
      parse_adapt_config("[adapt]\n" + adapt_table + "\n", "c.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  AdaptOptions o;
  o.complexities = {};
  EXPECT_EQ(loop_message(o), "adapt: 'complexities' must be a non-empty array of numbers");
  EXPECT_EQ(reader_message("complexities = []"), "c.toml:2: 'complexities' must be a non-empty array of numbers");
  o.complexities = {100.0, -1.0};
  EXPECT_EQ(loop_message(o), "adapt: each complexity must be a positive number");
  EXPECT_EQ(reader_message("complexities = [100, -1]"), "c.toml:2: each complexity must be a positive number");
  o.complexities = {100.0};
  for (int cycles : {0, 101}) {
    o.max_cycles = cycles;
    EXPECT_EQ(loop_message(o), "adapt: 'cycles' must be an integer from 1 to 100") << cycles;
    EXPECT_EQ(reader_message("cycles = " + std::to_string(cycles)), "c.toml:2: 'cycles' must be an integer from 1 to 100");
  }
}

// A loop resumed after cycle 1 from that cycle's mesh, solution and metric (what its files hold)
// makes the cycles the uninterrupted loop made, and stops where it stopped.
TEST(AdaptLoop, AResumedLoopMakesTheUninterruptedLoopsCycles) {
  AdaptOptions o;
  o.complexities = {500.0, 1000.0, 2000.0};
  o.max_cycles = 4;
  o.force_tolerance = 0.0;
  o.metric.h_min = 1e-3;
  o.metric.h_max = 0.25;
  Harness whole;
  AdaptStart start;
  AdaptCallbacks cb = whole.callbacks;
  cb.write_cycle = [&](const CycleRecord& r, const Mesh& mesh, std::span<const Conserved> state,
                       std::span<const Metric> metric) {
    if (r.cycle != 1) return;
    start.mesh = mesh;
    start.state.assign(state.begin(), state.end());
    start.metric.assign(metric.begin(), metric.end());
  };
  const AdaptResult full = run_adaptation(o, cb);
  ASSERT_EQ(full.cycles.size(), 4u);
  start.done = {full.cycles[0], full.cycles[1]};

  Harness rest;
  rest.meshes = {start.mesh};  // the harness checks each request against the mesh before it
  std::vector<int> made;
  AdaptCallbacks cb2 = rest.callbacks;
  cb2.progress = [&](const CycleRecord& r) { made.push_back(r.cycle); };
  const AdaptResult resumed = run_adaptation(o, cb2, &start);
  EXPECT_EQ(made, (std::vector<int>{2, 3}));
  ASSERT_EQ(resumed.cycles.size(), 4u);
  EXPECT_EQ(resumed.stop_reason, full.stop_reason);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(resumed.cycles[k].cycle, static_cast<int>(k));
    EXPECT_EQ(resumed.cycles[k].cells, full.cycles[k].cells) << k;
    EXPECT_EQ(resumed.cycles[k].cl, full.cycles[k].cl) << k;
    EXPECT_EQ(resumed.cycles[k].cd, full.cycles[k].cd) << k;
  }
  // The resumed loop's meshes are the whole loop's last two, node for node.
  ASSERT_EQ(rest.meshes.size(), 3u);
  for (std::size_t k = 1; k < 3; ++k) {
    EXPECT_EQ(rest.meshes[k].points.size(), whole.meshes[k + 1].points.size()) << k;
    EXPECT_EQ(rest.meshes[k].cell_nodes, whole.meshes[k + 1].cell_nodes) << k;
  }
  for (bool ok : rest.request_ok) EXPECT_TRUE(ok);

  // A start whose cycles end the schedule makes nothing.
  start.done = full.cycles;
  Harness none;
  EXPECT_EQ(run_adaptation(o, none.callbacks, &start).cycles.size(), 4u);
  EXPECT_TRUE(none.meshes.empty());
}

TEST(AdaptLoop, RefusesAStartThatDoesNotFit) {
  Harness h;
  AdaptOptions o;
  o.complexities = {500.0};
  AdaptStart start;
  EXPECT_THROW(run_adaptation(o, h.callbacks, &start), InputError);  // no cycle
  CycleRecord r;
  r.cycle = 1;
  start.done = {r};
  try {
    run_adaptation(o, h.callbacks, &start);
    FAIL() << "a start at cycle 1 without cycle 0";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("entry 0 is cycle 1"), std::string::npos) << e.what();
  }
  start.done[0].cycle = 0;
  start.mesh.points = {{0, 0}, {1, 0}, {1, 1}};
  start.mesh.add_cell({0, 1, 2});
  start.state.resize(1);
  try {
    run_adaptation(o, h.callbacks, &start);
    FAIL() << "a metric of 0 tensors for 1 cell";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("its mesh has 1 cells, its solution 1 and its metric 0"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(h.meshes.empty());
}
