#include "hymesh/cycle_pictures.hpp"

#include <cmath>
#include <fmt/format.h>

#include "hymesh/plot.hpp"
#include "hymesh/solution_output.hpp"

namespace hymesh {

void write_cycle_pictures(const std::filesystem::path& dir, const Case& c, int cycle, const Mesh& mesh,
                          std::span<const Conserved> state, std::span<const Metric> metric,
                          std::span<const Conserved> adjoint) {
  PlotOptions po;
  po.title = fmt::format("{} cycle {}: {} cells", c.name, cycle, mesh.num_cells());
  write_mesh_png(dir / "mesh.png", mesh, po);
  PlotOptions pm = po;
  pm.colour = PlotOptions::Colour::scalar;
  pm.scalar_name = "Mach";
  pm.edges = false;
  for (const CellField& f : solution_mesh_data(mesh, state).fields)
    if (f.name == "mach") pm.scalar = f.values;
  for (const ZoomWindow& z : c.zoom) {
    const PlotWindow w{z.box.lo.x, z.box.hi.x, z.box.lo.y, z.box.hi.y};
    po.window = w;
    write_mesh_png(dir / fmt::format("mesh_{}.png", z.name), mesh, po);
    pm.window = w;
    write_mesh_png(dir / fmt::format("mach_{}.png", z.name), mesh, pm);
    if (!metric.empty()) {
      PlotOptions ph = pm;
      ph.scalar_name = "log10 h1";
      ph.scalar.clear();
      for (const Metric& m : metric) ph.scalar.push_back(-0.5 * std::log10(eigen(m).l1));
      write_mesh_png(dir / fmt::format("metric_{}.png", z.name), mesh, ph);
    }
    if (adjoint.size() == static_cast<std::size_t>(mesh.num_cells())) {
      PlotOptions pa = pm;
      pa.scalar_name = "drag adjoint (continuity)";
      pa.scalar.clear();
      for (const Conserved& psi : adjoint) pa.scalar.push_back(psi[0]);
      write_mesh_png(dir / fmt::format("adjoint_{}.png", z.name), mesh, pa);
    }
  }
}

}  // namespace hymesh
