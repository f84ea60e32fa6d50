// hymesh: mesh, solve, adapt, verify. Sub-commands are in app/cmd_*.cpp.
#include <exception>
#include <fmt/core.h>

#include "commands.hpp"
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const hymesh::InputError& e) {
    fmt::print(stderr, "hymesh: error: {}\n", e.what());
    return 1;
  } catch (const hymesh::NotConvergedError& e) {
    // Its own status: the run finished and wrote its files, but did not reach its goal.
    fmt::print(stderr, "hymesh: not converged: {}\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "hymesh: error: {}\n", e.what());
    return 2;
  }
  return 0;
}
