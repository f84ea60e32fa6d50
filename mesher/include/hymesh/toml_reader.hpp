#pragma once
// Checked reading of TOML tables for the case-file readers (case_file, the solver's [flow], the
// loop's [adapt]): every error names file:line of the offending node. Include only from sources
// that link toml++ (the mesher, solver and adapt libraries do, privately).
#include <cmath>
#include <fmt/format.h>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <toml++/toml.h>

#include "hymesh/error.hpp"

namespace hymesh {

struct TomlReader {
  std::string file;

  std::string at(const toml::node& n) const {
    return file_line(file, static_cast<long>(n.source().begin.line));
  }

  // Every key of `t` must be one of `keys`; the error lists them.
  void allow(const toml::table& t, std::initializer_list<std::string_view> keys,
             std::string_view section) const {
    for (auto&& [k, v] : t) {
      bool known = false;
      for (const std::string_view a : keys) known = known || k.str() == a;
      if (!known) {
        std::string list;
        for (const std::string_view a : keys) list += fmt::format("{}{}", list.empty() ? "" : ", ", a);
        throw InputError(at(v), fmt::format("unknown key '{}' in {} (known: {})", k.str(),
                                            section, list));
      }
    }
  }

  std::optional<double> number(const toml::table& t, std::string_view key) const {
    const toml::node* n = t.get(key);
    if (!n) return std::nullopt;
    if (!n->is_number()) throw InputError(at(*n), fmt::format("'{}' must be a number", key));
    const double v = n->value<double>().value();
    if (!std::isfinite(v)) throw InputError(at(*n), fmt::format("'{}' must be finite", key));
    return v;
  }
  double number(const toml::table& t, std::string_view key, double fallback) const {
    return number(t, key).value_or(fallback);
  }
  double positive(const toml::table& t, std::string_view key, double fallback) const {
    const double v = number(t, key, fallback);
    if (!(v > 0.0))
      throw InputError(at(*t.get(key)), fmt::format("'{}' must be positive, got {}", key, v));
    return v;
  }
  bool boolean(const toml::table& t, std::string_view key, bool fallback) const {
    const toml::node* n = t.get(key);
    if (!n) return fallback;
    if (!n->is_boolean()) throw InputError(at(*n), fmt::format("'{}' must be true or false", key));
    return n->value<bool>().value();
  }
};

}  // namespace hymesh
