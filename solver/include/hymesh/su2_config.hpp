#pragma once
// An SU2 configuration (.cfg) for a mesh written as .su2 and a case's [flow]: SU2 runs the same
// problem on the same mesh with it at once (`SU2_CFD out.cfg`). The boundary markers are the
// mesh's, each with the kind its [flow.boundary.NAME] gives: slip_wall -> MARKER_EULER,
// symmetry -> MARKER_SYM, farfield -> MARKER_FAR; the free stream, the flux, second order with
// Venkatakrishnan's limiter (or without), the force reference, and SU2's implicit solve with
// multigrid down to an RMS density residual of 10^-13.9, as the SU2 runs beside this project stop. Other boundary kinds (supersonic and subsonic inflow and outflow, dirichlet) take
// dimensional totals or states that the case does not hold in SU2's terms: they are refused.
//
// The limiter's coefficient is SU2's own K of eps^2 = (K h)^3, 0.05 (what the SU2 runs beside
// this project use, ../shared/tools/su2); hymesh's limiter_threshold scales the cell's own
// density and pressure instead (limiter.hpp), so the two limiters are alike, not the same.
#include <string>
#include <vector>

#include "hymesh/flow_config.hpp"

namespace hymesh {

// The configuration's text for `mesh_file` (the name SU2 will open, as written into
// MESH_FILENAME) with the markers `mesh_markers`. Throws InputError naming the flow's file and
// the marker when a marker has no [flow.boundary] entry, an entry names no marker of the mesh,
// or a boundary kind has no SU2 counterpart here.
std::string su2_configuration(const FlowConfig& flow, const std::vector<std::string>& mesh_markers,
                              const std::string& mesh_file);

}  // namespace hymesh
