#pragma once
// Small Euler problems the solver's tests share.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hymesh/fv_geometry.hpp"
#include "hymesh/mesh_generators.hpp"
#include "hymesh/residual.hpp"

namespace hymesh::test {

struct RampCase {
  FvGeometry geometry;
  EulerProblem problem;
};

// A coarse M 3 ramp channel: supersonic inflow left, outflow right, wall below, free stream above.
inline std::unique_ptr<RampCase> ramp_case(int nx, int ny, int order, double mach = 3.0) {
  RampChannelOptions ro;
  ro.nx = nx;
  ro.ny = ny;
  auto rc = std::make_unique<RampCase>();
  rc->geometry = build_fv_geometry(ramp_channel(ro));
  EulerProblem& p = rc->problem;
  p.geometry = &rc->geometry;
  p.disc.order = order;
  const Primitive inf = freestream_state(mach, 0.0);
  p.reference = inf;
  p.boundary.resize(rc->geometry.markers.size());
  for (std::size_t m = 0; m < rc->geometry.markers.size(); ++m) {
    const std::string& name = rc->geometry.markers[m];
    BoundaryCondition bc;
    bc.state = inf;
    bc.kind = name == "wall" ? BcKind::slip_wall
              : name == "inflow" ? BcKind::supersonic_inflow
              : name == "outflow" ? BcKind::supersonic_outflow
                                  : BcKind::farfield;
    p.boundary[m] = bc;
  }
  return rc;
}

// U + e V and U - e V, for central differences along V.
inline std::pair<std::vector<Conserved>, std::vector<Conserved>> plus_minus(const std::vector<Conserved>& U,
                                                                            const std::vector<Conserved>& V,
                                                                            double e) {
  std::pair<std::vector<Conserved>, std::vector<Conserved>> pm{U, U};
  for (std::size_t c = 0; c < U.size(); ++c)
    for (int k = 0; k < 4; ++k) {
      pm.first[c][k] += e * V[c][k];
      pm.second[c][k] -= e * V[c][k];
    }
  return pm;
}

}  // namespace hymesh::test
