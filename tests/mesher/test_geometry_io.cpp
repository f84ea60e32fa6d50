#include <gtest/gtest.h>

#include <string>

#include "hymesh/error.hpp"
#include "hymesh/geometry_io.hpp"

using namespace hymesh;

namespace {
const std::string kCases = std::string(HYMESH_SOURCE_DIR) + "/cases/";

std::string error_of(const std::string& text, const std::string& name = "bad.dat") {
  try {
    parse_loop_file(text, name);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(GeometryIo, NacaBluntPlainFileWithComments) {
  const LoopFile f = read_loop_file(kCases + "naca0012/naca0012_blunt.dat");
  EXPECT_EQ(f.format, LoopFileFormat::plain);
  ASSERT_EQ(f.loops.size(), 1u);
  const RawLoop& l = f.loops[0];
  EXPECT_EQ(l.points.size(), 257u);  // blunt base: first and last differ, both kept
  EXPECT_FALSE(l.closure_marker);
  EXPECT_DOUBLE_EQ(l.points.front().x, 1.0);
  EXPECT_DOUBLE_EQ(l.points.front().y, 0.00126);
  EXPECT_DOUBLE_EQ(l.points.back().y, -0.00126);
  EXPECT_EQ(l.lines.front(), 4);  // three comment lines come first
}

TEST(GeometryIo, Rae2822RepeatedClosingPointIsAMarker) {
  const LoopFile f = read_loop_file(kCases + "rae2822/rae2822.dat");
  ASSERT_EQ(f.loops.size(), 1u);
  EXPECT_TRUE(f.loops[0].closure_marker);
  EXPECT_EQ(f.loops[0].points.size(), 128u);  // 129 lines, the last repeats the first
  EXPECT_NE(f.loops[0].points.back(), f.loops[0].points.front());
}

TEST(GeometryIo, ThirtyPThirtyNElements) {
  EXPECT_EQ(read_loop_file(kCases + "30p30n/30p30n_slat.dat").loops[0].points.size(), 210u);
  EXPECT_EQ(read_loop_file(kCases + "30p30n/30p30n_main.dat").loops[0].points.size(), 510u);
  EXPECT_EQ(read_loop_file(kCases + "30p30n/30p30n_flap.dat").loops[0].points.size(), 290u);
}

TEST(GeometryIo, SeligNameLine) {
  const LoopFile f = parse_loop_file("NACA 0012 test\n1 0\n0.5 0.1\n0 0\n0.5 -0.1\n1 0\n", "s.dat");
  EXPECT_EQ(f.format, LoopFileFormat::selig);
  EXPECT_EQ(f.title, "NACA 0012 test");
  ASSERT_EQ(f.loops[0].points.size(), 4u);
  EXPECT_TRUE(f.loops[0].closure_marker);
  EXPECT_EQ(f.loops[0].lines[0], 2);
}

TEST(GeometryIo, LednicerAssembledInSeligOrder) {
  const std::string text =
      "TEST LEDNICER\n3. 3.\n\n0 0\n0.5 0.1\n1 0\n\n0 0\n0.5 -0.08\n1 0\n";
  const LoopFile f = parse_loop_file(text, "l.dat");
  EXPECT_EQ(f.format, LoopFileFormat::lednicer);
  const auto& p = f.loops[0].points;
  // TE (upper) -> upper -> LE -> lower; the shared LE and the shared sharp TE appear once.
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0], (Vec2{1, 0}));
  EXPECT_EQ(p[1], (Vec2{0.5, 0.1}));
  EXPECT_EQ(p[2], (Vec2{0, 0}));
  EXPECT_EQ(p[3], (Vec2{0.5, -0.08}));
}

TEST(GeometryIo, ThirdColumnNamesTheSegmentStartingThere) {
  const std::string text = "# ramp channel\n0 0 inflow\n0 1 wall\n-1 1\n-1 0 outflow\n";
  const LoopFile f = parse_loop_file(text, "c.dat");
  const auto& n = f.loops[0].segment_names;
  ASSERT_EQ(n.size(), 4u);
  EXPECT_EQ(n[0], "inflow");
  EXPECT_EQ(n[1], "wall");
  EXPECT_EQ(n[2], "wall");  // no name: the previous one continues
  EXPECT_EQ(n[3], "outflow");
}

TEST(GeometryIo, SegmentListChainedIntoLoops) {
  const std::string text = "1 0 1 1\n0 0 1 0 wall\n1 1 0 1\n0 1 0 0\n";
  const LoopFile f = parse_loop_file(text, "seg.dat");
  EXPECT_EQ(f.format, LoopFileFormat::segments);
  ASSERT_EQ(f.loops.size(), 1u);
  EXPECT_EQ(f.loops[0].points.size(), 4u);
  EXPECT_EQ(f.loops[0].segment_names[3], "wall");  // chained from line 1: lines 1, 3, 4, 2
}

TEST(GeometryIo, SegmentListErrorsNameTheLine) {
  // A gap (Figure 3.3(a)).
  EXPECT_NE(error_of("0 0 1 0\n1 0 1 1\n1 1 0 1\n").find("bad.dat:3: the loop is not closed"),
            std::string::npos);
  // One segment reversed (Figure 3.3(b)): it ends where another ends.
  const std::string e = error_of("0 0 1 0\n1 1 1 0\n1 1 0 1\n0 1 0 0\n");
  EXPECT_NE(e.find("bad.dat:2: inconsistent orientation"), std::string::npos) << e;
}

TEST(GeometryIo, BadFilesNameFileAndLine) {
  EXPECT_NE(error_of("").find("bad.dat"), std::string::npos);
  EXPECT_NE(error_of("# only a comment\n").find("no points"), std::string::npos);
  EXPECT_NE(error_of("0 0\n1 0\n1 x\n").find("bad.dat:3:"), std::string::npos);
  EXPECT_NE(error_of("0 0\n1 0 2 3 4 5\n").find("bad.dat:2:"), std::string::npos);
  EXPECT_NE(error_of("0 0\n1 0 7\n0 1\n").find("bad.dat:2: the third column must name"),
            std::string::npos);
  EXPECT_NE(error_of("title\nsecond title\n0 0\n").find("bad.dat:2:"), std::string::npos);
  try {
    read_loop_file("/nonexistent/airfoil.dat");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/airfoil.dat"), std::string::npos);
  }
}

// Two squares separated by a blank line are two loops, each with its own closure marker and the
// file lines of its points; a comment-only line and blank lines before the first point or
// after the last separate nothing.
TEST(GeometryIo, BlankLineSeparatesLoops) {
  const std::string text =
      "\n# two squares\n0 0\n1 0\n# still the first\n1 1\n0 1\n0 0\n\n\n3 0\n4 0 lid\n4 1\n3 1\n\n";
  const LoopFile f = parse_loop_file(text, "two.dat");
  EXPECT_EQ(f.format, LoopFileFormat::plain);
  ASSERT_EQ(f.loops.size(), 2u);
  EXPECT_EQ(f.loops[0].points.size(), 4u);
  EXPECT_TRUE(f.loops[0].closure_marker);
  EXPECT_EQ(f.loops[0].lines, (std::vector<long>{3, 4, 6, 7}));
  ASSERT_EQ(f.loops[1].points.size(), 4u);
  EXPECT_FALSE(f.loops[1].closure_marker);
  EXPECT_EQ(f.loops[1].points[0], (Vec2{3, 0}));
  EXPECT_EQ(f.loops[1].lines.front(), 11);
  // A boundary name holds within its loop only.
  EXPECT_EQ(f.loops[1].segment_names, (std::vector<std::string>{"", "lid", "lid", "lid"}));
  EXPECT_EQ(f.loops[0].segment_names, (std::vector<std::string>(4, "")));
}

// A name line between point lines starts the next loop; the first line is still the file's
// title, and a blank line right after a name separates nothing.
TEST(GeometryIo, NameLinesSeparateLoops) {
  const std::string text = "main element\n0 0\n1 0\n1 1\nflap\n\n2 0\n3 0\n3 1\nslat 2\n-1 0\n-0.5 0\n-0.5 1\n";
  const LoopFile f = parse_loop_file(text, "three.dat");
  EXPECT_EQ(f.format, LoopFileFormat::selig);
  EXPECT_EQ(f.title, "main element");
  ASSERT_EQ(f.loops.size(), 3u);
  for (const RawLoop& l : f.loops) EXPECT_EQ(l.points.size(), 3u);
  EXPECT_EQ(f.loops[1].lines.front(), 7);
  EXPECT_EQ(f.loops[2].points.front(), (Vec2{-1, 0}));
}

// One loop stays one loop: the shipped single-loop files and a Lednicer file, whose blank lines
// separate its surfaces, not loops.
TEST(GeometryIo, SingleLoopFilesStayOneLoop) {
  for (const char* name : {"naca0012/naca0012_blunt.dat", "rae2822/rae2822.dat", "ramp30/channel.dat",
                           "30p30n/30p30n_main.dat"})
    EXPECT_EQ(read_loop_file(kCases + name).loops.size(), 1u) << name;
  EXPECT_EQ(parse_loop_file("TEST\n3. 3.\n\n0 0\n0.5 0.1\n1 0\n\n0 0\n0.5 -0.08\n1 0\n", "l.dat").loops.size(), 1u);
}

// The errors of a several-loop file name the file and the line: a bad point in the second loop,
// a name line with no points after it (followed by another name, or at the end of the file).
TEST(GeometryIo, SeveralLoopErrorsNameFileAndLine) {
  std::string e = error_of("0 0\n1 0\n0 1\n\n5 5\n6 x\n5 6\n");
  EXPECT_NE(e.find("bad.dat:6: 'x' is not a number"), std::string::npos) << e;
  e = error_of("0 0\n1 0\n0 1\nflap\nslat\n5 5\n6 5\n5 6\n");
  EXPECT_NE(e.find("bad.dat:5: expected 'x y' after the loop name 'flap' of line 4"), std::string::npos) << e;
  e = error_of("0 0\n1 0\n0 1\nflap\n");
  EXPECT_NE(e.find("bad.dat:4: the loop named 'flap' has no points"), std::string::npos) << e;
}

// A coordinate that is not finite is refused where it is written, naming the token as written
// (NaN, inf and numbers beyond double's range all parse, as from_chars reads them).
TEST(GeometryIo, NonFiniteCoordinateNamesLineAndToken) {
  const std::string e = error_of("0 0\n1 0\nnan 1\n0 1\n");
  EXPECT_NE(e.find("bad.dat:3: coordinate 1 of the line, 'nan', is not a finite number"), std::string::npos) << e;
  const std::string f = error_of("0 0\n1 0\n1 -inf\n0 1\n");
  EXPECT_NE(f.find("bad.dat:3: coordinate 2 of the line, '-inf'"), std::string::npos) << f;
}
