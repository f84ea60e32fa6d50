#pragma once
// The output folder of one steady solve, as `hymesh solve` writes it (and each angle of `hymesh
// polar`):
//   solution.h5 + solution.xdmf, solution.vtu   fields rho, u, v, p, mach, conserved (4 comps)
//   solution.cgns                               the same as CGNS (SIDS names, BCs by marker kind)
//   wall_cp.csv, wall_cp.png                    Cp at every slip-wall face midpoint, per marker
//   residual.csv, residual.png                  residual, CL, CD, CM, CFL per iteration
//   report.json                                 cl, cd, cm, iterations, residual_drop_orders,
//                                               converged, cells, time_s, ...
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "hymesh/flow_config.hpp"
#include "hymesh/fv_geometry.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/steady_solver.hpp"

namespace hymesh {

struct SolveFolderInfo {
  std::string program = "hymesh solve";  // the files' "solver" metadata
  std::string mesh_source;               // where the mesh came from, for report.json
  std::string restart;                   // the initial state's source; empty: the free stream
  bool plots = true;                     // wall_cp.png and residual.png
  nlohmann::json extra = nlohmann::json::object();  // merged into report.json
};

// The solution as the files' MeshData: its fields, the flow and forces as metadata, and each
// boundary's kind (the CGNS writer names its BCType from it; the .h5 keeps it for a convert).
MeshData solution_file_data(const Mesh& mesh, std::span<const Conserved> state, const FlowConfig& flow,
                            const std::string& program, int iterations, const Forces& forces);

// wall_cp.csv: marker, face, x, y, cp of every slip-wall face midpoint.
void write_wall_cp_csv(const std::filesystem::path& path, const FvGeometry& g, std::span<const WallPoint> wall_cp);

// report.json of a solve on `g`.
nlohmann::json solve_report_json(const FlowConfig& flow, const FvGeometry& g, const SolveResult& r,
                                 const SolveFolderInfo& info);

// Writes the folder (made if missing). The CGNS file is written first: it is the one writer that
// can refuse a mesh (a marker name longer than CGNS's 32 characters), which then leaves no output.
void write_solve_folder(const std::filesystem::path& out, const FlowConfig& flow, const Mesh& mesh,
                        const FvGeometry& g, std::span<const Conserved> state, const SolveResult& r,
                        const SolveFolderInfo& info);

}  // namespace hymesh
