// hymesh quality FILE [--json OUT]: per-region quality table (Verdict metrics, quality.hpp) and the
// validity check (validity.hpp) of a mesh in any readable format.
#include <cstdio>
#include <fmt/core.h>
#include <fmt/format.h>
#include <memory>
#include <string>

#include "commands.hpp"
#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/pipeline.hpp"
#include "hymesh/quality_report.hpp"

namespace hymesh::app {

namespace {

constexpr int kExitInvalid = 3;

struct QualityArgs {
  std::string input;
  std::string json;
  double area_tol = 1e-10;
  bool crossings = false;
};

void run_quality(const QualityArgs& a) {
  if (!(a.area_tol >= 0.0))
    throw InputError("--area-tol", fmt::format("must be a non-negative number, got {}", a.area_tol));
  keep_freed_memory_for_reuse();
  const MeshData data = read_mesh_file(a.input);
  const Mesh& mesh = data.mesh;
  const QualityCheck q = check_quality(mesh, a.area_tol, a.crossings);
  fmt::print("{}\n{}", a.input, quality_table(mesh, q.summary, q.validity));
  nlohmann::json j = q.json;
  j["file"] = a.input;
  if (a.crossings) {
    fmt::print("crossing or touching edge pairs: {}\n", q.crossings.count);
    for (const auto& p : q.crossings.pairs) fmt::print("  edge {}-{} meets edge {}-{}\n", p[0], p[1], p[2], p[3]);
  }
  const bool valid = q.valid;
  fmt::print("{}: {}\n", a.input, valid ? "valid" : "INVALID");
  if (!a.json.empty()) {
    write_file_atomically(a.json, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
    fmt::print("wrote {}\n", a.json);
  }
  std::fflush(stdout);
  // CLI11 passes a RuntimeError's exit code through main without printing anything.
  if (!valid) throw CLI::RuntimeError(kExitInvalid);
}

}  // namespace

void register_quality(CLI::App& app) {
  auto args = std::make_shared<QualityArgs>();
  CLI::App* cmd = app.add_subcommand(
      "quality", "Mesh quality table (Verdict metrics per region) and validity check");
  cmd->add_option("file", args->input, "Mesh file (.su2, .msh, .h5, .xdmf)")->required();
  cmd->add_option("--json", args->json, "Also write the numbers as JSON to this file");
  cmd->add_option("--area-tol", args->area_tol,
                  "Accepted relative difference between the cells' total area and the area the "
                  "boundary loops enclose")
      ->capture_default_str();
  cmd->add_flag("--crossings", args->crossings,
                "Also count pairs of edges that cross or touch (exact predicates)");
  cmd->footer(
      "Exit status: 0 when the mesh is valid, 3 when it was read but is invalid (negative, "
      "clockwise or degenerate cells, duplicate points, non-manifold or unmatched boundary edges, "
      "open boundary loops, area mismatch, or crossing edges with --crossings), 1 when the file "
      "cannot be read.");
  cmd->callback([args] { run_quality(*args); });
}

}  // namespace hymesh::app
