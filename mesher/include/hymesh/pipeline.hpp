#pragma once
// The meshing pipeline behind `hymesh mesh`: stages run in order and each reports its time.
//
//   geometry    read the case's loop files, place the bodies, make the outer boundary, validate
//   sources     metric sources: geometry segments, spacing boxes, meshes to mimic
//   tree        refine the split-tree to the metric, enforce the constraints
//   background  leaves -> cells (polygon / mixed / triangles)
// Later stages (viscous layers, carving, stitching) append to the same list.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hymesh/case_file.hpp"
#include "hymesh/geometry.hpp"
#include "hymesh/geometry_check.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/metric.hpp"
#include "hymesh/split_tree.hpp"

namespace hymesh {

// The last stage to run.
enum class Stage { background };
std::string_view stage_name(Stage s);
std::optional<Stage> stage_from_name(std::string_view name);

struct StageTiming {
  std::string stage;
  double seconds = 0.0;
};

struct PipelineResult {
  Geometry geometry;              // validated, oriented
  GeometryReport geometry_report;
  std::vector<MetricSource> sources;
  std::optional<SplitTree> tree;
  SplitTreeStats tree_stats;
  std::vector<TreeViolation> tree_violations;    // check_split_tree on the final tree
  std::vector<TreeViolation> metric_violations;  // check_metric_conformity on the final tree
  Mesh mesh;                      // the last stage's mesh
  std::vector<StageTiming> timings;
};

// The root voxel for a geometry: its bounding box grown by `margin` times its larger side.
Box background_root_box(const Geometry& geometry, double margin);

// Metric sources of a case for a geometry: its segments, the spacing boxes and the meshes to
// mimic (read through read_mesh_file).
std::vector<MetricSource> case_sources(const Case& c, const Geometry& geometry);

PipelineResult run_pipeline(const Case& c, Stage last = Stage::background);

}  // namespace hymesh
