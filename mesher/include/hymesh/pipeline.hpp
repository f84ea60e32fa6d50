#pragma once
// The meshing pipeline behind `hymesh mesh`: stages run in order and each reports its time.
//
//   geometry    read the case's loop files, place the bodies, make the outer boundary, validate
//   viscous     layers on every body with first_height > 0 (extrude_layers)
//   sources     metric sources: geometry segments, spacing boxes, meshes to mimic, and the
//               viscous fronts (see below)
//   tree        refine the split-tree to the metric, enforce the constraints
//   background  leaves -> cells (polygon / mixed / triangles)
//   carve_stitch  remove voxels at the barriers, flood fill, constrained Delaunay of the gap
//               (carve_and_stitch: Steiner points on by default, the gap widened where the
//               fronts forbid 20-degree triangles)
//   assemble    one conforming mesh with the case's boundary markers, in the case's form
//   check       check_mesh and count_crossing_edges on the result
//
// Front sources (beyond the thesis, which leaves the background's spacing at the layers open):
// every edge of a viscous outer front becomes an isotropic metric source of its own length over
// the box of the circle through its ends grown by `front_source_reach` times that length. The
// voxels next to the front are then as large as the stack's outermost cells, so the gap between
// them is stitched with near-equilateral triangles instead of slivers between a fine front and
// coarse voxels (or the reverse).
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hymesh/case_file.hpp"
#include "hymesh/geometry.hpp"
#include "hymesh/geometry_check.hpp"
#include "hymesh/memory.hpp"  // keep_freed_memory_for_reuse, for the programs that run the chain
#include "hymesh/mesh.hpp"
#include "hymesh/metric.hpp"
#include "hymesh/split_tree.hpp"
#include "hymesh/stitch.hpp"
#include "hymesh/validity.hpp"
#include "hymesh/viscous.hpp"

namespace hymesh {

// The last stage to run.
enum class Stage { background, viscous, full };
std::string_view stage_name(Stage s);
std::optional<Stage> stage_from_name(std::string_view name);

struct StageTiming {
  std::string stage;
  double seconds = 0.0;      // wall
  double cpu_seconds = 0.0;  // CPU of all the process's threads (on a shared machine the work
                             // done, where the wall time also counts waiting for a core)
};

// The memory a full mesh will take, estimated before the stitch (the stage that makes most of
// the cells of a fine wall): the layers' and the background's cells are known then, and the
// stitch makes about kStitchCellsPerFrontPoint triangles per point of the fronts it meshes
// between (the viscous fronts and the loops without layers). A run holds about
// kPeakBytesPerCell bytes per output cell at its peak (meshing, checking and writing) on top of
// kBaseBytes (the program and its libraries). Measured with `hymesh mesh` (docs/mesher.md,
// "Large inputs"); the estimate errs high.
inline constexpr double kStitchCellsPerFrontPoint = 4.0;
inline constexpr double kPeakBytesPerCell = 600.0;
inline constexpr double kBaseBytes = 128.0 * 1024.0 * 1024.0;

struct MemoryEstimate {
  Index cells = 0;           // estimated cells of the full mesh
  double bytes = 0.0;        // kBaseBytes + cells x kPeakBytesPerCell
  double limit_bytes = 0.0;  // what it was held against (0: unknown, not checked)
};

struct PipelineResult {
  Geometry geometry;              // validated, oriented
  GeometryReport geometry_report;
  std::vector<MetricSource> sources;
  std::optional<SplitTree> tree;
  SplitTreeStats tree_stats;
  std::vector<TreeViolation> tree_violations;    // check_split_tree on the final tree
  std::vector<TreeViolation> metric_violations;  // check_metric_conformity on the final tree
  ViscousResult viscous;          // layers (stage viscous and later)
  CarvedStitch carved;            // carving and stitching (stage full)
  Mesh mesh;                      // the last stage's mesh: background, layers, or assembled
  // Stage full: check_mesh and count_crossing_edges of the assembled mesh.
  std::optional<ValidityReport> validity;
  Index crossing_edges = 0;
  Index clearance_retries = 0;    // extrusions repeated with more front clearance (see options)
  std::vector<StageTiming> timings;
  MemoryEstimate memory;          // stage full: made before the stitch
};

struct PipelineOptions {
  StitchOptions stitch;             // Steiner points on by default
  // Cut voxels within half a front edge of the viscous fronts and bodies too, and prune voxels
  // left with fewer than two voxel neighbours or in islands of fewer than eight (carve.hpp).
  CarveOptions carve{.tolerance = 0.5, .segment_tolerance = 0.5, .min_neighbours = 2,
                     .min_island = 8};
  int widen_rounds = 3;             // carve_and_stitch max_rounds
  // The layer options: the case's [viscous] table (Case::viscous) unless set here.
  std::optional<ViscousOptions> viscous;
  bool front_sources = true;        // metric sources along the viscous fronts
  // More (tensor, extent) pairs for the tree, e.g. a solution's metric field in the adaptation
  // loop: they enter exactly like the geometry's own sources.
  std::vector<MetricSource> extra_sources;
  double front_source_reach = 2.0;  // their extent, in front-edge lengths around the edge
  // When the stitch's smallest angle is below retry_below_deg because the fronts are too close
  // (encroachment-limited triangles), the layers are extruded again with 3x + 1 the front
  // clearance, up to clearance_retries times; the better stitch is kept.
  double retry_below_deg = 1.0;
  int clearance_retries = 2;
  // The full mesh's estimated memory (MemoryEstimate) is held against this many bytes before
  // the stitch, and the run refused with InputError when over it; unset: the memory the system
  // can give (available_memory_bytes), not checked where that is unknown.
  std::optional<double> memory_limit_bytes;
  // Called as each stage starts, with its name (progress lines); may be empty.
  std::function<void(std::string_view stage)> on_stage;
};

// The estimate for a geometry's layers and background (above).
MemoryEstimate estimate_mesh_memory(const Geometry& geometry, const ViscousResult& viscous, const Mesh& background);

// The root voxel for a geometry: its bounding box grown by `margin` times its larger side.
Box background_root_box(const Geometry& geometry, double margin);

// Metric sources of a case for a geometry: its segments, the spacing boxes and the meshes to
// mimic (read through read_mesh_file).
std::vector<MetricSource> case_sources(const Case& c, const Geometry& geometry);

// Sources along the outer loop for carving: voxels between the outer loop and the root box are
// at most the outer segment length and a quarter of the free band, so the voxels that carving
// cuts at the outer loop never reach the root box (the carved front stays one closed loop
// around the gap; cut voxels on the box side would open it). Each source covers its segment grown
// by the band; with reach > 0 by min(band, max(reach, 4 x its length)) instead, so that a root
// box grown for long segments (CaseMeshOptions::outer_margin) does not spread the short ones'
// spacing over the whole domain.
std::vector<MetricSource> outer_sources(const Geometry& geometry, const Box& root, double reach = 0.0);

// Sources along the viscous fronts (see the top of this file).
std::vector<MetricSource> front_sources(const ViscousResult& v, double reach);

PipelineResult run_pipeline(const Case& c, Stage last = Stage::full,
                            const PipelineOptions& options = {});

}  // namespace hymesh
