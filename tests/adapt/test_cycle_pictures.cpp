// A cycle's pictures (cycle_pictures.hpp): the whole mesh and, per zoom window, the mesh, the
// Mach number and the metric's spacing; the adjoint's only when there is one.
#include <gtest/gtest.h>

#include <filesystem>

#include "hymesh/cycle_pictures.hpp"
#include "hymesh/flow_config.hpp"

using namespace hymesh;
namespace fs = std::filesystem;

TEST(CyclePictures, OnePerZoomWindowAndField) {
  FlowMeshSpec spec;
  spec.generator = "ramp";
  spec.nx = 12;
  spec.ny = 10;
  const Mesh mesh = generate_flow_mesh(spec);
  Case c;
  c.name = "ramp";
  c.zoom.push_back({"corner", Box{{0.3, 0.0}, {0.8, 0.4}}});
  const std::vector<Conserved> state(mesh.num_cells(), Conserved{1.0, 0.5, 0.0, 2.5});
  const std::vector<Metric> metric(mesh.num_cells(), isotropic_metric(0.1));
  const fs::path dir = fs::temp_directory_path() /
                       ("hymesh_test_cycle_pictures_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  write_cycle_pictures(dir, c, 0, mesh, state, metric, {});
  for (const char* f : {"mesh.png", "mesh_corner.png", "mach_corner.png", "metric_corner.png"})
    EXPECT_GT(fs::file_size(dir / f), 0u) << f;
  EXPECT_FALSE(fs::exists(dir / "adjoint_corner.png"));
  const std::vector<Conserved> adjoint(mesh.num_cells(), Conserved{1, 0, 0, 0});
  write_cycle_pictures(dir, c, 0, mesh, state, {}, adjoint);
  EXPECT_TRUE(fs::exists(dir / "adjoint_corner.png"));
  fs::remove_all(dir);
}
