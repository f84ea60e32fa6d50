#pragma once
// An adaptation run of a case, as `hymesh adapt` makes it: the loop (adapt_loop.hpp) with the
// cycle's mesh (cycle_mesh.hpp), solve and adjoint (cycle_solve.hpp), files (cycle_output.hpp)
// and pictures (cycle_pictures.hpp), a progress line per cycle (AdaptRunOptions::on_line), and DIR/report.json
// listing every complete cycle (cells, cl, cd, cm, time_s and each stage's time) after the run's
// settings, rewritten after each cycle with "finished" false until the run ends. A cycle's folder
// is written whole under DIR/incomplete/ and renamed into place, so a run stopped at any moment
// (SIGKILL included) leaves complete cycles only, and `resume` continues it (adapt_resume.hpp).
//
// The uniform sequence (CyclePlan::uniform_levels) replaces the adaptation by uniformly refined
// meshes of the same kind: one cycle per level, started from the previous level's transferred
// solution, no early stop and no adjoint; everything else (solves, outputs, report) is the same,
// so both sequences compare one to one.
//
// Under mpirun (distributed.hpp) rank 0 alone meshes each cycle, prints and writes; it sends the
// mesh to the other ranks, every rank solves its part of it and holds the gathered solution, and
// each rank computes the metric and the solution transfer of the next cycle from that same
// solution, so the ranks' cycles stay identical.
#include <filesystem>
#include <functional>
#include <string>
#include <span>
#include <string_view>
#include <vector>

#include "hymesh/adapt_case.hpp"
#include "hymesh/adapt_loop.hpp"
#include "hymesh/cycle_mesh.hpp"

namespace hymesh {

struct AdaptRunOptions {
  std::filesystem::path out;  // DIR: cycle-K/ folders and report.json
  CyclePlan plan;
  bool pictures = true;
  // Start after the last complete cycle DIR/report.json lists (adapt_resume.hpp), the settings
  // checked against the stopped run's; from cycle 0 when DIR holds none.
  bool resume = false;
  // Where the run's lines go (each cycle's progress line, solver notes, the closing line); empty:
  // stdout.
  std::function<void(const std::string& line)> on_line;
  // Called as a cycle's stage starts ("meshing", "solving", "writing"), for progress; may be empty.
  std::function<void(int cycle, std::string_view stage)> on_stage;
  // Called on rank 0 at each solver iteration of a cycle with its text (solve_run.hpp's
  // iteration_text), for progress; may be empty.
  std::function<void(int cycle, std::string_view text)> on_iteration;
  // Cycle 0's initial state, one per cell of its mesh (a neighbouring angle's cycle-0 solution on
  // the same case, as `hymesh polar --adapt` passes it); empty: the free stream. Of another size
  // than the mesh: a logic_error.
  std::vector<Conserved> initial_state;
  // Called on every rank after each cycle (its files written), with its record and solution; may
  // be empty.
  std::function<void(const CycleRecord& record, std::span<const Conserved> state)> on_cycle;
};

// The schedule of the uniform sequence: one cycle per level, no early stop, the complexities
// (which then only size the metric field each cycle still writes) one fewer than the levels, and
// the density goal (the levels make no use of the metric).
AdaptOptions uniform_schedule(AdaptOptions options, std::size_t levels);

// Runs the loop; a cycle whose solve diverges stops it with a std::runtime_error after writing
// DIR/cycle-K-failed/. NotConvergedError (after the report is written) when a cycle's solve did
// not converge.
AdaptResult run_adapt_case(AdaptCase c, const AdaptRunOptions& run);
// The case `hymesh adapt` runs from a case's files: read_adapt_case, each loop of a several-loop
// body file as a body of its own (one_loop_per_body: the loop refines one loop per body).
AdaptCase read_adapt_files(const AdaptCaseSource& source);
// run_adapt_case of read_adapt_files.
AdaptResult run_adapt_files(const AdaptCaseSource& source, const AdaptRunOptions& run);

}  // namespace hymesh
