#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"
#include "io_test_support.hpp"

using namespace hymesh;
using test::TempDir;
namespace fs = std::filesystem;

namespace {

std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A writer that has written part of the file when it finds bad input.
void write_partially_then_throw(std::ostream& os) {
  os << "partial";
  throw std::runtime_error("bad input found late");
}

}  // namespace

TEST(AtomicFile, WritesTheFileAndLeavesNoTemporary) {
  const TempDir d;
  write_file_atomically(d / "a.txt", [](std::ostream& os) { os << "hello\n"; });
  EXPECT_EQ(contents(d / "a.txt"), "hello\n");
  EXPECT_EQ(d.num_entries(), 1u);
}

// The writer throws half way: no file under the final name, no temporary left, and an older
// file of that name is kept as it was.
TEST(AtomicFile, AThrowingWriterLeavesNoPartialFile) {
  const TempDir d;
  EXPECT_THROW(write_file_atomically(d / "a.txt", write_partially_then_throw), std::runtime_error);
  EXPECT_EQ(d.num_entries(), 0u);

  write_file_atomically(d / "b.txt", [](std::ostream& os) { os << "old"; });
  EXPECT_THROW(write_file_atomically(d / "b.txt", write_partially_then_throw), std::runtime_error);
  EXPECT_EQ(contents(d / "b.txt"), "old");
  EXPECT_EQ(d.num_entries(), 1u);
}

// A stream that fails (as on a full disk) is an error too, and leaves nothing.
TEST(AtomicFile, AFailedStreamIsAnErrorAndLeavesNothing) {
  const TempDir d;
  EXPECT_THROW(write_file_atomically(d / "a.txt",
                                     [](std::ostream& os) {
                                       os << "x";
                                       os.setstate(std::ios::badbit);
                                     }),
               InputError);
  EXPECT_EQ(d.num_entries(), 0u);
}

TEST(AtomicFile, AnUnwritableFolderIsAnErrorNamingTheFile) {
  const TempDir d;
  const fs::path p = d / "no/such/a.txt";
  try {
    write_file_atomically(p, [](std::ostream& os) { os << "x"; });
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), p.string());
  }
}

// For writers that open files by name: the temporary sits beside the final name, and only
// commit() puts it in place; without commit the destructor removes it.
TEST(AtomicFile, PathCommitsOnlyWhenAsked) {
  const TempDir d;
  {
    AtomicPath out(d / "m.h5");
    EXPECT_EQ(out.final_path(), d / "m.h5");
    EXPECT_EQ(out.temp().parent_path(), d.path());
    EXPECT_NE(out.temp(), out.final_path());
    std::ofstream(out.temp()) << "data";
  }
  EXPECT_EQ(d.num_entries(), 0u);
  {
    AtomicPath out(d / "m.h5");
    std::ofstream(out.temp()) << "data";
    EXPECT_FALSE(fs::exists(d / "m.h5"));
    out.commit();
  }
  EXPECT_EQ(contents(d / "m.h5"), "data");
  EXPECT_EQ(d.num_entries(), 1u);
}

TEST(AtomicFile, CommitWithoutATemporaryIsAnError) {
  const TempDir d;
  AtomicPath out(d / "m.h5");
  EXPECT_THROW(out.commit(), InputError);
  EXPECT_EQ(d.num_entries(), 0u);
}
