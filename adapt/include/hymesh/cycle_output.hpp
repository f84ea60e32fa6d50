#pragma once
// The files of an adaptation cycle, in DIR/cycle-K/:
//   mesh.h5 (+ .xdmf)      the cycle's hybrid mesh (as `hymesh mesh` writes it)
//   solution.h5 (+ .xdmf), solution.vtu, solution.cgns   the solution as `hymesh solve` writes it
//                          (fields rho, u, v, p, mach, conserved; the CGNS file with the boundary
//                          conditions by marker kind), a restart for `hymesh solve --restart`
//   metric.h5 (+ .xdmf)    the metric field the solution asks for: tensor components metric_m11,
//                          metric_m12, metric_m22 and spacings metric_h1 <= metric_h2 with the
//                          direction of h1, metric_angle_deg (and the drag adjoint that weighted it)
//   wall_cp.csv, residual.csv   Cp at the slip-wall faces; residual and forces per iteration
//   geometry/body_<name>.dat, geometry/outer.dat   the loops refined for this cycle (held in memory
//                          for the mesher), for a look or a rerun
//   report.json            the cycle's record
// A cycle whose solve diverges leaves DIR/cycle-K-failed/ (mesh.h5 and residual.csv up to the
// divergence) instead.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "hymesh/adapt_loop.hpp"
#include "hymesh/case_file.hpp"
#include "hymesh/cycle_solve.hpp"
#include "hymesh/flow_config.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/metric.hpp"

namespace hymesh {

// What a cycle's files are made from.
struct CycleData {
  const CycleRecord& record;
  const Mesh& mesh;
  std::span<const Conserved> state;
  std::span<const Metric> metric;  // may be empty
  const CycleSolution& solution;
  const Case& geometry;           // the case the mesh was made from
  const FlowConfig& flow;
};

// Writes DIR/cycle-K/ (K = record.cycle) with everything but the pictures. `extra` goes into
// its report.json; returns the figures of it that the run's report lists per cycle.
nlohmann::json write_cycle_files(const std::filesystem::path& out, const CycleData& d,
                                 const nlohmann::json& extra);

// DIR/cycle-K-failed/ for a diverged solve; returns the folder.
std::filesystem::path write_failed_cycle(const std::filesystem::path& out, int cycle, const Mesh& mesh,
                                         const SolveResult& solve);

// The metric field's cell fields: tensor components, spacings and the direction of h1, and with
// an adjoint of one value per cell its four components.
std::vector<CellField> metric_fields(std::span<const Metric> metric, std::span<const Conserved> adjoint);

}  // namespace hymesh
