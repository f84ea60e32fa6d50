#include "hymesh/solve_folder.hpp"

#include <fmt/format.h>
#include <omp.h>

#include "hymesh/atomic_file.hpp"
#include "hymesh/io.hpp"
#include "hymesh/solution_output.hpp"
#include "hymesh/xy_plot.hpp"

namespace hymesh {

namespace fs = std::filesystem;

namespace {

// In-process charts (xy_plot.hpp): a Python start-up per picture cost more than a whole solve's
// output on SU2's mesh.
void write_plots(const fs::path& out, const FvGeometry& g, const SolveResult& r) {
  XyPanel cp{"wall pressure coefficient", "x", "Cp (negative up)", false, true, {}};
  for (std::size_t m = 0; m < g.markers.size(); ++m) {
    XySeries s{g.markers[m], {}, {}, true};
    for (const WallPoint& w : r.wall_cp)
      if (w.marker == static_cast<int>(m)) {
        s.x.push_back(w.x.x);
        s.y.push_back(w.cp);
      }
    if (!s.x.empty()) cp.series.push_back(std::move(s));
  }
  write_xy_png(out / "wall_cp.png", {cp}, 840, 540);
  XyPanel res{"convergence", "iteration", "RMS density residual", true, false, {}};
  XyPanel forces{"forces", "iteration", "", false, false, {}};
  XySeries rs{"", {}, {}, false}, cl{"CL", {}, {}, false}, cd{"CD", {}, {}, false};
  for (const IterationRecord& h : r.history) {
    rs.x.push_back(h.iteration);
    rs.y.push_back(h.residual);
    cl.x.push_back(h.iteration);
    cl.y.push_back(h.cl);
    cd.x.push_back(h.iteration);
    cd.y.push_back(h.cd);
  }
  res.series.push_back(std::move(rs));
  forces.series.push_back(std::move(cl));
  forces.series.push_back(std::move(cd));
  write_xy_png(out / "residual.png", {res, forces}, 600, 480);
}

}  // namespace

MeshData solution_file_data(const Mesh& mesh, std::span<const Conserved> state, const FlowConfig& flow,
                            const std::string& program, int iterations, const Forces& forces) {
  MeshData d = solution_mesh_data(mesh, state);
  d.metadata = {{"solver", program},
                {"mach", fmt::format("{}", flow.mach)},
                {"alpha_deg", fmt::format("{}", flow.alpha_deg)},
                {"iterations", fmt::format("{}", iterations)},
                {"cl", fmt::format("{:.10g}", forces.cl)},
                {"cd", fmt::format("{:.10g}", forces.cd)}};
  for (const FlowBoundary& b : flow.boundaries)
    d.metadata.emplace_back(std::string(kMetaBoundaryKindPrefix) + b.marker, std::string(bc_kind_name(b.bc.kind)));
  return d;
}

void write_wall_cp_csv(const fs::path& path, const FvGeometry& g, std::span<const WallPoint> wall_cp) {
  write_file_atomically(path, [&](std::ostream& os) {
    os << "marker,face,x,y,cp\n";
    for (const WallPoint& w : wall_cp)
      os << fmt::format("{},{},{:.10g},{:.10g},{:.10g}\n", g.markers[w.marker], w.face, w.x.x, w.x.y, w.cp);
  });
}

nlohmann::json solve_report_json(const FlowConfig& flow, const FvGeometry& g, const SolveResult& r,
                                 const SolveFolderInfo& info) {
  nlohmann::json j;
  j["case"] = flow.file.string();
  j["mesh"] = info.mesh_source;
  j["mach"] = flow.mach;
  j["alpha_deg"] = flow.alpha_deg;
  j["flux"] = std::string(flux_scheme_name(flow.disc.flux.scheme));
  j["order"] = flow.disc.order;
  j["scheme"] = flow.solver.scheme == TimeScheme::newton_krylov ? "newton_krylov" : "explicit";
  j["cl"] = r.forces.cl;
  j["cd"] = r.forces.cd;
  j["cm"] = r.forces.cm;
  j["iterations"] = r.iterations;
  j["first_order_iterations"] = r.first_order_iterations;  // of "iterations": the first-order start's
  j["residual_initial"] = r.initial_residual;
  j["residual_final"] = r.final_residual;
  j["residual_drop_orders"] = r.drop_orders;
  j["converged"] = r.converged;
  j["diverged"] = r.diverged;
  j["message"] = r.message;
  j["linear_iterations"] = r.linear_iterations();
  j["rejected_steps"] = r.rejected_steps();
  j["cells"] = g.num_cells();
  j["faces"] = g.num_faces();
  j["threads"] = omp_get_max_threads();
  j["time_s"] = r.time_s;
  j["restart"] = info.restart;
  j["ranks"] = {{"ranks", r.ranks.ranks},
                {"edge_cut", r.ranks.edge_cut},
                {"imbalance", r.ranks.imbalance},
                {"halo_cells_max", r.ranks.halo_cells_max},
                {"communication_s", r.ranks.communication_s}};
  j.update(info.extra);
  return j;
}

void write_solve_folder(const fs::path& out, const FlowConfig& flow, const Mesh& mesh, const FvGeometry& g,
                        std::span<const Conserved> state, const SolveResult& r, const SolveFolderInfo& info) {
  fs::create_directories(out);
  const MeshData solution = solution_file_data(mesh, state, flow, info.program, r.iterations, r.forces);
  write_mesh_file(out / "solution.cgns", solution);
  write_mesh_file(out / "solution.h5", solution);
  write_mesh_file(out / "solution.vtu", solution);
  write_wall_cp_csv(out / "wall_cp.csv", g, r.wall_cp);
  write_file_atomically(out / "residual.csv", [&](std::ostream& os) { write_iteration_history(os, r.history); });
  const nlohmann::json j = solve_report_json(flow, g, r, info);
  write_file_atomically(out / "report.json", [&](std::ostream& os) { os << j.dump(2) << "\n"; });
  if (info.plots) write_plots(out, g, r);
}

}  // namespace hymesh
