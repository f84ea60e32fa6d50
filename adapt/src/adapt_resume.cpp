#include "hymesh/adapt_resume.hpp"

#include <fmt/format.h>
#include <fstream>
#include <cctype>
#include <string>

#include "hymesh/adapt_report.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/solution_output.hpp"

namespace hymesh {

namespace fs = std::filesystem;

namespace {

nlohmann::json comparable(nlohmann::json settings) {
  for (const char* key : {"threads", "case", "flow", "cycles", "stop_reason", "time_s", "finished",
                          "complete_cycles"})
    settings.erase(key);
  return settings;
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "cannot be read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), fmt::format("is not JSON: {}", e.what()));
  }
}

std::vector<double> field_values(const MeshData& d, const char* name, const fs::path& file) {
  const CellField* f = d.find_field(name);
  if (!f || f->components != 1 || f->values.size() != static_cast<std::size_t>(d.mesh.num_cells()))
    throw InputError(file.string(), fmt::format("has no field '{}' of one value per cell", name));
  return f->values;
}

std::vector<Metric> metric_from_file(const fs::path& file, Index cells) {
  const MeshData d = read_mesh_file(file);
  if (d.mesh.num_cells() != cells)
    throw InputError(file.string(), fmt::format("has {} cells, the cycle's mesh {}", d.mesh.num_cells(), cells));
  const std::vector<double> a = field_values(d, "metric_m11", file), b = field_values(d, "metric_m12", file),
                            c = field_values(d, "metric_m22", file);
  std::vector<Metric> m(a.size());
  for (std::size_t k = 0; k < m.size(); ++k) m[k] = {a[k], b[k], c[k]};
  return m;
}

}  // namespace

void check_same_settings(const nlohmann::json& saved, const nlohmann::json& now, const fs::path& where) {
  const nlohmann::json a = comparable(saved), b = comparable(now);
  if (a == b) return;
  // The first differing key in a flattened walk names the setting.
  const nlohmann::json fa = a.flatten(), fb = b.flatten();
  for (auto it = fb.begin(); it != fb.end(); ++it)
    if (!fa.contains(it.key()) || fa[it.key()] != it.value())
      throw InputError(where.string(),
                       fmt::format("cannot resume: the run's setting {} was {}, it is now {} (resume with "
                                   "the case, flow file and options the run was started with)",
                                   it.key(), fa.contains(it.key()) ? fa[it.key()].dump() : "absent", it.value().dump()));
  for (auto it = fa.begin(); it != fa.end(); ++it)
    if (!fb.contains(it.key()))
      throw InputError(where.string(), fmt::format("cannot resume: the run's setting {} was {}, it is now absent",
                                                   it.key(), it.value().dump()));
}

std::optional<ResumePoint> read_resume_point(const fs::path& out, const nlohmann::json& settings) {
  const fs::path file = out / "report.json";
  if (!fs::exists(file)) return std::nullopt;
  const nlohmann::json report = read_json(file);
  check_same_settings(report, settings, file);
  if (!report.contains("cycles") || !report["cycles"].is_array())
    throw InputError(file.string(), "has no 'cycles' list");
  ResumePoint p;
  for (const nlohmann::json& entry : report["cycles"]) {
    p.start.done.push_back(cycle_record_from_json(entry, file.string()));
    p.entries.push_back(entry);
  }
  if (p.start.done.empty()) return std::nullopt;
  const CycleRecord& last = p.start.done.back();
  const fs::path dir = out / fmt::format("cycle-{}", last.cycle);
  const fs::path mesh_file = dir / "mesh.h5", solution_file = dir / "solution.h5";
  p.start.mesh = read_mesh_file(mesh_file).mesh;
  if (p.start.mesh.num_cells() != last.cells)
    throw InputError(mesh_file.string(), fmt::format("has {} cells; {} lists {} for cycle {}", p.start.mesh.num_cells(),
                                                     file.string(), last.cells, last.cycle));
  const MeshData solution = read_mesh_file(solution_file);
  if (solution.mesh.num_cells() != last.cells)
    throw InputError(solution_file.string(), fmt::format("has {} cells, the cycle's mesh {}",
                                                         solution.mesh.num_cells(), last.cells));
  p.start.state = state_from_mesh_data(solution, solution_file.string());
  p.start.metric = metric_from_file(dir / "metric.h5", last.cells);
  return p;
}

namespace {

// K of a folder named cycle-K or cycle-K-failed (K of at most 6 digits); -1 for any other name.
int cycle_of_folder(const std::string& name) {
  const std::string prefix = "cycle-";
  if (!name.starts_with(prefix)) return -1;
  std::size_t end = prefix.size();
  while (end < name.size() && end - prefix.size() < 7 && std::isdigit(static_cast<unsigned char>(name[end]))) ++end;
  const std::size_t digits = end - prefix.size();
  if (digits == 0 || digits > 6) return -1;
  const std::string rest = name.substr(end);
  if (!rest.empty() && rest != "-failed") return -1;
  return std::stoi(name.substr(prefix.size(), digits));
}

}  // namespace

void remove_incomplete_cycles(const fs::path& out, int complete) {
  fs::remove_all(out / "incomplete");
  if (!fs::is_directory(out)) return;
  std::vector<fs::path> stale;
  for (const fs::directory_entry& e : fs::directory_iterator(out))
    if (e.is_directory() && cycle_of_folder(e.path().filename().string()) >= complete) stale.push_back(e.path());
  for (const fs::path& p : stale) fs::remove_all(p);
}

}  // namespace hymesh
