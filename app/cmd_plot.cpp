// hymesh plot FILE -o OUT.png: a PNG picture of a mesh, cells coloured by region (viscous green,
// background red, stitch blue) or by a cell field, boundary edges by marker (plot.hpp).
#include <charconv>
#include <cmath>
#include <fmt/core.h>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/plot.hpp"
#include "hymesh/quality.hpp"

namespace hymesh::app {

namespace {

struct PlotArgs {
  std::string input;
  std::string output;
  std::string window;
  std::string field;
  std::string title;
  int width = 1600;
  int height = 0;
  double line_width = 0.6;
  bool no_edges = false;
  bool log = false;
};

PlotWindow parse_window(const std::string& text) {
  std::vector<double> v;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string part = text.substr(start, end - start);
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size())
      throw InputError("--window", fmt::format("'{}' is not a number (expected xmin,xmax,ymin,ymax)", part));
    v.push_back(x);
    start = end + 1;
  }
  if (v.size() != 4)
    throw InputError("--window", fmt::format("expected 4 numbers xmin,xmax,ymin,ymax, got {}", v.size()));
  return {v[0], v[1], v[2], v[3]};
}

// The values of field NAME (or NAME[k] for component k). Quality metrics are computed on demand:
// "aspect_ratio" and "quality_aspect_ratio" both work.
std::vector<double> field_values(MeshData& data, const std::string& spec, std::string& label) {
  std::string name = spec;
  int component = 0;
  if (const auto open = spec.find('['); open != std::string::npos && spec.back() == ']') {
    name = spec.substr(0, open);
    const std::string k = spec.substr(open + 1, spec.size() - open - 2);
    const auto [ptr, ec] = std::from_chars(k.data(), k.data() + k.size(), component);
    if (ec != std::errc() || ptr != k.data() + k.size() || component < 0)
      throw InputError("--field", fmt::format("bad component '{}' in '{}'", k, spec));
  }
  const CellField* f = data.find_field(name);
  if (!f) {
    const std::string qname = name.rfind("quality_", 0) == 0 ? name : "quality_" + name;
    for (const char* metric : quality_metric_names())
      if (qname == std::string("quality_") + metric) {
        add_quality_fields(data);
        f = data.find_field(qname);
        name = qname;
        break;
      }
  }
  if (!f) {
    std::string known;
    for (const auto& g : data.fields) known += " " + g.name;
    for (const char* metric : quality_metric_names()) known += std::string(" ") + metric;
    throw InputError("--field", fmt::format("no cell field '{}' (known:{})", name, known));
  }
  if (component >= f->components)
    throw InputError("--field", fmt::format("field '{}' has {} component(s)", name, f->components));
  const auto nc = static_cast<std::size_t>(data.mesh.num_cells());
  std::vector<double> v(nc);
  for (std::size_t c = 0; c < nc; ++c)
    v[c] = f->values[c * static_cast<std::size_t>(f->components) + static_cast<std::size_t>(component)];
  label = f->components > 1 ? fmt::format("{}[{}]", name, component) : name;
  return v;
}

void run_plot(const PlotArgs& a) {
  if (a.output.empty()) throw InputError("-o", "an output file name is needed");
  MeshData data = read_mesh_file(a.input);
  PlotOptions opt;
  if (!a.window.empty()) opt.window = parse_window(a.window);
  opt.width = a.width;
  opt.height = a.height;
  opt.line_width = a.line_width;
  opt.edges = !a.no_edges;
  if (!a.field.empty()) {
    opt.colour = PlotOptions::Colour::scalar;
    opt.scalar = field_values(data, a.field, opt.scalar_name);
    if (a.log) {
      for (double& v : opt.scalar) v = v > 0.0 ? std::log10(v) : std::nan("");
      opt.scalar_name = "log10 " + opt.scalar_name;
    }
  }
  opt.title = a.title.empty() ? fmt::format("{}: {} cells", a.input, data.mesh.num_cells()) : a.title;
  write_mesh_png(a.output, data.mesh, opt);
  fmt::print("wrote {}\n", a.output);
}

}  // namespace

void register_plot(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand("plot", "PNG picture of a mesh, coloured by region or a cell field");
  cmd->add_option("file", args->input, "Mesh file (.su2, .msh, .h5, .xdmf)")->required();
  cmd->add_option("-o,--output", args->output, "Output PNG file")->required();
  cmd->add_option("--window", args->window, "Part to show: xmin,xmax,ymin,ymax (default: all)");
  cmd->add_option("--field", args->field,
                  "Colour by this cell field (NAME or NAME[k]); quality metrics (aspect_ratio, "
                  "scaled_jacobian, ...) are computed when the file has none");
  cmd->add_flag("--log", args->log, "Colour by log10 of the field (non-positive values grey)");
  cmd->add_option("--width", args->width, "Image width in pixels")->capture_default_str();
  cmd->add_option("--height", args->height, "Image height in pixels (default: from the window)");
  cmd->add_option("--line-width", args->line_width, "Cell edge width in pixels")->capture_default_str();
  cmd->add_flag("--no-edges", args->no_edges, "Fill cells without drawing their edges");
  cmd->add_option("--title", args->title, "Title (default: file name and cell count)");
  cmd->callback([args] { run_plot(*args); });
}

}  // namespace hymesh::app
