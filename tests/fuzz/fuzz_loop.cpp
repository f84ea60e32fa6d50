// The geometry loop file reader (plain, Selig, Lednicer, boundary names, segments): any bytes as
// the text of a loop file.
#include "fuzz_support.hpp"
#include "hymesh/geometry_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = hymesh::fuzz::as_text(data, size);
  hymesh::fuzz::run_reader("loop file", [&] { hymesh::parse_loop_file(text, "input.dat"); });
  return 0;
}
