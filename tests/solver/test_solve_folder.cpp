// The folder of one solve (solve_folder.hpp) on a small ramp with the free stream as its
// "solution": every file is there, report.json holds the result, the info and the extra keys,
// the metadata names each boundary's kind, the CGNS file reads back with the state, and
// wall_cp.csv lists every wall point.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <unistd.h>

#include "hymesh/io.hpp"
#include "hymesh/solve_folder.hpp"

using namespace hymesh;
namespace fs = std::filesystem;

namespace {
FlowConfig small_ramp_flow() {
  FlowConfig flow = parse_flow_config(R"([flow]
mach = 3.0
alpha_deg = 0.0
[flow.boundary.inflow]
type = "supersonic_inflow"
[flow.boundary.outflow]
type = "supersonic_outflow"
[flow.boundary.wall]
type = "slip_wall"
[flow.boundary.top]
type = "supersonic_outflow"
[flow.mesh]
generator = "ramp"
nx = 12
ny = 10
)",
                                      "ramp.toml");
  return flow;
}
}  // namespace

TEST(SolveFolder, WritesEveryFileAndTheReport) {
  const FlowConfig flow = small_ramp_flow();
  const Mesh mesh = generate_flow_mesh(*flow.mesh);
  const FvGeometry g = build_fv_geometry(mesh);
  const std::vector<Conserved> state(mesh.num_cells(), Conserved{1.0, 0.5, 0.0, 2.5});
  SolveResult r;
  r.iterations = 7;
  r.converged = true;
  r.forces.cl = 0.25;
  r.forces.cd = 0.125;
  r.message = "converged: test";
  r.history = {IterationRecord::at(0, 1.0, r.forces, 10.0, 2)};
  r.wall_cp = {WallPoint{}, WallPoint{}};
  r.wall_cp[1].cp = -0.5;
  r.wall_cp[0].marker = r.wall_cp[1].marker = static_cast<int>(
      std::find(mesh.markers.begin(), mesh.markers.end(), "wall") - mesh.markers.begin());
  SolveFolderInfo info;
  info.program = "test";
  info.mesh_source = "ramp";
  info.restart = "before.h5";
  info.extra = {{"angle_note", "x"}};
  const fs::path out = fs::temp_directory_path() / ("hymesh_test_solve_folder_" + std::to_string(::getpid()));
  fs::remove_all(out);
  write_solve_folder(out, flow, mesh, g, state, r, info);
  for (const char* f : {"solution.cgns", "solution.h5", "solution.xdmf", "solution.vtu", "wall_cp.csv", "residual.csv",
                        "report.json", "wall_cp.png", "residual.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::ifstream in(out / "report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["cl"].get<double>(), 0.25);
  EXPECT_EQ(j["iterations"], 7);
  EXPECT_EQ(j["restart"], "before.h5");
  EXPECT_EQ(j["mesh"], "ramp");
  EXPECT_EQ(j["angle_note"], "x");
  EXPECT_EQ(j["cells"], mesh.num_cells());
  const MeshData back = read_mesh_file(out / "solution.cgns");
  EXPECT_EQ(back.mesh.num_cells(), mesh.num_cells());
  ASSERT_NE(back.find_field("rho"), nullptr);
  EXPECT_DOUBLE_EQ(back.find_field("rho")->values[3], 1.0);
  std::ifstream cp(out / "wall_cp.csv");
  std::string line;
  int lines = 0;
  while (std::getline(cp, line)) ++lines;
  EXPECT_EQ(lines, 3);
  fs::remove_all(out);
}

TEST(SolveFolder, MetadataNamesEachBoundaryKind) {
  const FlowConfig flow = small_ramp_flow();
  const Mesh mesh = generate_flow_mesh(*flow.mesh);
  const std::vector<Conserved> state(mesh.num_cells(), Conserved{1.0, 0.5, 0.0, 2.5});
  const MeshData d = solution_file_data(mesh, state, flow, "test", 3, Forces{0.5, 0.25, 0.0});
  std::map<std::string, std::string> meta(d.metadata.begin(), d.metadata.end());
  EXPECT_EQ(meta["solver"], "test");
  EXPECT_EQ(meta["iterations"], "3");
  EXPECT_EQ(meta["cl"], "0.5");
  EXPECT_EQ(meta[std::string(kMetaBoundaryKindPrefix) + "wall"], "slip_wall");
  EXPECT_EQ(meta[std::string(kMetaBoundaryKindPrefix) + "inflow"], "supersonic_inflow");
}
