#pragma once
// The pictures of an adaptation cycle, in DIR/cycle-K/: mesh.png, and for every zoom window of
// the case mesh_<zoom>.png, mach_<zoom>.png (the Mach number), metric_<zoom>.png (the spacing
// h1 the solution asks for, log scale) and with the drag goal adjoint_<zoom>.png.
#include <filesystem>
#include <span>
#include <string>

#include "hymesh/case_file.hpp"
#include "hymesh/gas.hpp"
#include "hymesh/mesh.hpp"
#include "hymesh/metric.hpp"

namespace hymesh {

// `metric` and `adjoint` may be empty (their pictures are then left out).
void write_cycle_pictures(const std::filesystem::path& dir, const Case& c, int cycle, const Mesh& mesh,
                          std::span<const Conserved> state, std::span<const Metric> metric,
                          std::span<const Conserved> adjoint);

}  // namespace hymesh
