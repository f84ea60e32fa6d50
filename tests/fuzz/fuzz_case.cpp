// The case file reader (parse_case): any bytes as the text of a case.toml. A case that reads is
// then read whole, as `hymesh adapt` reads a case that is one file: its [flow] and [adapt] tables
// and the checks across them (parse_adapt_case). Relative body paths resolve to a folder that
// does not exist, so that no file outside the input is ever read.
#include "fuzz_support.hpp"
#include "hymesh/adapt_case.hpp"
#include "hymesh/case_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(hymesh::fuzz::as_text(data, size));
  const std::filesystem::path file = "fuzz-case/case.toml";
  if (hymesh::fuzz::run_reader("case file", [&] { hymesh::parse_case(text, file); }))
    hymesh::fuzz::run_reader("adaptation case", [&] { hymesh::parse_adapt_case(text, file, text, file, {}); });
  return 0;
}
