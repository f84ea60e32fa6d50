// hymesh mms: order-of-accuracy study with a manufactured solution of the Euler equations.
//
//   hymesh mms -o out --solution supersonic --family quads --family triangles --meshes 5 --order 2
//
// For each family, solves on `meshes` levels (each halving h), and writes
//   out/report.json   per mesh: cells, unknowns, h, L1/L2/Linf errors of every conserved variable,
//                     observed orders against the previous mesh (with h = sqrt(area / cells), and
//                     per level: log2 of the error ratio), iterations, residuals, CPU time
//   out/table.md      the same as Markdown tables (also printed)
//   out/<family>.png  log-log error plots (scripts/plot_mms.py, /usr/bin/python3 + matplotlib)
#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "hymesh/output_folder.hpp"
#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/mesh_families.hpp"
#include "hymesh/mms.hpp"
#include "hymesh/mms_study.hpp"
#include "hymesh/plot.hpp"

namespace hymesh::app {

namespace {

namespace fs = std::filesystem;

constexpr const char* kVariables[4] = {"rho", "rhou", "rhov", "rhoE"};
constexpr const char* kNorms[3] = {"L1", "L2", "Linf"};

// A solve that diverged: the report is written, the program exits non-zero.
struct SolveFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MmsArgs {
  std::string solution = "supersonic";
  std::vector<std::string> families;
  int meshes = 5;
  int base = 8;
  int order = 2;
  std::string flux = "roe";
  bool limiter = false;
  std::string stencil = "node";
  double perturbation = 0.25;
  unsigned long long seed = 20040101;
  double drop_orders = 10.0;
  int max_iterations = 300;
  bool plot = true;
  bool pictures = false;
  bool fields = false;
  std::string plot_script;
  std::string out;
};

// scripts/plot_mms.py: --plot-script, else $HYMESH_SCRIPTS, else beside the source tree the
// program was built in (build-*/app/hymesh -> ../../scripts), else ./scripts.
fs::path find_plot_script(const MmsArgs& a) {
  if (!a.plot_script.empty()) return a.plot_script;
  if (const char* env = std::getenv("HYMESH_SCRIPTS")) return fs::path(env) / "plot_mms.py";
  std::error_code ec;
  const fs::path exe = fs::canonical("/proc/self/exe", ec);
  if (!ec) {
    for (fs::path dir = exe.parent_path(); !dir.empty() && dir != dir.root_path();
         dir = dir.parent_path()) {
      if (fs::exists(dir / "scripts" / "plot_mms.py")) return dir / "scripts" / "plot_mms.py";
    }
  }
  return fs::path("scripts") / "plot_mms.py";
}

nlohmann::json norms_json(const ErrorNorms& e) {
  nlohmann::json j;
  for (std::size_t k = 0; k < 4; ++k) {
    j[kVariables[k]] = {{"L1", e.l1[k]}, {"L2", e.l2[k]}, {"Linf", e.linf[k]}};
  }
  return j;
}

double norm_of(const ErrorNorms& e, int which, std::size_t k) {
  return which == 0 ? e.l1[k] : which == 1 ? e.l2[k] : e.linf[k];
}

std::string family_table(const std::string& name, const std::vector<MmsMeshResult>& runs) {
  std::string t = fmt::format("### {}\n\n", name);
  t += "| cells | h | L2 rho | order | Linf rho | order | L2 rhoE | order | L1 rho | order | "
       "iterations | drop | CPU s |\n";
  t += "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    const auto order = [&](int which, std::size_t k) {
      if (i == 0) return std::string("-");
      return fmt::format("{:.2f}", observed_order(norm_of(runs[i - 1].error, which, k),
                                                  norm_of(r.error, which, k), runs[i - 1].h, r.h));
    };
    const double drop = std::log10(r.residual_reference / r.residual_final);
    t += fmt::format(
        "| {} | {:.4g} | {:.3e} | {} | {:.3e} | {} | {:.3e} | {} | {:.3e} | {} | {}{} | "
        "{:.1f} | {:.2f} |\n",
        r.cells, r.h, r.error.l2[0], order(1, 0), r.error.linf[0], order(2, 0), r.error.l2[3],
        order(1, 3), r.error.l1[0], order(0, 0), r.iterations,
        r.converged ? "" : " (not converged)", drop, r.cpu_seconds);
  }
  return t + "\n";
}

