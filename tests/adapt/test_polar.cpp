// A polar of solves (polar.hpp) on a coarse NACA 0012 O-grid at M 0.5: every angle converges to
// the cold start's absolute level, the warm starts take fewer iterations than the cold one, the
// symmetric airfoil's lift is odd in alpha and rises with it, worker processes give the same
// forces, and the polar's files (csv, json, PNGs, each angle's folder) are written and read back.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/polar.hpp"
#include "png_image.hpp"

using namespace hymesh;
namespace fs = std::filesystem;

namespace {

FlowConfig coarse_naca() {
  const fs::path file = fs::path(HYMESH_SOURCE_DIR) / "cases/naca0012/flow_m05.toml";
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_flow_config(ss.str(), file,
                           std::vector<CaseOverride>{CaseOverride::integer("flow.mesh", "points_per_side", 24, "test"),
                                                     CaseOverride::integer("flow.mesh", "radial_cells", 16, "test"),
                                                     CaseOverride::number("flow.mesh", "farfield_radius", 20.0, "test")});
}

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("hymesh_test_polar_" + name + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(Polar, FolderNamesAndFlowAtAlpha) {
  EXPECT_EQ(polar_folder_name(2.0), "alpha_+2.00");
  EXPECT_EQ(polar_folder_name(-0.5), "alpha_-0.50");
  EXPECT_EQ(polar_folder_name(-0.0), "alpha_+0.00");
  const FlowConfig f = flow_at_alpha(coarse_naca(), 3.0);
  EXPECT_EQ(f.alpha_deg, 3.0);
  const Primitive w = freestream_state(f.mach, 3.0);
  for (const FlowBoundary& b : f.boundaries) EXPECT_EQ(b.bc.state.v, w.v);
}

// One test: the worker processes must be forked before this process starts PETSc.
TEST(Polar, SolvesWarmStartConvergeAndWriteTheirFiles) {
  const FlowConfig flow = coarse_naca();
  const Mesh mesh = generate_flow_mesh(*flow.mesh);
  PolarRun run;
  run.alphas = parse_alpha_range("-2:2:1");
  run.plots = false;
  run.jobs = 2;
  run.out = fresh("j2");
  const auto two = run_solve_polar(flow, mesh, "test O-grid", run);
  run.jobs = 1;
  run.out = fresh("j1");
  std::size_t lines = 0;
  run.on_point = [&](const PolarPoint&, std::size_t, std::size_t) { ++lines; };
  const auto one = run_solve_polar(flow, mesh, "test O-grid", run);
  EXPECT_EQ(lines, 5u);
  ASSERT_EQ(one.size(), 5u);
  ASSERT_EQ(two.size(), 5u);
  for (std::size_t i = 0; i < one.size(); ++i) {
    const PolarPoint& p = one[i];
    ASSERT_TRUE(p.converged && !p.failed) << p.alpha_deg << ": " << p.message;
    ASSERT_TRUE(two[i].converged) << two[i].message;
    EXPECT_GE(p.drop_orders, flow.solver.residual_drop_orders - 1e-9);
    EXPECT_NEAR(two[i].cl, p.cl, 1e-7);
    EXPECT_NEAR(one[4 - i].cl, -p.cl, 1e-6);  // symmetric airfoil, symmetric grid
    if (i > 0) {
      EXPECT_GT(p.cl, one[i - 1].cl);
    }
    if (p.alpha_deg != 0.0) {
      EXPECT_LT(p.iterations, one[2].iterations) << p.alpha_deg;
    }
  }
  EXPECT_FALSE(one[2].warm_from);
  EXPECT_EQ(*one[0].warm_from, -1.0);

  write_polar_files(run.out, one, "test", {{"mach", flow.mach}});
  std::ifstream csv(run.out / "polar.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 5);
  std::ifstream js(run.out / "polar.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j.at("converged").get<int>(), 5);
  EXPECT_EQ(j.at("angles").size(), 5u);
  EXPECT_DOUBLE_EQ(j.at("angles")[3].at("cl").get<double>(), one[3].cl);
  const PolarFile back = read_polar_file(run.out / "polar.json");
  ASSERT_EQ(back.points.size(), 5u);
  EXPECT_EQ(back.points[3].cl, one[3].cl);
  EXPECT_EQ(back.points[0].warm_from, one[0].warm_from);
  EXPECT_EQ(back.title, "test");
  EXPECT_EQ(back.settings.at("mach").get<double>(), flow.mach);
  EXPECT_FALSE(back.settings.contains("angles"));
  EXPECT_THROW(read_polar_file(run.out / "alpha_+1.00" / "report.json"), InputError);
  for (const char* png : {"polar_cl.png", "polar_drag.png", "polar_cm.png"}) {
    const RgbImage img = read_png(run.out / png);
    EXPECT_GT(img.width, 100) << png;
  }
  // Each angle's folder as `hymesh solve` writes it; its solution reads back as a restart.
  const fs::path a1 = run.out / "alpha_+1.00";
  for (const char* f : {"solution.h5", "solution.cgns", "solution.vtu", "wall_cp.csv", "residual.csv", "report.json"})
    EXPECT_TRUE(fs::exists(a1 / f)) << f;
  EXPECT_EQ(read_mesh_file(a1 / "solution.cgns").mesh.num_cells(), mesh.num_cells());
  std::ifstream rj(a1 / "report.json");
  const nlohmann::json r = nlohmann::json::parse(rj);
  EXPECT_DOUBLE_EQ(r.at("cl").get<double>(), one[3].cl);
  EXPECT_EQ(r.at("restart").get<std::string>(), "alpha_+0.00 (its solution)");
  fs::remove_all(run.out);
  fs::remove_all(fresh("j2"));
}
