#include "hymesh/case_override.hpp"

#include <fmt/format.h>
#include <utility>

namespace hymesh {

namespace {
// fmt's shortest form reads back as the same double ("inf" and "nan" are TOML too).
std::string toml_number(double v) {
  std::string s = fmt::format("{}", v);
  if (s == "-nan") s = "nan";
  return s;
}
}  // namespace

CaseOverride CaseOverride::number(std::string table, std::string key, double v, std::string origin) {
  return {std::move(table), std::move(key), toml_number(v), std::move(origin)};
}

CaseOverride CaseOverride::integer(std::string table, std::string key, long long v,
                                   std::string origin) {
  return {std::move(table), std::move(key), fmt::format("{}", v), std::move(origin)};
}

CaseOverride CaseOverride::numbers(std::string table, std::string key, std::span<const double> v,
                                   std::string origin) {
  std::string text = "[";
  for (std::size_t i = 0; i < v.size(); ++i) text += (i ? ", " : "") + toml_number(v[i]);
  return {std::move(table), std::move(key), text + "]", std::move(origin)};
}

CaseOverride CaseOverride::string(std::string table, std::string key, const std::string& v,
                                  std::string origin) {
  std::string text = "\"";
  for (const char ch : v) {
    if (ch == '"' || ch == '\\') text += '\\';
    if (static_cast<unsigned char>(ch) < 0x20) text += fmt::format("\\u{:04x}", static_cast<int>(ch));
    else text += ch;
  }
  return {std::move(table), std::move(key), text + "\"", std::move(origin)};
}

CaseOverride CaseOverride::boolean(std::string table, std::string key, bool v, std::string origin) {
  return {std::move(table), std::move(key), v ? "true" : "false", std::move(origin)};
}

}  // namespace hymesh
