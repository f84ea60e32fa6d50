// `hymesh adapt` end to end on the body-free ramp channel (cases/ramp30), kept small: two
// cycles, a tiny complexity and few solver iterations. Checks what a user relies on: the report
// lists every cycle with its figures, each cycle folder holds the mesh with the solution and the
// metric, the solution for VTK readers and the wall and residual tables, the adapted mesh differs
// from the first one and is valid, and bad input fails without a report.
// Each cycle folder holds the mesh, the solution (a restart for `hymesh solve`) and the metric.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>

#include "hymesh/io.hpp"
#include "hymesh/validity.hpp"

namespace fs = std::filesystem;

namespace {
// The program's exit status (0 done, 1 bad input, 2 failure, 3 a cycle's solve not converged).
int run(const std::string& args) {
  const std::string cmd = std::string(HYMESH_BINARY) + " adapt " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
constexpr int kNotConverged = 3;
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("hymesh_test_adapt_" + name + "_" +
                                                  std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(d);
  return d;
}
}  // namespace

TEST(AdaptCommand, RampLoopWritesEveryCycle) {
  const fs::path out = fresh_dir("ramp");
  const std::string ramp = std::string(HYMESH_SOURCE_DIR) + "/cases/ramp30";
  ASSERT_EQ(run(ramp + " -o " + out.string() +
                " --cycles 2 --complexity 400 --iterations 100 --threads 1 --no-pictures"),
            0);
  std::ifstream in(out / "report.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json report = nlohmann::json::parse(in);
  ASSERT_EQ(report["cycles"].size(), 2u);
  for (const auto& c : report["cycles"]) {
    for (const char* key : {"cells", "cl", "cd", "cm", "time_s", "iterations", "converged"})
      EXPECT_TRUE(c.contains(key)) << key;
    EXPECT_GT(c["cells"].get<int>(), 0);
    EXPECT_GT(c["time_s"].get<double>(), 0.0);
    // The ramp's lift and drag are dominated by the plateau pressure on the ramp: the wall
    // pushes down and back (CL < 0, CD > 0 on this channel), on every cycle.
    EXPECT_LT(c["cl"].get<double>(), 0.0);
    EXPECT_GT(c["cd"].get<double>(), 0.0);
  }
  EXPECT_NE(report["cycles"][0]["cells"], report["cycles"][1]["cells"]);
  EXPECT_LE(report["metric_max_aspect"].get<double>(), 4.0);  // capped at the tree's limit
  // The [adapt] settings that made the meshes: the case's own, the defaults elsewhere.
  ASSERT_TRUE(report.contains("adapt"));
  EXPECT_EQ(report["adapt"]["h_min"].get<double>(), 2.0e-3);
  EXPECT_EQ(report["adapt"]["h_max"].get<double>(), 0.2);
  EXPECT_EQ(report["adapt"]["p"].get<double>(), 2.0);
  EXPECT_EQ(report["adapt"]["goal"], "density");
  EXPECT_EQ(report["adapt"]["wall_distance_floor"].get<double>(), 0.0);
  EXPECT_FALSE(report["adapt"]["split_layers"].get<bool>());

  for (int k = 0; k < 2; ++k) {
    const fs::path d = out / ("cycle-" + std::to_string(k));
    for (const char* f : {"mesh.h5", "mesh.xdmf", "solution.h5", "solution.xdmf", "solution.vtu",
                          "metric.h5", "metric.xdmf", "wall_cp.csv", "residual.csv", "report.json"})
      EXPECT_TRUE(fs::exists(d / f)) << d / f;
    const hymesh::MeshData mesh = hymesh::read_mesh_file(d / "mesh.h5");
    EXPECT_TRUE(hymesh::check_mesh(mesh.mesh).ok());
    const hymesh::MeshData solution = hymesh::read_mesh_file(d / "solution.h5");
    const hymesh::MeshData metric = hymesh::read_mesh_file(d / "metric.h5");
    EXPECT_EQ(solution.mesh.num_cells(), mesh.mesh.num_cells());
    EXPECT_EQ(metric.mesh.num_cells(), mesh.mesh.num_cells());
    auto has = [](const hymesh::MeshData& m, const std::string& name) {
      for (const auto& f : m.fields)
        if (f.name == name) return true;
      return false;
    };
    // The solution is a restart for `hymesh solve` (its conserved field); the metric file holds
    // the tensor and its spacings.
    EXPECT_TRUE(has(solution, "rho"));
    EXPECT_TRUE(has(solution, "conserved"));
    for (const char* f : {"metric_m11", "metric_m12", "metric_m22", "metric_h1", "metric_h2"})
      EXPECT_TRUE(has(metric, f)) << f;
    const nlohmann::json cycle = nlohmann::json::parse(std::ifstream(d / "report.json"));
    for (const char* stage : {"mesh", "solve", "metric", "transfer"})
      EXPECT_TRUE(cycle["stage_time_s"].contains(stage)) << stage;
  }
  fs::remove_all(out);
}

// The drag goal: each cycle solves the drag's adjoint (reported, converged) and writes it with
// the metric it weighted.
TEST(AdaptCommand, DragGoalSolvesAndWritesTheAdjoint) {
  const fs::path out = fresh_dir("ramp_goal");
  const std::string ramp = std::string(HYMESH_SOURCE_DIR) + "/cases/ramp30";
  ASSERT_EQ(run(ramp + " -o " + out.string() +
                " --goal drag --cycles 2 --complexity 400 --iterations 100 --threads 1 --no-pictures"),
            0);
  const nlohmann::json report = nlohmann::json::parse(std::ifstream(out / "report.json"));
  EXPECT_EQ(report["adapt"]["goal"], "drag");
  ASSERT_EQ(report["cycles"].size(), 2u);
  for (int k = 0; k < 2; ++k) {
    const auto& c = report["cycles"][k];
    EXPECT_TRUE(c["adjoint"]["converged"].get<bool>()) << "cycle " << k;
    EXPECT_GE(c["adjoint"]["drop_orders"].get<double>(), 6.0) << "cycle " << k;
    EXPECT_GT(c["stage_time_s"]["adjoint"].get<double>(), 0.0) << "cycle " << k;
    const hymesh::MeshData metric =
        hymesh::read_mesh_file(out / ("cycle-" + std::to_string(k)) / "metric.h5");
    double largest = 0.0;
    bool found = false;
    for (const auto& f : metric.fields)
      if (f.name == "adjoint_rho") {
        found = true;
        for (double v : f.values) largest = std::max(largest, std::abs(v));
      }
    EXPECT_TRUE(found) << "cycle " << k;
    EXPECT_GT(largest, 0.0) << "cycle " << k;  // the ramp's drag depends on the flow
  }
  fs::remove_all(out);
  EXPECT_NE(run(ramp + " -o " + out.string() + " --goal lift --cycles 1 --no-pictures"), 0);
  EXPECT_FALSE(fs::exists(out / "report.json"));
  // Without a slip wall there is no drag to aim at: the ramp's wall as a symmetry line.
  std::stringstream text;
  text << std::ifstream(ramp + "/case.toml").rdbuf();
  std::string flow = text.str();
  const std::size_t at = flow.find("type = \"slip_wall\"");
  ASSERT_NE(at, std::string::npos);
  flow.replace(at, std::string("type = \"slip_wall\"").size(), "type = \"symmetry\"");
  const fs::path flow_file = fs::temp_directory_path() / "hymesh_test_adapt_goal_no_wall.toml";
  std::ofstream(flow_file) << flow;
  EXPECT_NE(run(ramp + " -o " + out.string() + " --flow " + flow_file.string() +
                " --goal drag --cycles 1 --no-pictures"),
            0);
  EXPECT_FALSE(fs::exists(out / "report.json"));
  fs::remove(flow_file);
}

// The uniform reference sequence: each level has about four times the cells of the one before
// (every spacing halved), and a level that the split-tree cannot make is refused.
TEST(AdaptCommand, UniformLevelsQuadrupleTheCells) {
  const fs::path out = fresh_dir("uniform");
  const std::string ramp = std::string(HYMESH_SOURCE_DIR) + "/cases/ramp30";
  // Three iterations: the meshes are what is tested; the loop says its solves did not converge.
  ASSERT_EQ(run(ramp + " -o " + out.string() +
                " --uniform 1,2 --iterations 3 --threads 1 --no-pictures"),
            kNotConverged);
  const nlohmann::json report = nlohmann::json::parse(std::ifstream(out / "report.json"));
  ASSERT_EQ(report["cycles"].size(), 2u);
  EXPECT_EQ(report["mode"], "uniform");
  const double ratio = report["cycles"][1]["cells"].get<double>() /
                       report["cycles"][0]["cells"].get<double>();
  EXPECT_GT(ratio, 3.0);
  EXPECT_LT(ratio, 5.0);
  fs::remove_all(out);
  EXPECT_NE(run(ramp + " -o " + out.string() + " --uniform 1,3 --no-pictures"), 0);
  EXPECT_FALSE(fs::exists(out / "report.json"));
  fs::remove_all(out);
}

// --surface-level refines the geometry's segments on every cycle of an adapted loop: the first
// cycle has more cells than the plain case's, and a level the tree cannot make is refused.
TEST(AdaptCommand, SurfaceLevelRefinesTheGeometry) {
  const fs::path plain = fresh_dir("plain"), fine = fresh_dir("fine");
  const std::string ramp = std::string(HYMESH_SOURCE_DIR) + "/cases/ramp30";
  const std::string common = " --cycles 1 --iterations 2 --threads 1 --no-pictures";
  ASSERT_EQ(run(ramp + " -o " + plain.string() + common), kNotConverged);
  ASSERT_EQ(run(ramp + " -o " + fine.string() + common + " --surface-level 2"), kNotConverged);
  const auto cells = [](const fs::path& d) {
    return nlohmann::json::parse(std::ifstream(d / "report.json"))["cycles"][0]["cells"].get<int>();
  };
  EXPECT_GT(cells(fine), cells(plain));
  fs::remove_all(fine);
  EXPECT_NE(run(ramp + " -o " + fine.string() + common + " --surface-level 3"), 0);
  EXPECT_FALSE(fs::exists(fine / "report.json"));
  fs::remove_all(plain);
  fs::remove_all(fine);
}

TEST(AdaptCommand, BadScheduleFailsWithoutReport) {
  const fs::path out = fresh_dir("bad");
  const std::string ramp = std::string(HYMESH_SOURCE_DIR) + "/cases/ramp30";
  EXPECT_NE(run(ramp + " -o " + out.string() + " --complexity -5 --no-pictures"), 0);
  EXPECT_FALSE(fs::exists(out / "report.json"));
  EXPECT_NE(run(ramp + " -o " + out.string() + " --output-form hexagons --no-pictures"), 0);
  EXPECT_FALSE(fs::exists(out / "report.json"));
  fs::remove_all(out);
}

// A solve that diverges (explicit steps at CFL 50) stops the loop with an error, writes no report
// and no cycle folder, and leaves the cycle's mesh and iterations in cycle-0-failed/ for a look.
TEST(AdaptCommand, DivergedCycleLeavesItsMeshAside) {
  const fs::path out = fresh_dir("diverged");
  const std::string ramp = std::string(HYMESH_SOURCE_DIR) + "/cases/ramp30";
  std::ifstream in(ramp + "/case.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string flow = text.str();
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"[flow]\n", "[flow]\nscheme = \"explicit\"\ncfl = 50.0\n"}}) {
    const auto at = flow.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    flow.replace(at, from.size(), to);
  }
  fs::create_directories(out);
  const fs::path flow_file = out / "diverging.toml";
  std::ofstream(flow_file) << flow;
  const fs::path loop = out / "loop";
  EXPECT_NE(run(ramp + " --flow " + flow_file.string() + " -o " + loop.string() +
                " --cycles 1 --iterations 20 --threads 1 --no-pictures"),
            0);
  EXPECT_FALSE(fs::exists(loop / "report.json"));
  EXPECT_FALSE(fs::exists(loop / "cycle-0"));
  const hymesh::MeshData failed = hymesh::read_mesh_file(loop / "cycle-0-failed" / "mesh.h5");
  EXPECT_GT(failed.mesh.num_cells(), 100);
  EXPECT_TRUE(hymesh::check_mesh(failed.mesh).ok());
  EXPECT_TRUE(fs::exists(loop / "cycle-0-failed" / "residual.csv"));
  fs::remove_all(out);
}