// The families asked for ("all": every one; none: quads).
std::vector<MeshFamily> families_of(const MmsArgs& a) {
  std::vector<MeshFamily> families;
  for (const std::string& name :
       a.families.empty() ? std::vector<std::string>{"quads"} : a.families) {
    if (name == "all") {
      for (MeshFamily f : all_mesh_families()) families.push_back(f);
      continue;
    }
    const auto f = mesh_family_from_name(name);
    if (!f) {
      std::string known;
      for (MeshFamily g : all_mesh_families()) known += fmt::format(" {}", mesh_family_name(g));
      throw InputError("--family",
                       fmt::format("unknown mesh family '{}' (known:{}, all)", name, known));
    }
    families.push_back(*f);
  }
  return families;
}

MmsRunOptions run_options_of(const MmsArgs& a) {
  if (a.meshes < 2)
    throw InputError("--meshes", fmt::format("need at least 2 meshes, got {}", a.meshes));
  if (a.order != 1 && a.order != 2)
    throw InputError("--order", fmt::format("must be 1 or 2, got {}", a.order));
  const auto flux = flux_scheme_from_name(a.flux);
  if (!flux)
    throw InputError("--flux", fmt::format("unknown flux '{}' (roe, hllc, rusanov)", a.flux));
  MmsRunOptions run;
  run.disc.flux.scheme = *flux;
  run.disc.order = a.order;
  run.disc.limiter = a.limiter;
  run.disc.stencil = parse_gradient_stencil(a.stencil, "--stencil");
  run.residual_drop_orders = a.drop_orders;
  run.max_iterations = a.max_iterations;
  return run;
}

// --fields and --pictures: the level's cell errors as a .vtu and its density error as a PNG.
void write_level_files(const MmsArgs& a, const fs::path& out, const std::string& name, int level,
                       const Mesh& mesh, const MmsMeshResult& r) {
  if (a.fields) {
    MeshData data;
    data.mesh = mesh;
    CellField err{"error", 4, r.cell_error};
    data.fields.push_back(std::move(err));
    write_mesh_file(out / fmt::format("{}_{}.vtu", name, level), data);
  }
  if (a.pictures) {
    PlotOptions po;
    po.colour = PlotOptions::Colour::scalar;
    po.scalar_name = "density error";
    po.edges = mesh.num_cells() <= 20000;
    po.width = 900;
    po.title = fmt::format("{} level {}: rho - exact cell average", name, level);
    po.scalar.resize(static_cast<std::size_t>(r.cells));
    for (std::size_t c = 0; c < po.scalar.size(); ++c) po.scalar[c] = r.cell_error[4 * c];
    write_mesh_png(out / fmt::format("{}_{}_error.png", name, level), mesh, po);
  }
}

