#pragma once
// The quality report: one JSON object that `hymesh quality --json` writes and that the reports of
// `hymesh mesh` and the solver embed, and the text table `hymesh quality` prints (in the spirit of
// the thesis's Tables 7.1-7.6, with each metric's minimum, mean and maximum in its own column).
//
// JSON layout (per-cell metric definitions in quality.hpp):
//   { "points": N,                                   // all points of the mesh
//     "cells": {"total", "triangle", "quad", "polygon"},  // by node count
//     "markers": {"<marker>": boundary edge count, ...},
//     "regions": { "<region>": REGION, ... },        // only regions that have cells
//     "all": REGION,                                 // every cell
//     "valid": { "ok", "negative_cells", "clockwise_cells", "degenerate_cells",
//                "duplicate_points", "near_duplicate_points", "nonmanifold_edges",
//                "open_boundary_edges", "structure_errors", "watertight",
//                "area_relative_error", "cell_area", "boundary_area",
//                "problems": [first ~20 as text], "problems_total" } }
//   REGION = { "cells", "points" (distinct nodes used), "triangles", "quads", "polygons",
//              "negative_cells",
//              "min_area", "mean_area", "max_area",
//              "min_angle_deg" (smallest angle), "mean_min_angle_deg",
//              "max_angle_deg" (largest angle), "mean_max_angle_deg",
//              "max_aspect_ratio", "mean_aspect_ratio", "min_scaled_jacobian",
//              "mean_scaled_jacobian", "max_condition", "mean_condition", "max_skew", "mean_skew",
//              "min_shape", "mean_shape",
//              "metrics": { "<metric>": {"count", "min", "mean", "max"} } }
// A value that is undefined (no cell with that metric, e.g. skew on triangles) or infinite (an
// inverted cell's condition number) is null; `valid` says which.
#include <nlohmann/json.hpp>
#include <string>

#include "hymesh/mesh.hpp"
#include "hymesh/quality.hpp"
#include "hymesh/validity.hpp"

namespace hymesh {

nlohmann::json quality_json(const Mesh& mesh);
// From results already computed (summarize_quality(mesh), check_mesh(mesh)).
nlohmann::json quality_json(const Mesh& mesh, const QualitySummary& summary,
                            const ValidityReport& validity);

// The table: a header with point and cell counts, then one block per region with cells and one
// for all cells (rows: metrics; columns: min, mean, max), then the validity summary.
std::string quality_table(const Mesh& mesh);
std::string quality_table(const Mesh& mesh, const QualitySummary& summary,
                          const ValidityReport& validity);

// What `hymesh quality` decides of a mesh: the quality JSON with "valid" completed by the accepted
// relative area difference ("area_tolerance") and its verdict ("ok"), and with `crossings` the
// count of crossing or touching edge pairs ("crossing_edges"; any one makes the mesh invalid).
struct QualityCheck {
  QualitySummary summary;
  ValidityReport validity;
  CrossingReport crossings;  // empty unless asked for
  nlohmann::json json;
  bool valid = false;
};
QualityCheck check_quality(const Mesh& mesh, double area_tolerance = 1e-10, bool crossings = false);

}  // namespace hymesh
