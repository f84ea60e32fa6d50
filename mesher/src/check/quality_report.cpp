#include "hymesh/quality_report.hpp"

#include <cmath>
#include <fmt/format.h>
#include <vector>

namespace hymesh {

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// Metric indices in quality_metric_names() order.
enum Metric { kArea, kMinAngle, kMaxAngle, kAspect, kSkew, kCondition, kJacobian, kShape };

nlohmann::json region_json(const RegionQuality& rq) {
  nlohmann::json j;
  j["cells"] = rq.cells;
  j["points"] = rq.points;
  j["triangles"] = rq.triangles;
  j["quads"] = rq.quads;
  j["polygons"] = rq.polygons;
  j["negative_cells"] = rq.negative_cells;
  j["min_area"] = number(rq[kArea].min);
  j["mean_area"] = number(rq[kArea].mean);
  j["max_area"] = number(rq[kArea].max);
  j["min_angle_deg"] = number(rq[kMinAngle].min);
  j["mean_min_angle_deg"] = number(rq[kMinAngle].mean);
  j["max_angle_deg"] = number(rq[kMaxAngle].max);
  j["mean_max_angle_deg"] = number(rq[kMaxAngle].mean);
  j["max_aspect_ratio"] = number(rq[kAspect].max);
  j["mean_aspect_ratio"] = number(rq[kAspect].mean);
  j["min_scaled_jacobian"] = number(rq[kJacobian].min);
  j["mean_scaled_jacobian"] = number(rq[kJacobian].mean);
  j["max_condition"] = number(rq[kCondition].max);
  j["mean_condition"] = number(rq[kCondition].mean);
  j["max_skew"] = number(rq[kSkew].max);
  j["mean_skew"] = number(rq[kSkew].mean);
  j["min_shape"] = number(rq[kShape].min);
  j["mean_shape"] = number(rq[kShape].mean);
  nlohmann::json metrics = nlohmann::json::object();
  const auto& names = quality_metric_names();
  for (int k = 0; k < kNumQualityMetrics; ++k) {
    const MetricStats& m = rq[k];
    metrics[names[static_cast<std::size_t>(k)]] = {
        {"count", m.count}, {"min", number(m.min)}, {"mean", number(m.mean)}, {"max", number(m.max)}};
  }
  j["metrics"] = std::move(metrics);
  return j;
}

std::vector<Index> marker_edge_counts(const Mesh& mesh) {
  std::vector<Index> counts(mesh.markers.size(), 0);
  for (const auto& e : mesh.boundary)
    if (e.marker >= 0 && e.marker < static_cast<int>(counts.size())) ++counts[e.marker];
  return counts;
}

std::string cell(double v) {
  if (std::isnan(v)) return fmt::format("{:>15}", "-");
  return fmt::format("{:>15.7g}", v);
}

void region_block(std::string& out, const std::string& title, const RegionQuality& rq) {
  out += fmt::format("\n{}: {} cells ({} triangles, {} quads, {} polygons), {} points, {} negative\n",
                     title, rq.cells, rq.triangles, rq.quads, rq.polygons, rq.points,
                     rq.negative_cells);
  out += fmt::format("  {:<20}{:>15}{:>15}{:>15}\n", "metric", "min", "mean", "max");
  static const char* labels[kNumQualityMetrics] = {"area",      "min angle (deg)", "max angle (deg)",
                                                   "aspect ratio", "skew",         "condition",
                                                   "scaled Jacobian", "shape"};
  for (int k = 0; k < kNumQualityMetrics; ++k) {
    const MetricStats& m = rq[k];
    if (m.count == 0) {
      out += fmt::format("  {:<20}{:>15}{:>15}{:>15}   (not defined for these cells)\n", labels[k],
                         "-", "-", "-");
      continue;
    }
    out += fmt::format("  {:<20}{}{}{}", labels[k], cell(m.min), cell(m.mean), cell(m.max));
    if (m.count != rq.cells) out += fmt::format("   ({} cells)", m.count);
    out += "\n";
  }
}

}  // namespace

