// hymesh: mesh, solve, adapt, verify. Sub-commands are in app/cmd_*.cpp.
#include <exception>
#include <string_view>
#include <fmt/core.h>

#include "commands.hpp"
#include "hymesh/distributed.hpp"
#include "hymesh/error.hpp"
#include "hymesh/steady_solver.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hymesh: adaptive hybrid meshing and Euler solutions in 2D"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hymesh 0.1.0");
  hymesh::app::register_quality(app);
  hymesh::app::register_convert(app);
  hymesh::app::register_mms(app);
  hymesh::app::register_plot(app);
  hymesh::app::register_mesh(app);
  hymesh::app::register_solve(app);
  hymesh::app::register_adapt(app);
  hymesh::app::register_random_geometry(app);
  hymesh::app::register_partition(app);
  hymesh::app::register_polar(app);
  // Under mpirun an error may strike one rank alone while the others wait for it in a collective
  // call: it ends every rank (abort_world). Not converging is decided by all ranks together, so
  // they all return 3 in the ordinary way; rank 0 alone says it.
  const auto fail = [](const char* what, const std::exception& e, int code) {
    const int rank = hymesh::world_rank();
    if (rank == 0)
      fmt::print(stderr, "hymesh: {}: {}\n", what, e.what());
    else
      fmt::print(stderr, "hymesh (rank {}): {}: {}\n", rank, what, e.what());
    hymesh::abort_world(code);
    return code;
  };
  // Only solve, adapt and polar divide their work among MPI ranks; any other command on several
  // ranks would do the same work and write the same files once per rank.
  const auto ranked = [](std::string_view c) { return c == "solve" || c == "adapt" || c == "polar"; };
  if (argc > 1 && hymesh::world_size() > 1 && !ranked(argv[1])) {
    if (hymesh::world_rank() == 0)
      fmt::print(stderr, "hymesh: error: '{}' runs on one process; only solve, adapt and polar run on {} MPI ranks\n",
                 argv[1], hymesh::world_size());
    return 1;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const hymesh::InputError& e) {
    return fail("error", e, 1);
  } catch (const hymesh::NotConvergedError& e) {
    // Its own status: the run finished and wrote its files, but did not reach its goal.
    if (hymesh::world_rank() == 0) fmt::print(stderr, "hymesh: not converged: {}\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    return fail("error", e, 2);
  }
  return 0;
}
