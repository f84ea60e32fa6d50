#pragma once
// The split tree's input of the naca0012 case: its own sources, root box and tree options
// (aspect limit 4, minimum spacing), with every spacing divided by `refinement`. Factor 1 is the
// case as it meshes, larger factors the same gradation pattern at 10^5 and 10^6 leaves.
#include <filesystem>
#include <optional>
#include <vector>

#include "hymesh/case_file.hpp"
#include "hymesh/pipeline.hpp"
#include "hymesh/split_tree.hpp"

namespace hymesh::bench {

struct TreeInput {
  Box root;
  std::vector<MetricSource> sources;
  SplitTreeOptions options;
};

// The case file, found from this file's place in the source tree.
inline std::filesystem::path naca0012_case_file() {
  return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "cases" / "naca0012" /
         "case.toml";
}

// Empty when the case file is missing (the benchmark then skips, naming naca0012_case_file()).
inline std::optional<TreeInput> naca0012_tree_input(double refinement) {
  const auto file = naca0012_case_file();
  if (!std::filesystem::exists(file)) return std::nullopt;
  const Case c = read_case(file);
  const Geometry g = build_geometry(c);
  TreeInput in{background_root_box(g, c.mesh.root_margin), case_sources(c, g), c.mesh.tree};
  const double f2 = refinement * refinement;
  for (MetricSource& s : in.sources) {
    s.m.a *= f2;
    s.m.b *= f2;
    s.m.c *= f2;
  }
  in.options.min_spacing /= refinement;
  return in;
}

}  // namespace hymesh::bench
