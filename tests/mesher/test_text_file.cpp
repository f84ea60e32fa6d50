#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "hymesh/error.hpp"
#include "hymesh/text_file.hpp"
#include "io_test_support.hpp"

using namespace hymesh;
namespace fs = std::filesystem;

// The bytes as they are: line ends, a NUL and bytes above 127 are not translated.
TEST(TextFile, ReadsEveryByte) {
  const test::TempDir d;
  const std::string bytes = std::string("a = 1\r\nb = \"\xc3\xa9\"\n") + '\0' + "tail";
  const fs::path p = d.write("case.toml", bytes);
  EXPECT_EQ(read_text_file(p, "case file"), bytes);
  std::ofstream(p, std::ios::binary | std::ios::trunc);
  EXPECT_EQ(read_text_file(p, "case file"), "");
}

TEST(TextFile, AMissingFileIsAnErrorNamingItAndWhatItIs) {
  const test::TempDir d;
  const fs::path p = d / "flow.toml";
  try {
    read_text_file(p, "flow file");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), p.string());
    EXPECT_NE(std::string(e.what()).find("cannot open the flow file"), std::string::npos) << e.what();
  }
}
