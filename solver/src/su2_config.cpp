#include "hymesh/su2_config.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <map>

#include "hymesh/error.hpp"

namespace hymesh {

namespace {

// SU2's marker keyword of a boundary kind; empty where this export has none.
std::string marker_keyword(BcKind k) {
  switch (k) {
    case BcKind::slip_wall: return "MARKER_EULER";
    case BcKind::symmetry: return "MARKER_SYM";
    case BcKind::farfield: return "MARKER_FAR";
    default: return "";
  }
}

std::string flux_keyword(FluxScheme s) {
  switch (s) {
    case FluxScheme::roe: return "ROE";
    case FluxScheme::hllc: return "HLLC";
    case FluxScheme::rusanov: return "LAX-FRIEDRICH";
  }
  return "ROE";
}

// Per SU2 keyword, the markers of that kind, in the mesh's order.
std::map<std::string, std::vector<std::string>> markers_by_keyword(const FlowConfig& flow,
                                                                    const std::vector<std::string>& mesh_markers) {
  const std::string where = flow.file.string();
  for (const FlowBoundary& b : flow.boundaries)
    if (std::find(mesh_markers.begin(), mesh_markers.end(), b.marker) == mesh_markers.end())
      throw InputError(b.where.empty() ? where : b.where,
                       fmt::format("[flow.boundary.{}]: the mesh has no marker '{}'", b.marker, b.marker));
  std::map<std::string, std::vector<std::string>> out;
  for (const std::string& m : mesh_markers) {
    const auto b = std::find_if(flow.boundaries.begin(), flow.boundaries.end(),
                                [&](const FlowBoundary& x) { return x.marker == m; });
    if (b == flow.boundaries.end())
      throw InputError(where, fmt::format("the mesh's marker '{}' has no [flow.boundary.{}] entry", m, m));
    const std::string key = marker_keyword(b->bc.kind);
    if (key.empty())
      throw InputError(b->where.empty() ? where : b->where,
                       fmt::format("[flow.boundary.{}]: type '{}' has no SU2 counterpart in this export (slip_wall, "
                                   "symmetry and farfield have)", m, bc_kind_name(b->bc.kind)));
    out[key].push_back(m);
  }
  return out;
}

std::string marker_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k) s += (k ? ", " : "") + names[k];
  return s;
}

}  // namespace

std::string su2_configuration(const FlowConfig& flow, const std::vector<std::string>& mesh_markers,
                              const std::string& mesh_file) {
  const auto markers = markers_by_keyword(flow, mesh_markers);
  const bool second = flow.disc.order >= 2;
  std::string s;
  s += fmt::format("% SU2 configuration written by hymesh from {} for {}\n", flow.file.string(), mesh_file);
  s += "SOLVER= EULER\nMATH_PROBLEM= DIRECT\nRESTART_SOL= NO\n";
  s += fmt::format("MACH_NUMBER= {}\nAOA= {}\n", flow.mach, flow.alpha_deg);
  s += "FREESTREAM_PRESSURE= 101325.0\nFREESTREAM_TEMPERATURE= 288.15\n";
  s += "REF_DIMENSIONALIZATION= FREESTREAM_PRESS_EQ_ONE\n";
  s += fmt::format("REF_ORIGIN_MOMENT_X= {}\nREF_ORIGIN_MOMENT_Y= {}\nREF_ORIGIN_MOMENT_Z= 0.0\n",
                   flow.reference.moment_center.x, flow.reference.moment_center.y);
  s += fmt::format("REF_LENGTH= {}\nREF_AREA= {}\n", flow.reference.chord, flow.reference.chord);
  for (const auto& [key, names] : markers) s += fmt::format("{}= ( {} )\n", key, marker_list(names));
  if (auto w = markers.find("MARKER_EULER"); w != markers.end())
    s += fmt::format("MARKER_PLOTTING= ( {} )\nMARKER_MONITORING= ( {} )\n", marker_list(w->second),
                     marker_list(w->second));
  s += "NUM_METHOD_GRAD= WEIGHTED_LEAST_SQUARES\n";
  s += fmt::format("CONV_NUM_METHOD_FLOW= {}\n", flux_keyword(flow.disc.flux.scheme));
  s += fmt::format("MUSCL_FLOW= {}\n", second ? "YES" : "NO");
  if (second) {
    s += fmt::format("SLOPE_LIMITER_FLOW= {}\n", flow.disc.limiter ? "VENKATAKRISHNAN" : "NONE");
    // SU2's K of eps^2 = (K h)^3, not hymesh's limiter_threshold (su2_config.hpp).
    if (flow.disc.limiter) s += "VENKAT_LIMITER_COEFF= 0.05\n";
  }
  s += "TIME_DISCRE_FLOW= EULER_IMPLICIT\nCFL_NUMBER= 20.0\nCFL_ADAPT= NO\n";
  s += "LINEAR_SOLVER= FGMRES\nLINEAR_SOLVER_PREC= ILU\nLINEAR_SOLVER_ERROR= 1E-6\nLINEAR_SOLVER_ITER= 10\n";
  s += "MGLEVEL= 3\nMGCYCLE= W_CYCLE\n";
  // SU2's explicit-in-the-nonlinearity implicit iterations need thousands where Newton needs tens.
  s += "ITER= 2000\n";
  s += "CONV_FIELD= RMS_DENSITY\nCONV_RESIDUAL_MINVAL= -13.9\nCONV_STARTITER= 10\n";
  s += "SCREEN_OUTPUT= (INNER_ITER, WALL_TIME, RMS_DENSITY, RMS_ENERGY, LIFT, DRAG)\n";
  s += "HISTORY_OUTPUT= (ITER, WALL_TIME, RMS_RES, AERO_COEFF)\n";
  s += "OUTPUT_FILES= (RESTART, SURFACE_CSV)\nTABULAR_FORMAT= CSV\nCONV_FILENAME= history\n";
  s += fmt::format("MESH_FORMAT= SU2\nMESH_FILENAME= {}\n", mesh_file);
  return s;
}

}  // namespace hymesh
