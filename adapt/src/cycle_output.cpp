#include "hymesh/cycle_output.hpp"

#include <array>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <string>
#include <utility>

#include "hymesh/adapt_report.hpp"
#include "hymesh/atomic_file.hpp"
#include "hymesh/io.hpp"
#include "hymesh/metric_field.hpp"
#include "hymesh/quality_report.hpp"
#include "hymesh/solve_folder.hpp"
#include "hymesh/uniform_refinement.hpp"

namespace hymesh {

namespace fs = std::filesystem;

namespace {

void write_cycle_mesh(const fs::path& path, const Mesh& mesh, int cycle,
                      std::vector<std::pair<std::string, std::string>> extra = {}) {
  MeshData data;
  data.mesh = mesh;
  data.metadata = {{"program", "hymesh adapt"}, {"cycle", std::to_string(cycle)}};
  data.metadata.insert(data.metadata.end(), extra.begin(), extra.end());
  write_mesh_file(path, data);
}

void write_residual_csv(const fs::path& path, std::span<const IterationRecord> history) {
  write_file_atomically(path, [&](std::ostream& os) { write_iteration_history(os, history); });
}

void write_metric_file(const fs::path& path, const CycleData& d) {
  MeshData md;
  md.mesh = d.mesh;
  md.fields = metric_fields(d.metric, d.solution.outcome.adjoint);
  md.metadata = {{"program", "hymesh adapt"},
                 {"cycle", std::to_string(d.record.cycle)},
                 {"complexity", fmt::format("{}", d.record.metric_stats.complexity)}};
  write_mesh_file(path, md);
}

void write_solution_files(const fs::path& dir, const CycleData& d) {
  const Forces forces{d.record.cl, d.record.cd, d.record.cm};
  MeshData data = solution_file_data(d.mesh, d.state, d.flow, "hymesh adapt", d.record.iterations, forces);
  data.metadata.emplace_back("cycle", std::to_string(d.record.cycle));
  // CGNS first, as `hymesh solve` writes it: the writer that can refuse a mesh.
  write_mesh_file(dir / "solution.cgns", data);
  write_mesh_file(dir / "solution.h5", data);
  write_mesh_file(dir / "solution.vtu", data);
}

// The loops the mesher took from memory: those a refinement split.
void write_cycle_geometry(const fs::path& dir, const Case& c) {
  for (const CaseBody& b : c.bodies)
    if (b.loop) {
      fs::create_directories(dir);
      write_loop_file(dir / fmt::format("body_{}.dat", b.name), *b.loop,
                      fmt::format("body '{}' as meshed by this cycle (hymesh adapt)", b.name));
    }
  if (c.outer.kind == OuterBoundary::Kind::file && c.outer.loop) {
    fs::create_directories(dir);
    write_loop_file(dir / "outer.dat", *c.outer.loop, "the outer boundary as meshed by this cycle (hymesh adapt)");
  }
}

nlohmann::json cells_by_region(const Mesh& mesh) {
  std::array<Index, kNumRegions> by_region{};
  for (Region reg : mesh.cell_region) ++by_region[static_cast<std::size_t>(reg)];
  nlohmann::json regions;
  for (int k = 0; k < kNumRegions; ++k)
    regions[std::string(region_name(static_cast<Region>(k)))] = by_region[k];
  return regions;
}

}  // namespace

std::vector<CellField> metric_fields(std::span<const Metric> metric, std::span<const Conserved> adjoint) {
  CellField m11{"metric_m11", 1, {}}, m12{"metric_m12", 1, {}}, m22{"metric_m22", 1, {}};
  CellField h1{"metric_h1", 1, {}}, h2{"metric_h2", 1, {}}, angle{"metric_angle_deg", 1, {}};
  for (const Metric& m : metric) {
    m11.values.push_back(m.a);
    m12.values.push_back(m.b);
    m22.values.push_back(m.c);
    const MetricEigen e = eigen(m);
    h1.values.push_back(1.0 / std::sqrt(e.l1));
    h2.values.push_back(1.0 / std::sqrt(e.l2));
    angle.values.push_back(std::atan2(e.e1.y, e.e1.x) * 180.0 / std::numbers::pi);
  }
  std::vector<CellField> fields;
  for (CellField* f : {&m11, &m12, &m22, &h1, &h2, &angle}) fields.push_back(std::move(*f));
  if (adjoint.size() == metric.size()) {
    // The drag adjoint that weighted this metric, one field per conservation equation.
    const char* names[4] = {"adjoint_rho", "adjoint_rhou", "adjoint_rhov", "adjoint_rhoE"};
    for (int k = 0; k < 4; ++k) {
      CellField f{names[k], 1, {}};
      for (const Conserved& psi : adjoint) f.values.push_back(psi[k]);
      fields.push_back(std::move(f));
    }
  }
  return fields;
}

nlohmann::json write_cycle_files(const fs::path& out, const CycleData& d, const nlohmann::json& extra) {
  const CycleRecord& r = d.record;
  const CycleSolution& s = d.solution;
  const fs::path dir = out / fmt::format("cycle-{}", r.cycle);
  fs::create_directories(dir);
  write_cycle_mesh(dir / "mesh.h5", d.mesh, r.cycle);
  write_solution_files(dir, d);
  if (!d.metric.empty()) write_metric_file(dir / "metric.h5", d);
  write_wall_cp_csv(dir / "wall_cp.csv", s.geometry, s.solve.wall_cp);
  write_residual_csv(dir / "residual.csv", s.solve.history);
  write_cycle_geometry(dir / "geometry", d.geometry);
  nlohmann::json listed = {{"transfer_residual_orders", s.transfer_orders},
                           {"linear_iterations", s.solve.linear_iterations()},
                           {"cells_by_region", cells_by_region(d.mesh)}};
  listed.update(extra);
  nlohmann::json j = cycle_json(r);
  j["transfer_residual_orders"] = s.transfer_orders;
  j["solver_message"] = s.solve.message;
  j["linear_iterations"] = s.solve.linear_iterations();
  j["first_order_iterations"] = s.solve.first_order_iterations;
  j["rejected_steps"] = s.solve.rejected_steps();
  j["cells_by_region"] = listed["cells_by_region"];
  j["quality"] = quality_json(d.mesh);
  j.update(extra);
  write_file_atomically(dir / "report.json", [&](std::ostream& os) { os << j.dump(2) << "\n"; });
  return listed;
}

fs::path write_failed_cycle(const fs::path& out, int cycle, const Mesh& mesh, const SolveResult& solve) {
  // The mesh exists nowhere else (an adapted cycle's geometry is held in memory), and the
  // iterations show how the divergence came; never in DIR/cycle-K/, which is a finished cycle.
  const fs::path dir = out / fmt::format("cycle-{}-failed", cycle);
  fs::create_directories(dir);
  write_cycle_mesh(dir / "mesh.h5", mesh, cycle, {{"failed", solve.message}});
  write_residual_csv(dir / "residual.csv", solve.history);
  return dir;
}

}  // namespace hymesh
