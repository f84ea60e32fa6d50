#pragma once
// A value for a key of a case file given from outside it (a command-line option). The readers
// put it into the parsed file before any check, so the key's one check applies to it as to the
// file's own value, and its messages name `origin` (the option) where they name file:line.
#include <span>
#include <string>
#include <vector>

namespace hymesh {

struct CaseOverride {
  std::string table;   // the key's table: "mesh", "flow", "adapt"
  std::string key;     // "aspect_ratio_limit"
  std::string value;   // TOML value text: 8, "mixed", [2000, 4000], true
  std::string origin;  // "--aspect-ratio-limit"

  static CaseOverride number(std::string table, std::string key, double v, std::string origin);
  static CaseOverride integer(std::string table, std::string key, long long v, std::string origin);
  static CaseOverride numbers(std::string table, std::string key, std::span<const double> v,
                              std::string origin);
  static CaseOverride string(std::string table, std::string key, const std::string& v,
                             std::string origin);
  static CaseOverride boolean(std::string table, std::string key, bool v, std::string origin);
};

}  // namespace hymesh
