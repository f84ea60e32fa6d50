#pragma once
// A solution as the cell fields of a MeshData, for the native HDF5/XDMF and VTU writers:
// rho, u, v, p, mach (one component each) and conserved (4 components, the restart state).
#include <span>

#include "hymesh/gas.hpp"
#include "hymesh/mesh.hpp"

namespace hymesh {

MeshData solution_mesh_data(const Mesh& mesh, std::span<const Conserved> state);

// The conserved state of a MeshData's "conserved" field; InputError naming `where` when the
// field is missing, has the wrong size, or holds an unphysical state.
std::vector<Conserved> state_from_mesh_data(const MeshData& data, const std::string& where);

}  // namespace hymesh
