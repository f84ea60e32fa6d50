#include <gtest/gtest.h>

#include <string>

#include "hymesh/pipeline.hpp"
#include "hymesh/validity.hpp"

using namespace hymesh;

TEST(Pipeline, Naca0012BackgroundInAllForms) {
  Case c = read_case(std::string(HYMESH_SOURCE_DIR) + "/cases/naca0012");
  for (OutputForm f : {OutputForm::polygon, OutputForm::mixed, OutputForm::triangles}) {
    SCOPED_TRACE(std::string(output_form_name(f)));
    c.mesh.output = f;
    const PipelineResult r = run_pipeline(c, Stage::background);
    EXPECT_TRUE(r.tree_violations.empty());
    EXPECT_TRUE(r.metric_violations.empty());
    EXPECT_GT(r.tree_stats.leaves, 1000);
    const ValidityReport v = check_mesh(r.mesh);
    EXPECT_TRUE(v.ok()) << v.summary();
    // The background covers the root box, which holds the whole far-field circle.
    const Box root = r.tree->root_box();
    EXPECT_NEAR(v.cell_area, root.width() * root.height(), 1e-9 * v.cell_area);
    const Box outer = bounding_box(r.geometry.loops[0]);
    EXPECT_TRUE(root.contains(outer.lo) && root.contains(outer.hi));
    ASSERT_GE(r.timings.size(), 4u);
    EXPECT_EQ(r.timings.back().stage, "background");
    // Near the airfoil the leaves are as fine as its segments: the smallest leaf is below the
    // smallest segment (cosine spacing at the leading edge) times two.
    EXPECT_LT(r.tree_stats.min_leaf_size, 0.01);
  }
}
