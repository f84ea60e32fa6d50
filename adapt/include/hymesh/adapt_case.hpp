#pragma once
// What an adaptation run is made from, read once: the case file's geometry and mesh settings
// (case_file.hpp), and the [flow] and [adapt] tables of the case file or of a flow file
// (flow_config.hpp, adapt_config.hpp). Command-line values come in as overrides of the files'
// keys (case_override.hpp), so every key has the one check of its table's reader, and its
// messages name file:line or the option. What the tables say of each other is checked here.
#include <filesystem>
#include <string>
#include <vector>

#include "hymesh/adapt_config.hpp"
#include "hymesh/adapt_loop.hpp"
#include "hymesh/case_file.hpp"
#include "hymesh/case_override.hpp"
#include "hymesh/flow_config.hpp"

namespace hymesh {

struct AdaptCaseSource {
  std::filesystem::path case_path;  // a case folder (its case.toml) or a .toml file
  std::filesystem::path flow_path;  // a .toml with the [flow] and [adapt] tables; empty: the case's
  // Those of [flow] (and its sub-tables) and [adapt] go to the flow file, the others to the case file.
  std::vector<CaseOverride> overrides;
  // The uniform sequence (uniform_refinement.hpp) rebuilds no wall from the metric, so the
  // adapted cycles' wall settings are not checked against each other.
  bool uniform = false;
};

struct AdaptCase {
  std::filesystem::path case_file, flow_file;
  Case geometry;  // the case's bodies, outer boundary and mesh settings
  FlowConfig flow;
  // The [adapt] table with the far-field and slip-wall markers of the flow's boundaries, and the
  // metric's anisotropy capped at what the split-tree can make (asked_max_aspect: the table's).
  AdaptOptions options;
  double asked_max_aspect = 0.0;
  // What the run was read from, so that a resumed run (adapt_run.hpp) can tell it is the same:
  // 64-bit FNV-1a digests of the case file's and the flow file's texts, and the overrides as
  // "origin = value".
  std::string case_digest, flow_digest;
  std::vector<std::string> overrides;
};

AdaptCase read_adapt_case(const AdaptCaseSource& source);
// From the texts of the case file and the flow file (the same text when they are one file).
AdaptCase parse_adapt_case(const std::string& case_text, const std::filesystem::path& case_file,
                           const std::string& flow_text, const std::filesystem::path& flow_file,
                           std::span<const CaseOverride> overrides, bool uniform = false);

}  // namespace hymesh
