#pragma once
// Riemannian metric tensors (thesis chapter 3, equations 3.1-3.4) and the sources of metric that
// drive the split-tree.
//
// A 2D metric is a symmetric positive-definite matrix M = [[a, b], [b, c]], stored as three
// numbers. An edge v has metric length d = sqrt(v^T M v) (equation 3.4); the mesh conforms to M
// where d <= 1. M = R diag(h1^-2, h2^-2) R^T (equations 3.1-3.3; R is a rotation, so R^-1 = R^T)
// asks for spacing h1 along e1 and h2 along e2.
//
// The tree only ever sees MetricSource: a tensor and the extent box where it applies. Sources come
// from geometry segments, spacing boxes, an existing mesh (each cell's implied metric), or later a
// solution's Hessian; all plug in the same way.
#include <span>
#include <vector>

#include "hymesh/box.hpp"
#include "hymesh/geometry.hpp"
#include "hymesh/mesh.hpp"

namespace hymesh {

struct Metric {
  double a = 1.0, b = 0.0, c = 1.0;  // [[a, b], [b, c]]
};

// Equation 3.4.
inline double metric_length(const Metric& m, Vec2 v) {
  return std::sqrt(m.a * v.x * v.x + 2.0 * m.b * v.x * v.y + m.c * v.y * v.y);
}

// Eigen-decomposition M = l1 e1 e1^T + l2 e2 e2^T with l1 >= l2 > 0 for an SPD metric; e1, e2
// orthonormal. The spacings are h = 1 / sqrt(l): h1 <= h2.
struct MetricEigen {
  double l1 = 1.0, l2 = 1.0;
  Vec2 e1{1.0, 0.0}, e2{0.0, 1.0};
};
MetricEigen eigen(const Metric& m);
Metric from_eigen(const MetricEigen& e);

// Equations 3.1-3.3: spacing h1 along the unit direction e1 and h2 across it.
Metric metric_from_spacing(double h1, double h2, Vec2 e1);
inline Metric isotropic_metric(double h) { return {1.0 / (h * h), 0.0, 1.0 / (h * h)}; }

bool is_spd(const Metric& m);
double determinant(const Metric& m);

// Intersection by simultaneous reduction: the largest metric contained in both unit balls'
// intersection, i.e. the metric that asks for the smaller of the two spacings in every direction
// of the common eigenbasis of M1^-1 M2. For nested metrics it returns the finer one.
Metric intersect(const Metric& m1, const Metric& m2);

// Matrix logarithm and exponential of SPD metrics, for log-Euclidean interpolation
// M = exp(sum_k w_k log M_k) (weights summing to 1): averages that stay SPD and interpolate
// spacing geometrically.
Metric log_metric(const Metric& m);
Metric exp_metric(const Metric& log_m);
Metric interpolate_log_euclidean(std::span<const Metric> metrics, std::span<const double> weights);

// The spacing an x-aligned and a y-aligned edge may have: the lengths at which (h, 0) and (0, h)
// have metric length 1.
inline double x_spacing(const Metric& m) { return 1.0 / std::sqrt(m.a); }
inline double y_spacing(const Metric& m) { return 1.0 / std::sqrt(m.c); }

struct MetricSource {
  Metric m;
  Box extent;
};

// How the extent box of a segment's tensor is made (thesis Figure 3.4).
enum class ExtentKind {
  exact,   // exactly the segment's bounding box (Figure 3.4(a))
  circle,  // the box around the circle centred at the segment's midpoint, radius half its length
           // (Figure 3.4(b)); keeps axis-aligned segments from having no area of effect
};

struct ExtentOptions {
  ExtentKind kind = ExtentKind::circle;
  double grow_percent = 0.0;  // each side grows by this percentage of the box's size
  double grow_by = 0.0;       // then each side moves out by this distance
};
Box make_extent(Vec2 a, Vec2 b, const ExtentOptions& options);

struct SegmentMetricOptions {
  ExtentOptions extent;
  // Spacing across the segment as a multiple of its length (1: isotropic, h1 = h2 = length).
  double normal_ratio = 1.0;
};

// One source per segment of every loop: spacing = the segment's length along it (the geometry's
// own spacing sets the mesh's, as in Figure 3.2), normal_ratio times that across it.
std::vector<MetricSource> sources_from_geometry(const Geometry& geometry,
                                                const SegmentMetricOptions& options = {});

// A spacing box: spacing h_along in the direction `angle_deg` (counter-clockwise from x) and
// h_across perpendicular to it, everywhere in `region` (thesis Figure 3.5).
struct SpacingBox {
  Box region;
  double h_along = 0.0;
  double h_across = 0.0;
  double angle_deg = 0.0;
};
MetricSource source_from_spacing_box(const SpacingBox& box);

// The implied metric of a cell: the one in which the cell is the affine image of the unit square
// (quads and polygons) or of the unit equilateral triangle (triangles), from the cell's second
// moments of area: M = C^-1 / 12 for quadrilaterals and polygons, C^-1 / 24 for triangles, where
// C is the covariance of the cell's area. For those shapes every edge has metric length 1.
Metric implied_metric(const Mesh& mesh, Index cell);
// One source per cell of an existing mesh: its implied metric over its bounding box
// (thesis Figures 3.6-3.9), so a new background mimics the old mesh's gradation.
std::vector<MetricSource> sources_from_mesh(const Mesh& mesh, const ExtentOptions& extent = {
                                                                  ExtentKind::exact, 0.0, 0.0});

}  // namespace hymesh
