#pragma once
// The records of an adaptation run: each cycle's JSON (DIR/cycle-K/report.json and the entries
// of DIR/report.json), the run's settings that shaped its meshes, and the progress line.
#include <nlohmann/json.hpp>
#include <optional>

#include "hymesh/adapt_case.hpp"
#include "hymesh/adapt_loop.hpp"
#include "hymesh/cycle_mesh.hpp"
#include "hymesh/surface_spacing.hpp"

namespace hymesh {

// Cells, forces, convergence, the adjoint's solve, stage times and the next metric's clipping.
nlohmann::json cycle_json(const CycleRecord& r);

// The record cycle_json wrote, back (a resumed run's complete cycles); InputError naming `where`
// when a figure is missing or of the wrong type.
CycleRecord cycle_record_from_json(const nlohmann::json& j, const std::string& where);

// The metric surface spacing of a cycle: the split's counts, the wall's normal spacing, the
// first heights' factors and the outer loop's segments.
nlohmann::json surface_json(const SurfaceSpacingStats& st, double max_turn_deg, double gradation);

// The run's settings: case, flow, tree and metric anisotropy, mode, schedule and every [adapt]
// setting that shapes the adapted cycles, so that a report says what made its meshes.
nlohmann::json run_settings_json(const AdaptCase& c, const CyclePlan& plan);

// One line per cycle: cells (the wall's and outer loop's split with `surface`), forces,
// convergence, and the time of each stage.
std::string progress_line(const CycleRecord& r, const nlohmann::json* surface, double transfer_orders,
                          MetricGoal goal);

}  // namespace hymesh
