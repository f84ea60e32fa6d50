// The flow and adaptation TOML readers: any bytes as the text of a flow file, read by each of
// parse_flow_config ([flow] and its boundaries, solver and mesh tables) and parse_adapt_config
// ([adapt]) on its own, as both read the same file.
#include "fuzz_support.hpp"
#include "hymesh/adapt_config.hpp"
#include "hymesh/flow_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(hymesh::fuzz::as_text(data, size));
  const std::filesystem::path file = "fuzz-case/flow.toml";
  hymesh::fuzz::run_reader("flow file", [&] { hymesh::parse_flow_config(text, file); });
  hymesh::fuzz::run_reader("adapt table", [&] { hymesh::parse_adapt_config(text, file.string()); });
  return 0;
}
