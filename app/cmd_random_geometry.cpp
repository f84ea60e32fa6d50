// hymesh random-geometry --seed N -o DIR: a seeded random multi-body case (random_geometry.hpp):
// DIR/body_K.dat loop files and DIR/case.toml, ready for `hymesh mesh DIR -o OUT`.
#include <cstdint>
#include <fmt/format.h>
#include <memory>
#include <string>

#include "commands.hpp"
#include "hymesh/random_geometry.hpp"

namespace hymesh::app {

namespace {

struct RandomGeometryCommandOptions {
  std::uint64_t seed = 1;
  std::string out_dir;
  double first_height = 5.0e-4;
  RandomGeometryOptions generator;
};

}  // namespace

void register_random_geometry(CLI::App& app) {
  auto opt = std::make_shared<RandomGeometryCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "random-geometry",
      "Write a seeded random multi-body case (concave bodies, sharp corners, narrow passages)");
  cmd->add_option("--seed", opt->seed, "random seed (the case depends on it alone)")->required();
  cmd->add_option("-o,--output", opt->out_dir, "output folder for case.toml and body files")
      ->required();
  cmd->add_option("--first-height", opt->first_height, "viscous first-layer height of the bodies")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--min-bodies", opt->generator.min_bodies, "fewest bodies")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-bodies", opt->generator.max_bodies, "most bodies")
      ->check(CLI::PositiveNumber);
  cmd->callback([opt] {
    const RandomGeometry g = random_geometry(opt->seed, opt->generator);
    write_random_case(g, opt->out_dir, opt->first_height);
    Index segments = 0;
    for (const auto& b : g.bodies) segments += static_cast<Index>(b.size());
    fmt::print("seed {}: {} bodies, {} segments, narrowest gap {:.4g}, {} candidates rejected; "
               "wrote {}/case.toml\n",
               opt->seed, g.bodies.size(), segments, g.narrowest_gap, g.rejected, opt->out_dir);
  });
}

}  // namespace hymesh::app
