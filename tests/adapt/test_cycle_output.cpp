// A cycle's files (cycle_output.hpp) on a small structured ramp with the free stream as its
// "solution": every file of DIR/cycle-K/ is there (the CGNS solution read back), its report.json holds the record and the
// extra figures, the metric file's fields follow the adjoint, a refined loop held in memory is
// written, and a failed cycle goes to its own folder.
#include <gtest/gtest.h>

#include <fstream>

#include "hymesh/cycle_output.hpp"
#include "hymesh/geometry_io.hpp"
#include "hymesh/io.hpp"

using namespace hymesh;
namespace fs = std::filesystem;

namespace {
fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() /
                     ("hymesh_test_cycle_output_" + name + "_" +
                      std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(d);
  return d;
}

FlowMeshSpec small_ramp() {
  FlowMeshSpec s;
  s.generator = "ramp";
  s.nx = 12;
  s.ny = 10;
  return s;
}
}  // namespace

TEST(CycleOutput, WritesEveryFileOfTheCycle) {
  const Mesh mesh = generate_flow_mesh(small_ramp());
  FlowConfig flow;
  CycleSolution s;
  s.geometry = build_fv_geometry(mesh);
  s.transfer_orders = 1.25;
  const std::vector<Conserved> state(mesh.num_cells(), Conserved{1.0, 0.5, 0.0, 2.5});
  const std::vector<Metric> metric(mesh.num_cells(), isotropic_metric(0.1));
  CycleRecord r;
  r.cycle = 3;
  r.cells = mesh.num_cells();
  Case geometry;
  geometry.outer.kind = OuterBoundary::Kind::file;
  RawLoop square;
  square.points = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  square.lines.assign(4, 0);
  square.segment_names = {"wall", "wall", "top", "top"};
  geometry.outer.loop = square;
  const fs::path out = fresh_dir("files");
  const nlohmann::json listed =
      write_cycle_files(out, CycleData{r, mesh, state, metric, s, geometry, flow}, {{"surface_spacing", {{"pieces", 4}}}});
  const fs::path dir = out / "cycle-3";
  for (const char* f : {"mesh.h5", "solution.h5", "solution.vtu", "solution.cgns", "metric.h5", "wall_cp.csv",
                        "residual.csv", "report.json", "geometry/outer.dat"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // The CGNS solution reads back with the mesh's cells, markers and the state.
  const MeshData cgns = read_mesh_file(dir / "solution.cgns");
  EXPECT_EQ(cgns.mesh.num_cells(), mesh.num_cells());
  EXPECT_EQ(cgns.mesh.markers, mesh.markers);
  const CellField* rho = cgns.find_field("rho");
  ASSERT_NE(rho, nullptr);
  ASSERT_EQ(rho->values.size(), state.size());
  EXPECT_DOUBLE_EQ(rho->values[7], 1.0);
  EXPECT_EQ(listed["transfer_residual_orders"].get<double>(), 1.25);
  EXPECT_EQ(listed["surface_spacing"]["pieces"], 4);
  std::ifstream in(dir / "report.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["cycle"], 3);
  EXPECT_EQ(j["cells"], mesh.num_cells());
  EXPECT_TRUE(j.contains("quality"));
  EXPECT_EQ(j["surface_spacing"]["pieces"], 4);
  // The outer loop as written reads back as the loop held in memory.
  const RawLoop back = read_loop_file(dir / "geometry/outer.dat").loops.at(0);
  EXPECT_EQ(back.points, square.points);
  EXPECT_EQ(back.segment_names, square.segment_names);
  EXPECT_EQ(read_mesh_file(dir / "metric.h5").fields.size(), 6u);
  fs::remove_all(out);
}

TEST(CycleOutput, MetricFieldsCarryTheAdjointThatWeightedThem) {
  const std::vector<Metric> metric(3, Metric{4.0, 0.0, 1.0});
  const std::vector<CellField> plain = metric_fields(metric, {});
  ASSERT_EQ(plain.size(), 6u);
  EXPECT_EQ(plain[3].name, "metric_h1");
  EXPECT_DOUBLE_EQ(plain[3].values[0], 0.5);  // 1 / sqrt(4)
  EXPECT_DOUBLE_EQ(plain[4].values[0], 1.0);
  const std::vector<Conserved> adjoint(3, Conserved{1, 2, 3, 4});
  const std::vector<CellField> with = metric_fields(metric, adjoint);
  ASSERT_EQ(with.size(), 10u);
  EXPECT_EQ(with[9].name, "adjoint_rhoE");
  EXPECT_EQ(with[9].values[2], 4.0);
}

TEST(CycleOutput, AFailedCycleHasItsOwnFolder) {
  const Mesh mesh = generate_flow_mesh(small_ramp());
  SolveResult solve;
  solve.message = "diverged at cell 7";
  const fs::path out = fresh_dir("failed");
  const fs::path dir = write_failed_cycle(out, 2, mesh, solve);
  EXPECT_EQ(dir, out / "cycle-2-failed");
  EXPECT_TRUE(fs::exists(dir / "mesh.h5"));
  EXPECT_TRUE(fs::exists(dir / "residual.csv"));
  EXPECT_FALSE(fs::exists(out / "cycle-2"));
  fs::remove_all(out);
}