// One mesh of the report; with the mesh before it (`previous`), the observed orders.
nlohmann::json level_json(int level, const MmsMeshResult& r, const MmsMeshResult* previous) {
  nlohmann::json m{{"level", level},
                   {"cells", r.cells},
                   {"points", r.points},
                   {"faces", r.faces},
                   {"unknowns", 4 * static_cast<long long>(r.cells)},
                   {"h", r.h},
                   {"errors", norms_json(r.error)},
                   {"iterations", r.iterations},
                   {"converged", r.converged},
                   {"message", r.message},
                   {"residual_reference", r.residual_reference},
                   {"residual_initial", r.residual_initial},
                   {"residual_final", r.residual_final},
                   {"cpu_seconds", r.cpu_seconds},
                   {"wall_seconds", r.wall_seconds}};
  if (previous) {
    const MmsMeshResult& p = *previous;
    nlohmann::json orders;
    for (std::size_t k = 0; k < 4; ++k) {
      for (int which = 0; which < 3; ++which) {
        orders[kVariables[k]][kNorms[which]] =
            observed_order(norm_of(p.error, which, k), norm_of(r.error, which, k), p.h, r.h);
      }
    }
    m["orders"] = orders;
    // Against the level's spacing, which halves exactly in every family: log2(e_prev / e).
    // Equal to "orders" where h halves too; above it in the hybrid family, whose cell count
    // grows by less than 4 on coarse levels (mesh_families.hpp).
    nlohmann::json per_level;
    for (std::size_t k = 0; k < 4; ++k) {
      for (int which = 0; which < 3; ++which) {
        per_level[kVariables[k]][kNorms[which]] =
            std::log2(norm_of(p.error, which, k) / norm_of(r.error, which, k));
      }
    }
    m["orders_per_level"] = per_level;
  }
  return m;
}

// The log-log plots by scripts/plot_mms.py; a missing script or a failed plot is reported on
// stderr.
void plot_report(const MmsArgs& a, const fs::path& out) {
  const fs::path script = find_plot_script(a);
  if (!fs::exists(script)) {
    fmt::print(stderr, "mms: plot script {} not found (pass --plot-script); no PNG written\n",
               script.string());
    return;
  }
  const std::string cmd = fmt::format("/usr/bin/python3 '{}' '{}' '{}'", script.string(),
                                      (out / "report.json").string(), out.string());
  if (std::system(cmd.c_str()) != 0) {
    fmt::print(stderr, "mms: plotting failed: {}\n", cmd);
  }
}

void run(const MmsArgs& a) {
  check_output_folder(a.out);
  const MmsSet set = mms_set_from_name(a.solution);
  const ManufacturedSolution mms(set);
  const std::vector<MeshFamily> families = families_of(a);
  const MmsRunOptions run = run_options_of(a);
  FamilyOptions fo;
  fo.base = a.base;
  fo.perturbation = a.perturbation;
  fo.seed = a.seed;

  const fs::path out(a.out);
  fs::create_directories(out);
  nlohmann::json report{{"solution", std::string(mms_set_name(set))},
                        {"order", a.order},
                        {"flux", a.flux},
                        {"limiter", a.limiter},
                        {"gradient_stencil", a.stencil},
                        {"residual_drop_orders", a.drop_orders},
                        {"quadrature_degree", run.quadrature_degree},
                        {"domain", {0.0, 1.0, 0.0, 1.0}},
                        {"families", nlohmann::json::array()}};
  std::string tables = fmt::format("## MMS {}, order {}, {} flux, limiter {}\n\n",
                                   mms_set_name(set), a.order, a.flux, a.limiter ? "on" : "off");
  std::vector<std::string> failures;
  for (MeshFamily family : families) {
    const std::string name(mesh_family_name(family));
    std::vector<MmsMeshResult> runs;
    nlohmann::json fam{{"name", name}, {"meshes", nlohmann::json::array()}};
    for (int level = 0; level < a.meshes; ++level) {
      const Mesh mesh = family_mesh(family, level, fo);
      const MmsMeshResult r = run_mms_on_mesh(mesh, mms, run);
      if (r.diverged) {
        fmt::print(stderr, "mms: {} level {} ({} cells): the solve diverged: {}\n", name, level,
                   r.cells, r.message);
        fam["meshes"].push_back(
            {{"level", level}, {"cells", r.cells}, {"diverged", true}, {"message", r.message}});
        failures.push_back(
            fmt::format("{} level {} ({} cells): {}", name, level, r.cells, r.message));
        break;
      }
      runs.push_back(r);
      write_level_files(a, out, name, level, mesh, r);
      fmt::print(stderr, "mms: {} level {}: {} cells, L2(rho) {:.3e}, {} iterations, {:.2f} s\n",
                 name, level, r.cells, r.error.l2[0], r.iterations, r.cpu_seconds);
      fam["meshes"].push_back(level_json(level, r, runs.size() >= 2 ? &runs[runs.size() - 2] : nullptr));
    }
    report["families"].push_back(fam);
    tables += family_table(name, runs);
    if (runs.size() < static_cast<std::size_t>(a.meshes)) {
      tables +=
          fmt::format("(the solve diverged on level {}: {})\n\n", runs.size(), failures.back());
    }
  }

  write_file_atomically(out / "report.json",
                        [&](std::ostream& os) { os << report.dump(2) << "\n"; });
  write_file_atomically(out / "table.md", [&](std::ostream& os) { os << tables; });
  fmt::print("{}", tables);
  fmt::print("wrote {} and {}\n", (out / "report.json").string(), (out / "table.md").string());

  // A missing plot script costs the pictures only: diverged solves are still reported below.
  if (a.plot) plot_report(a, out);
  if (!failures.empty()) {
    std::string all;
    for (const auto& f : failures) all += "\n  " + f;
    throw SolveFailure(
        fmt::format("the solve diverged on {} mesh(es) (report written):{}", failures.size(), all));
  }
}

}  // namespace

