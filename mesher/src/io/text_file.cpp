#include "hymesh/text_file.hpp"

#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "hymesh/error.hpp"

namespace hymesh {

std::string read_text_file(const std::filesystem::path& file, std::string_view what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), fmt::format("cannot open the {}", what));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace hymesh
