#pragma once
// Per-cell quality metrics with the Verdict library's definitions (as VTK's vtkMeshQuality reports
// them; C. J. Stimpson et al., "The Verdict Geometric Quality Library", SAND2007-1751), and
// per-region summaries.
//
// Triangles (nodes p0 p1 p2, edges L0 = p1-p0, L1 = p2-p1, L2 = p0-p2, area A):
//   aspect_ratio     max|Li| (|L0|+|L1|+|L2|) / (4 sqrt(3) A)             equilateral 1
//   condition        (|L0|^2+|L1|^2+|L2|^2) / (4 sqrt(3) A)                 equilateral 1
//   scaled_jacobian  2A / max_i(|Li||Li+1|) * 2/sqrt(3)                     equilateral 1
//                    = 2/sqrt(3) sin(smallest angle), so in [-1, 1] (Verdict quotes the looser
//                    bound 2/sqrt(3)); the right isosceles triangle gives sqrt(2/3)
//   shape            1 / condition                                           equilateral 1
//   skew             NaN (not defined for triangles)
// Quads (p0..p3, corner i between the edges into and out of node i, corner Jacobian
// alpha_i = cross(p_{i+1}-p_i, p_{i-1}-p_i)):
//   aspect_ratio     max|Li| (|L0|+|L1|+|L2|+|L3|) / (4 A)                   square 1
//   condition        max_i (|Li|^2 + |Li-1|^2) / (2 alpha_i)                 square 1
//   scaled_jacobian  min_i alpha_i / (|Li| |Li-1|)                           square 1
//   shape            min_i 2 alpha_i / (|Li|^2 + |Li-1|^2)                   square 1
//   skew             |X1 . X2| of the unit principal axes X1 = (p1-p0)+(p2-p3),
//                    X2 = (p2-p1)+(p3-p0)                                     square 0
// Angles (all cell types): interior angles in degrees, min and max over the corners, measured
// inside the cell (a reflex corner of a non-convex polygon is above 180).
//
// Polygons (five or more nodes). The polygons the mesher makes are split-tree voxels whose
// neighbours' mid-edge nodes hang on their sides: geometrically they are quads with extra nodes on
// straight sides. Their quality is that of the shape, so nodes where the outline goes straight on
// (turn angle below 1e-9 rad) are skipped and the metrics are taken on the remaining "corner
// polygon":
//   - 3 corners: the triangle metrics; 4 corners: the quad metrics. A voxel with hanging nodes thus
//     scores exactly like the same voxel without them, and the straight nodes' 180 degrees do not
//     swamp the maximum-angle statistics (the solver sees the extra faces, the shape is unchanged).
//   - 5 or more corners (a true polygon): aspect_ratio, condition and skew are NaN;
//     shape is the isoperimetric quotient normalised by the regular n-gon's,
//     4 n tan(pi/n) A / P^2 (1 for the regular n-gon, toward 0 for slivers; n = corner count);
//     scaled_jacobian is min_i sin(theta_i) / sin(pi (n-2)/n) over the interior corner angles
//     theta_i (1 for the regular n-gon, negative at a reflex corner).
// Three- and four-node cells are never reduced (a quad with a straight corner is a degenerate
// quad, scaled Jacobian 0). The area is always the full cell's signed (shoelace) area.
//
// Inverted and degenerate cells. A clockwise cell has negative area and negative scaled Jacobian;
// its angles are measured inside the outline as it is (so they are reflex). Where a formula divides
// by a non-positive area or corner Jacobian, aspect_ratio and condition are +infinity and shape is
// 0 (the worst values; Verdict returns its DBL_MAX there), so a max statistic flags the cell.
#include <array>
#include <vector>

#include "hymesh/mesh.hpp"

namespace hymesh {

struct CellQuality {
  double area = 0.0;  // signed; negative for clockwise cells
  double min_angle_deg = 0.0;
  double max_angle_deg = 0.0;
  double aspect_ratio = 0.0;
  double skew = 0.0;  // NaN where undefined (triangles, polygons)
  double condition = 0.0;
  double scaled_jacobian = 0.0;
  double shape = 0.0;
};

// Number of metrics in CellQuality, and their names in declaration order ("area", "min_angle",
// "max_angle", "aspect_ratio", "skew", "condition", "scaled_jacobian", "shape").
inline constexpr int kNumQualityMetrics = 8;
const std::array<const char*, kNumQualityMetrics>& quality_metric_names();
// The k-th metric of q (k in declaration order).
double quality_metric(const CellQuality& q, int k);

CellQuality cell_quality(const Mesh& mesh, Index c);
// All cells, in parallel (OpenMP).
std::vector<CellQuality> compute_quality(const Mesh& mesh);

// Adds (or replaces) one-component cell fields quality_area, quality_min_angle,
// quality_max_angle, quality_aspect_ratio, quality_skew, quality_condition,
// quality_scaled_jacobian and quality_shape.
void add_quality_fields(MeshData& data);

// Statistics of one metric over the cells where it is defined (NaN values skipped).
struct MetricStats {
  Index count = 0;  // cells where the metric is defined
  double min = 0.0, mean = 0.0, max = 0.0;  // NaN when count == 0
};

// Corner count of the cell after dropping straight (hanging) nodes, as used by cell_quality.
int corner_count(const Mesh& mesh, Index c);

struct RegionQuality {
  Index cells = 0;
  Index points = 0;  // distinct nodes used by these cells
  Index triangles = 0, quads = 0, polygons = 0;  // by node count (a pentagon voxel is a polygon)
  Index negative_cells = 0;                      // area <= 0
  std::array<MetricStats, kNumQualityMetrics> metrics{};  // in quality_metric_names() order
  const MetricStats& operator[](int k) const { return metrics[static_cast<std::size_t>(k)]; }
};

struct QualitySummary {
  std::array<RegionQuality, kNumRegions> region{};  // indexed by static_cast<int>(Region)
  RegionQuality all;
  Index points = 0;
};

QualitySummary summarize_quality(const Mesh& mesh, const std::vector<CellQuality>& quality);
inline QualitySummary summarize_quality(const Mesh& mesh) {
  return summarize_quality(mesh, compute_quality(mesh));
}

}  // namespace hymesh
