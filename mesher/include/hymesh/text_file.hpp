#pragma once
// Whole text files for the readers that parse from a string (case, flow and loop files).
#include <filesystem>
#include <string>
#include <string_view>

namespace hymesh {

// The file's bytes; InputError naming the file ("cannot open the <what>") when it cannot be read.
std::string read_text_file(const std::filesystem::path& file, std::string_view what);

}  // namespace hymesh
