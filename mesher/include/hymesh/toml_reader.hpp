#pragma once
// Checked reading of TOML tables for the case-file readers (case_file, the solver's [flow], the
// loop's [adapt]): every error names file:line of the offending node. Include only from sources
// that link toml++ (the mesher, solver and adapt libraries do, privately).
#include <cmath>
#include <fmt/format.h>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <toml++/toml.h>

#include "hymesh/case_override.hpp"
#include "hymesh/error.hpp"

namespace hymesh {

// The value of a number node (integer or float) as a double; NaN for any other node. toml++'s
// value<double>() is empty for an integer no double holds exactly (11111111114444446, which
// fuzz_case found making the readers throw std::bad_optional_access); such an integer is rounded
// to the nearest double, as a float written with that many digits would be.
inline double number_value(const toml::node& n) {
  if (const toml::value<std::int64_t>* i = n.as_integer()) return static_cast<double>(i->get());
  if (const toml::value<double>* f = n.as_floating_point()) return f->get();
  return std::numeric_limits<double>::quiet_NaN();
}

struct TomlReader {
  std::string file;

  std::string at(const toml::node& n) const {
    // A value put in from outside the file (apply_overrides) is named by where it came from.
    const auto& origin = n.source().path;
    if (origin && !origin->empty() && *origin != file) return *origin;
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
    const double v = number_value(*n);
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

// Each override's value replaces (or adds) its key in `root`, tables created as needed. Its
// nodes keep the override's origin as their source, so TomlReader::at names the option.
inline void apply_overrides(toml::table& root, std::span<const CaseOverride> overrides) {
  for (const CaseOverride& o : overrides) {
    toml::table parsed;
    try {
      parsed = toml::parse(o.key + " = " + o.value, o.origin);
    } catch (const toml::parse_error& e) {
      throw InputError(o.origin, fmt::format("'{}' is not a value for '{}': {}", o.value, o.key,
                                             e.description()));
    }
    toml::table* t = &root;
    std::string_view rest = o.table;
    while (!rest.empty()) {
      const std::size_t dot = rest.find('.');
      const std::string part(rest.substr(0, dot));
      rest = dot == std::string_view::npos ? std::string_view{} : rest.substr(dot + 1);
      if (!t->contains(part)) t->insert(part, toml::table{});
      t = (*t)[part].as_table();
      if (!t) throw InputError(o.origin, fmt::format("'{}' in the case file is not a table", part));
    }
    parsed.get(o.key)->visit([&](auto&& v) { t->insert_or_assign(o.key, std::move(v)); });
  }
}

}  // namespace hymesh
