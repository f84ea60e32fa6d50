#pragma once
// Each sub-command of the hymesh program lives in its own file and registers itself here.
#include <CLI/CLI.hpp>

namespace hymesh::app {

void register_quality(CLI::App& app);
void register_convert(CLI::App& app);
void register_adapt(CLI::App& app);
void register_mms(CLI::App& app);
void register_plot(CLI::App& app);
void register_mesh(CLI::App& app);
void register_solve(CLI::App& app);
void register_random_geometry(CLI::App& app);
void register_partition(CLI::App& app);
void register_polar(CLI::App& app);

}  // namespace hymesh::app
