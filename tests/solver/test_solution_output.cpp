#include <gtest/gtest.h>

#include "hymesh/error.hpp"
#include "hymesh/mesh_generators.hpp"
#include "hymesh/solution_output.hpp"

using namespace hymesh;

TEST(SolutionOutput, FieldsAndRestartStateRoundTrip) {
  RectangleGrid grid;
  grid.nx = 3;
  grid.ny = 2;
  const Mesh m = rectangle_quads(grid);
  std::vector<Conserved> U(m.num_cells());
  for (Index c = 0; c < m.num_cells(); ++c)
    U[c] = to_conserved({1.0 + 0.1 * c, 0.5, -0.2 * c, 0.7 + 0.01 * c});
  const MeshData d = solution_mesh_data(m, U);
  const CellField* p = d.find_field("p");
  const CellField* mach = d.find_field("mach");
  ASSERT_TRUE(p && mach);
  EXPECT_NEAR(p->values[4], 0.74, 1e-12);
  EXPECT_NEAR(mach->values[0], std::sqrt(0.25) / std::sqrt(1.4 * 0.7 / 1.0), 1e-12);
  const auto back = state_from_mesh_data(d, "run.h5");
  ASSERT_EQ(back.size(), U.size());
  for (std::size_t c = 0; c < U.size(); ++c)
    for (int k = 0; k < 4; ++k) EXPECT_EQ(back[c][k], U[c][k]);
}

TEST(SolutionOutput, RestartStateIsChecked) {
  RectangleGrid grid;
  const Mesh m = rectangle_quads(grid);
  std::vector<Conserved> U(m.num_cells(), to_conserved({1.0, 0.0, 0.0, 1.0}));
  MeshData d = solution_mesh_data(m, U);
  d.fields.back().values[3] = -1.0;  // negative energy in cell 0
  EXPECT_THROW(state_from_mesh_data(d, "run.h5"), InputError);
  d.fields.back().values.pop_back();
  EXPECT_THROW(state_from_mesh_data(d, "run.h5"), InputError);
  d.fields.pop_back();
  EXPECT_THROW(state_from_mesh_data(d, "run.h5"), InputError);
}