nlohmann::json quality_json(const Mesh& mesh, const QualitySummary& summary,
                            const ValidityReport& validity) {
  nlohmann::json j;
  j["points"] = mesh.num_points();
  j["cells"] = {{"total", summary.all.cells},
                {"triangle", summary.all.triangles},
                {"quad", summary.all.quads},
                {"polygon", summary.all.polygons}};
  nlohmann::json markers = nlohmann::json::object();
  const auto counts = marker_edge_counts(mesh);
  for (std::size_t m = 0; m < counts.size(); ++m) markers[mesh.markers[m]] = counts[m];
  j["markers"] = std::move(markers);
  nlohmann::json regions = nlohmann::json::object();
  for (int r = 0; r < kNumRegions; ++r) {
    const RegionQuality& rq = summary.region[static_cast<std::size_t>(r)];
    if (rq.cells > 0) regions[std::string(region_name(static_cast<Region>(r)))] = region_json(rq);
  }
  j["regions"] = std::move(regions);
  j["all"] = region_json(summary.all);
  j["valid"] = {{"ok", validity.ok()},
                {"negative_cells", validity.negative_cells},
                {"clockwise_cells", validity.clockwise_cells},
                {"degenerate_cells", validity.degenerate_cells},
                {"duplicate_points", validity.duplicate_points},
                {"near_duplicate_points", validity.near_duplicate_points},
                {"nonmanifold_edges", validity.nonmanifold_edges},
                {"open_boundary_edges", validity.open_boundary_edges},
                {"structure_errors", validity.structure_errors},
                {"watertight", validity.watertight},
                {"area_relative_error", number(validity.area_relative_error)},
                {"cell_area", number(validity.cell_area)},
                {"boundary_area", number(validity.boundary_area)},
                {"problems", validity.problems},
                {"problems_total", validity.problems_total}};
  return j;
}

nlohmann::json quality_json(const Mesh& mesh) {
  return quality_json(mesh, summarize_quality(mesh), check_mesh(mesh));
}

std::string quality_table(const Mesh& mesh, const QualitySummary& summary,
                          const ValidityReport& validity) {
  std::string out = fmt::format("{} points, {} cells ({} triangles, {} quads, {} polygons)\n",
                                mesh.num_points(), summary.all.cells, summary.all.triangles,
                                summary.all.quads, summary.all.polygons);
  const auto counts = marker_edge_counts(mesh);
  out += fmt::format("{} boundary edges:", mesh.boundary.size());
  for (std::size_t m = 0; m < counts.size(); ++m)
    out += fmt::format(" {} {}{}", mesh.markers[m], counts[m], m + 1 < counts.size() ? "," : "");
  out += "\n";
  for (int r = 0; r < kNumRegions; ++r) {
    const RegionQuality& rq = summary.region[static_cast<std::size_t>(r)];
    if (rq.cells > 0)
      region_block(out, fmt::format("region {}", region_name(static_cast<Region>(r))), rq);
  }
  region_block(out, "all cells", summary.all);
  out += fmt::format("\nvalidity: {}\n  {}\n", validity.ok() ? "valid" : "INVALID", validity.summary());
  return out;
}

std::string quality_table(const Mesh& mesh) {
  return quality_table(mesh, summarize_quality(mesh), check_mesh(mesh));
}

QualityCheck check_quality(const Mesh& mesh, double area_tolerance, bool crossings) {
  QualityCheck q;
  q.summary = summarize_quality(mesh);
  q.validity = check_mesh(mesh);
  q.valid = q.validity.ok(area_tolerance);
  q.json = quality_json(mesh, q.summary, q.validity);
  q.json["valid"]["area_tolerance"] = area_tolerance;
  if (crossings) {
    q.crossings = find_crossing_edges(mesh);
    q.json["valid"]["crossing_edges"] = q.crossings.count;
    if (q.crossings.count > 0) q.valid = false;
  }
  q.json["valid"]["ok"] = q.valid;
  return q;
}

}  // namespace hymesh