void register_mms(CLI::App& app) {
  auto args = std::make_shared<MmsArgs>();
  CLI::App* c = app.add_subcommand("mms",
                                   "order of accuracy with a manufactured Euler solution "
                                   "(Roy et al. 2004) on families of refined meshes");
  c->add_option("-o,--output", args->out, "output folder (report.json, table.md, PNGs)")
      ->required();
  c->add_option("--solution", args->solution, "manufactured solution: supersonic or subsonic")
      ->capture_default_str();
  c->add_option("--family", args->families,
                "mesh family (repeatable): quads, perturbed_quads, triangles, jittered_triangles, "
                "polygons, triangulated_polygons, hybrid (the full mesher around an ellipse with "
                "viscous layers), or all (default quads)");
  c->add_option("--meshes", args->meshes, "number of meshes per family (each halves h)")
      ->capture_default_str();
  c->add_option("--base", args->base, "cells per side of the coarsest mesh")->capture_default_str();
  c->add_option("--order", args->order, "1 (piecewise constant) or 2 (MUSCL, least squares)")
      ->capture_default_str();
  c->add_option("--flux", args->flux, "numerical flux: roe, hllc or rusanov")
      ->capture_default_str();
  c->add_flag("--limiter,!--no-limiter", args->limiter, "Venkatakrishnan limiter (default off)");
  c->add_option("--stencil", args->stencil, "least-squares gradient stencil: node or face")
      ->capture_default_str();
  c->add_option("--perturbation", args->perturbation,
                "random node moves of the perturbed and jittered "
                "families, fraction of h")
      ->capture_default_str();
  c->add_option("--seed", args->seed, "random seed of the perturbed and jittered families")
      ->capture_default_str();
  c->add_option("--drop", args->drop_orders, "orders of residual drop to converge")
      ->capture_default_str();
  c->add_option("--max-iterations", args->max_iterations, "implicit iterations per mesh")
      ->capture_default_str();
  c->add_flag("--plot,!--no-plot", args->plot, "write PNG plots with scripts/plot_mms.py");
  c->add_flag("--pictures", args->pictures, "also write a PNG of the density error on every mesh");
  c->add_flag("--fields", args->fields, "also write every mesh with its error field (.vtu)");
  c->add_option("--plot-script", args->plot_script, "path of plot_mms.py");
  c->callback([args]() { run(*args); });
}

}  // namespace hymesh::app
