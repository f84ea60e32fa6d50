#include <gtest/gtest.h>

#include <algorithm>

#include "hymesh/error.hpp"
#include "hymesh/partition.hpp"
#include "solver_test_meshes.hpp"

using namespace hymesh;

TEST(Partition, EveryPartGetsCellsAndTheCutIsSmall) {
  const FvGeometry g = build_fv_geometry(test::hybrid_mesh(24));
  for (int parts : {2, 3, 4, 7}) {
    const CellPartition p = partition_cells(g, parts);
    ASSERT_EQ(static_cast<Index>(p.part.size()), g.num_cells());
    ASSERT_EQ(static_cast<int>(p.cells_per_part.size()), parts);
    Index total = 0;
    for (Index n : p.cells_per_part) {
      EXPECT_GT(n, 0);
      total += n;
    }
    EXPECT_EQ(total, g.num_cells());
    // A k-way cut of a 2-D mesh of N cells cuts about sqrt(k N) faces; far more means a bad
    // (or random) partition.
    EXPECT_LT(p.edge_cut, 4.0 * std::sqrt(static_cast<double>(parts) * g.num_cells())) << parts;
    EXPECT_LT(p.imbalance, 1.1) << parts;
    EXPECT_GT(p.edge_cut, 0);
  }
}

TEST(Partition, TheSameMeshGivesTheSamePartition) {
  const FvGeometry g = build_fv_geometry(test::polygon_mesh(16));
  EXPECT_EQ(partition_cells(g, 3).part, partition_cells(g, 3).part);
}

TEST(Partition, DescribeCountsCutFacesAndWeights) {
  const FvGeometry g = build_fv_geometry(test::quad_mesh(4));  // 4 x 4 quads
  std::vector<int> part(g.num_cells());
  for (Index c = 0; c < g.num_cells(); ++c) part[c] = g.centroid[c].x < 0.5 ? 0 : 1;
  const CellPartition p = describe_partition(g, part, 2);
  EXPECT_EQ(p.edge_cut, 4);  // one column of four faces
  EXPECT_DOUBLE_EQ(p.imbalance, 1.0);
  part[0] = 2;
  EXPECT_THROW(describe_partition(g, part, 2), std::invalid_argument);
}

TEST(Partition, MoreRanksThanCellsIsRefusedWithBothCounts) {
  const FvGeometry g = build_fv_geometry(test::quad_mesh(2));
  try {
    partition_cells(g, 5);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("5 ranks"), std::string::npos) << what;
    EXPECT_NE(what.find("4 cells"), std::string::npos) << what;
  }
  EXPECT_THROW(partition_cells(g, 0), InputError);
  EXPECT_EQ(partition_cells(g, 1).edge_cut, 0);
}
