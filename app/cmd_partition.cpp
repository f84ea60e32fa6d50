// hymesh partition MESH --parts N [N ...] [--json OUT]: how the solver would split a mesh (a mesh
// file, or a case whose [flow.mesh] generates one) among N
// MPI ranks (partition.hpp, subdomain.hpp): edge cut, imbalance, and the halo each rank holds and
// exchanges, measured on the real partition without solving. The inputs of a scaling model.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fmt/core.h>
#include <fmt/format.h>
#include <memory>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>
#include <vector>

#include "commands.hpp"
#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/flow_config.hpp"
#include "hymesh/fv_geometry.hpp"
#include "hymesh/io.hpp"
#include "hymesh/partition.hpp"

namespace hymesh::app {

namespace {

struct PartitionArgs {
  std::string input;
  std::vector<int> parts;
  std::string json;
};

nlohmann::json measure(const FvGeometry& g, int parts) {
  const auto t0 = std::chrono::steady_clock::now();
  const CellPartition p = partition_cells(g, parts);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::vector<Index> halo = halo_cells_per_part(g, p);
  const Index halo_max = *std::max_element(halo.begin(), halo.end());
  const double halo_mean = std::accumulate(halo.begin(), halo.end(), 0.0) / parts;
  const double cells_mean = static_cast<double>(g.num_cells()) / parts;
  // One halo exchange sends each halo cell's four conserved values (8 bytes each).
  return {{"parts", parts},
          {"edge_cut", p.edge_cut},
          {"imbalance", p.imbalance},
          {"cells_per_part_min", *std::min_element(p.cells_per_part.begin(), p.cells_per_part.end())},
          {"cells_per_part_max", *std::max_element(p.cells_per_part.begin(), p.cells_per_part.end())},
          {"halo_cells_max", halo_max},
          {"halo_cells_mean", halo_mean},
          {"halo_fraction_mean", halo_mean / cells_mean},
          {"exchange_bytes_max", 32 * static_cast<long long>(halo_max)},
          {"partition_s", seconds}};
}

// A mesh file as read, or the mesh a case's [flow.mesh] generates (the meshes of a size study,
// without writing them).
Mesh input_mesh(const std::string& input) {
  const std::filesystem::path p(input);
  if (p.extension() != ".toml" && !std::filesystem::is_directory(p)) return read_mesh_file(input).mesh;
  const FlowConfig cfg = read_flow_config(input);
  if (!cfg.mesh) throw InputError(cfg.file.string(), "no [flow.mesh] table to generate a mesh from");
  return generate_flow_mesh(*cfg.mesh);
}

void run_partition(const PartitionArgs& a) {
  if (a.parts.empty()) throw InputError("--parts", "give at least one part count");
  const FvGeometry g = build_fv_geometry(input_mesh(a.input));
  nlohmann::json j{{"file", a.input}, {"cells", g.num_cells()}, {"partitions", nlohmann::json::array()}};
  fmt::print("{}: {} cells\n{:>6} {:>9} {:>9} {:>10} {:>11} {:>9} {:>12}\n", a.input, g.num_cells(), "parts",
             "edge cut", "imbalance", "halo max", "halo mean", "halo/own", "exchange kB");
  for (int n : a.parts) {
    const nlohmann::json m = measure(g, n);
    fmt::print("{:>6} {:>9} {:>9.4f} {:>10} {:>11.1f} {:>9.4f} {:>12.1f}\n", n, m["edge_cut"].get<Index>(),
               m["imbalance"].get<double>(), m["halo_cells_max"].get<Index>(), m["halo_cells_mean"].get<double>(),
               m["halo_fraction_mean"].get<double>(), m["exchange_bytes_max"].get<double>() / 1024.0);
    j["partitions"].push_back(m);
  }
  if (!a.json.empty()) {
    write_file_atomically(a.json, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
    fmt::print("wrote {}\n", a.json);
  }
}

}  // namespace

void register_partition(CLI::App& app) {
  auto a = std::make_shared<PartitionArgs>();
  CLI::App* cmd = app.add_subcommand(
      "partition", "how the solver's MPI ranks would split a mesh: edge cut, imbalance, halo per rank");
  cmd->add_option("mesh", a->input, "mesh file (.h5, .su2, .msh), or a case (.toml or folder) with a [flow.mesh]")
      ->required()
      ->check(CLI::ExistingPath);
  cmd->add_option("--parts", a->parts, "part (rank) counts to measure")->required();
  cmd->add_option("--json", a->json, "also write the figures as JSON");
  cmd->callback([a] { run_partition(*a); });
}

}  // namespace hymesh::app
