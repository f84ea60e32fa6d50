#pragma once
// The [flow] table of a case file: flow conditions, discretisation, solver settings, boundary
// conditions per marker name and, optionally, a mesh built in code ([flow.mesh]). The keys are
// documented in cases/README.md ("Flow"). Unknown keys are errors naming file and line.
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "hymesh/case_override.hpp"
#include "hymesh/forces.hpp"
#include "hymesh/steady_solver.hpp"

namespace hymesh {

struct FlowBoundary {
  std::string marker;
  BoundaryCondition bc;  // state / total conditions filled from the flow when not given
  std::string where;     // file:line, for messages
};

// A mesh generated in code when no mesh file is given.
struct FlowMeshSpec {
  std::string generator;        // "ogrid" or "ramp"
  // ogrid
  std::string airfoil = "naca0012_sharp";  // "naca0012_sharp" (TMR) or "naca0012_blunt"
  int points_per_side = 128;
  int radial_cells = 128;
  double farfield_radius = 100.0;
  double wall_aspect = 1.0;
  // ramp
  int nx = 192, ny = 160;
  double ramp_angle_deg = 30.0, ramp_start = 0.5, length = 1.5, height = 1.6;
  bool triangles = false;
  std::string where;
};

struct FlowConfig {
  std::filesystem::path file;
  double mach = 0.5;
  double alpha_deg = 0.0;
  Discretization disc;
  SolverOptions solver;
  ForceReference reference;
  bool vortex_correction = false;
  std::vector<FlowBoundary> boundaries;
  std::optional<FlowMeshSpec> mesh;
};

// `path`: a case folder (its case.toml) or a .toml file. Throws InputError naming file:line for
// a missing [flow] table, unknown keys, wrong types or values out of range; `overrides` as in
// parse_flow_config.
FlowConfig read_flow_config(const std::filesystem::path& path, std::span<const CaseOverride> overrides = {});
// `overrides` replace the text's values before any check (case_override.hpp).
FlowConfig parse_flow_config(const std::string& text, const std::filesystem::path& file,
                             std::span<const CaseOverride> overrides = {});

// The problem on `geometry`: every marker of the mesh needs a [flow.boundary.NAME] entry
// (InputError naming the marker otherwise; entries naming markers the mesh lacks are errors too).
EulerProblem make_problem(const FlowConfig& config, const FvGeometry& geometry);

// The mesh of a [flow.mesh] table.
Mesh generate_flow_mesh(const FlowMeshSpec& spec);

}  // namespace hymesh
