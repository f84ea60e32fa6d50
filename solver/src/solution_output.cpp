#include "hymesh/solution_output.hpp"

#include <fmt/format.h>

#include "hymesh/error.hpp"

namespace hymesh {

MeshData solution_mesh_data(const Mesh& mesh, std::span<const Conserved> state) {
  MeshData d;
  d.mesh = mesh;
  const std::size_t nc = state.size();
  CellField rho{"rho", 1, std::vector<double>(nc)}, u{"u", 1, std::vector<double>(nc)},
      v{"v", 1, std::vector<double>(nc)}, p{"p", 1, std::vector<double>(nc)},
      mach{"mach", 1, std::vector<double>(nc)}, cons{"conserved", 4, std::vector<double>(4 * nc)};
  for (std::size_t c = 0; c < nc; ++c) {
    const Primitive w = to_primitive(state[c]);
    rho.values[c] = w.rho;
    u.values[c] = w.u;
    v.values[c] = w.v;
    p.values[c] = w.p;
    mach.values[c] = mach_number(w);
    for (int k = 0; k < 4; ++k) cons.values[4 * c + k] = state[c][k];
  }
  d.fields = {std::move(rho), std::move(u), std::move(v), std::move(p), std::move(mach),
              std::move(cons)};
  return d;
}

std::vector<Conserved> state_from_mesh_data(const MeshData& data, const std::string& where) {
  const CellField* f = data.find_field("conserved");
  if (!f || f->components != 4)
    throw InputError(where, "no 'conserved' field with 4 components");
  const std::size_t nc = static_cast<std::size_t>(data.mesh.num_cells());
  if (f->values.size() != 4 * nc)
    throw InputError(where, fmt::format("the 'conserved' field has {} values for {} cells",
                                        f->values.size(), nc));
  std::vector<Conserved> U(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    for (int k = 0; k < 4; ++k) U[c][k] = f->values[4 * c + k];
    if (!is_physical(U[c]))
      throw InputError(where, fmt::format("cell {} holds an unphysical state", c));
  }
  return U;
}

}  // namespace hymesh
