#pragma once
// Resuming an adaptation run that stopped (killed, out of time, the machine gone) at its last
// complete cycle.
//
// A run (adapt_run.hpp) writes each cycle into DIR/incomplete/cycle-K/ and renames the folder to
// DIR/cycle-K/ only once every file of it is written, then rewrites DIR/report.json (atomically)
// listing the complete cycles, with "finished": false until the run ends. The report is the
// record: a cycle folder it does not list (the stop came between the rename and the report) is
// made again. A resumed run checks that its settings are the stopped run's (the digests of the
// case and flow files, the options, the schedule), reads the last listed cycle's mesh.h5,
// solution.h5 and metric.h5, and starts the loop after it (adapt_loop.hpp, AdaptStart): the
// files hold the state, mesh and metric to the bit, so the later cycles are those the run
// would have made.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "hymesh/adapt_loop.hpp"

namespace hymesh {

struct ResumePoint {
  AdaptStart start;
  std::vector<nlohmann::json> entries;  // DIR/report.json's entries of the complete cycles
};

// InputError naming `where` and the first setting that differs. The thread count and the two
// files' paths may differ (the results do not depend on the threads; the digests stand for
// the files).
void check_same_settings(const nlohmann::json& saved, const nlohmann::json& now,
                         const std::filesystem::path& where);

// The point to resume DIR at; std::nullopt when DIR/report.json lists no complete cycle (the run
// stopped in its first cycle). InputError naming the file when the report or a cycle's files do
// not read or do not fit each other, or when the settings differ.
std::optional<ResumePoint> read_resume_point(const std::filesystem::path& out, const nlohmann::json& settings);

// Removes what a stopped run left beyond its first `complete` cycles: DIR/incomplete/ and the
// DIR/cycle-K/ (K >= complete) and DIR/cycle-K-failed/ folders.
void remove_incomplete_cycles(const std::filesystem::path& out, int complete);

}  // namespace hymesh
