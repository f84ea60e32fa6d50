#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hymesh/error.hpp"
#include "io/io_common.hpp"
#include "io_test_support.hpp"

using namespace hymesh;
using namespace hymesh::io_detail;
using test::TempDir;

namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

// Lines are numbered as in the file, blank and comment-only lines are skipped, comments and
// surrounding blanks (CR of CRLF files included) are cut, tokens split on any blank.
TEST(IoCommon, TextReaderSkipsCommentsAndKeepsLineNumbers) {
  const TempDir d;
  const auto p = d.write("m.su2", "% header\r\n\r\nNDIME= 2 \r\n  1\t2  3 % trailing\n%\n   \nlast");
  TextReader in(p, '%');
  ASSERT_TRUE(in.next_line());
  EXPECT_EQ(in.line(), 3);
  EXPECT_EQ(in.text(), "NDIME= 2");
  ASSERT_TRUE(in.next_line());
  EXPECT_EQ(in.line(), 4);
  EXPECT_EQ(in.tokens(), (std::vector<std::string_view>{"1", "2", "3"}));
  EXPECT_EQ(in.where(), p.string() + ":4");
  ASSERT_TRUE(in.next_line());
  EXPECT_EQ(in.line(), 7);
  EXPECT_EQ(in.text(), "last");
  EXPECT_FALSE(in.next_line());
  EXPECT_EQ(in.line(), 7);
  EXPECT_TRUE(in.tokens().empty());
}

TEST(IoCommon, WithoutCommentCharacterEverythingIsText) {
  const TempDir d;
  TextReader in(d.write("m.msh", "$Nodes % not a comment\n"), '\0');
  ASSERT_TRUE(in.next_line());
  EXPECT_EQ(in.text(), "$Nodes % not a comment");
}

TEST(IoCommon, BinaryDataAndTruncationNameTheLine) {
  const TempDir d;
  TextReader bin(d.write("b.su2", std::string("ok\nab\0cd\n", 9)), '%');
  ASSERT_TRUE(bin.next_line());
  const std::string m = message_of([&] { bin.next_line(); });
  EXPECT_NE(m.find(":2: binary data"), std::string::npos) << m;
  TextReader cut(d.write("c.su2", "NELEM= 3\n"), '%');
  ASSERT_TRUE(cut.next_line());
  EXPECT_FALSE(cut.next_line());
  const std::string t = message_of([&] { cut.fail_truncated("3 elements"); });
  EXPECT_NE(t.find(":2: unexpected end of file: 3 elements"), std::string::npos) << t;
}

TEST(IoCommon, NumbersParseOrNameTheLineAndTheToken) {
  const TempDir d;
  TextReader in(d.write("n.su2", "x\n"), '%');
  ASSERT_TRUE(in.next_line());
  EXPECT_EQ(parse_int<int>(in, "+42", "node id"), 42);
  EXPECT_EQ(parse_int<std::int64_t>(in, "-9000000000", "node id"), -9000000000LL);
  EXPECT_DOUBLE_EQ(parse_real(in, "-1.5e-3", "x"), -1.5e-3);
  EXPECT_DOUBLE_EQ(parse_real(in, "+2", "x"), 2.0);
  const auto fails = [&](const std::function<void()>& f, const std::string& text) {
    const std::string m = message_of(f);
    EXPECT_NE(m.find(":1: "), std::string::npos) << m;
    EXPECT_NE(m.find(text), std::string::npos) << m;
  };
  fails([&] { parse_int<int>(in, "12a", "node id"); }, "node id: expected an integer, found '12a'");
  fails([&] { parse_int<int>(in, "", "node id"); }, "expected an integer");
  fails([&] { parse_int<int>(in, "+", "node id"); }, "expected an integer");
  fails([&] { parse_int<int>(in, "99999999999", "node id"); }, "out of range");
  fails([&] { parse_real(in, "1.0.0", "x"); }, "x: expected a number, found '1.0.0'");
  fails([&] { parse_real(in, "1e999", "x"); }, "out of the range of a double");
  fails([&] { parse_real(in, "nan", "x"); }, "not a finite number");
  fails([&] { parse_real(in, "inf", "x"); }, "not a finite number");
}

TEST(IoCommon, TrimAndSplitOnBlanks) {
  EXPECT_EQ(trim(" \t a b \r\f"), "a b");
  EXPECT_EQ(trim("   "), "");
  std::vector<std::string_view> out{"stale"};
  split_blanks("\tone  two\vthree ", out);
  EXPECT_EQ(out, (std::vector<std::string_view>{"one", "two", "three"}));
  split_blanks("", out);
  EXPECT_TRUE(out.empty());
}

TEST(IoCommon, ReadWholeFileRefusesFoldersAndMissingFiles) {
  const TempDir d;
  EXPECT_EQ(read_whole_file(d.write("a.msh", std::string(100000, 'x'))).size(), 100000u);
  EXPECT_NE(message_of([&] { read_whole_file(d.path()); }).find("is a directory"), std::string::npos);
  EXPECT_NE(message_of([&] { read_whole_file(d / "none.msh"); }).find("cannot open for reading"),
            std::string::npos);
}

// Boundary edges given backwards turn to run like their cell's counter-clockwise side; an edge
// that is no cell's side is an error naming its file line.
TEST(IoCommon, BoundaryEdgesTurnToRunWithTheirCell) {
  Mesh m = test::mixed_mesh().mesh;
  const std::vector<BoundaryEdge> good = m.boundary;
  for (BoundaryEdge& e : m.boundary) std::swap(e.a, e.b);
  std::vector<long> lines;
  for (std::size_t k = 0; k < m.boundary.size(); ++k) lines.push_back(100 + static_cast<long>(k));
  orient_boundary_by_cells(m, lines, "m.su2");
  ASSERT_EQ(m.boundary.size(), good.size());
  for (std::size_t k = 0; k < good.size(); ++k) {
    EXPECT_EQ(m.boundary[k].a, good[k].a) << k;
    EXPECT_EQ(m.boundary[k].b, good[k].b) << k;
    EXPECT_EQ(m.boundary[k].marker, good[k].marker) << k;
  }
  m.add_boundary_edge(0, 12, 0);  // a diagonal across the mesh
  lines.push_back(777);
  const std::string msg = message_of([&] { orient_boundary_by_cells(m, lines, "m.su2"); });
  EXPECT_NE(msg.find("m.su2:777: boundary edge 0-12 of marker 'wall' is not a side of any cell"),
            std::string::npos)
      << msg;
}

TEST(IoCommon, TextFormatsRefuseWhatTheyCannotCarry) {
  const auto refused = [](const MeshData& d) { return message_of([&] { check_writable(d, "out.su2"); }); };
  EXPECT_EQ(refused(test::mixed_mesh()), "no error");
  MeshData unmarked = test::mixed_mesh();
  unmarked.mesh.boundary[2].marker = kNoMarker;
  EXPECT_NE(refused(unmarked).find("out.su2: refusing to write: boundary edge 2"), std::string::npos);
  for (const char* name : {"", "far field", "a%b", "a=b", "a\"b"}) {
    MeshData bad = test::mixed_mesh();
    bad.mesh.markers[1] = name;
    EXPECT_NE(refused(bad).find("marker name"), std::string::npos) << name;
  }
  MeshData field = test::mixed_mesh();
  field.fields[0].name = "rho\nline";
  EXPECT_NE(refused(field).find("field name"), std::string::npos);
  // The structure checks come first (io_writer_common.hpp).
  MeshData empty;
  EXPECT_NE(refused(empty).find("no points"), std::string::npos);
}
