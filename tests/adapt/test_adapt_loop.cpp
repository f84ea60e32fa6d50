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
