#pragma once
// Readers for geometry loop files, as people have them.
//
// One point per line, `#` starts a comment, commas count as spaces:
//  - plain:    `x y` lines. A last point equal to the first is a closure marker, not a segment.
//  - selig:    a name line, then `x y` lines (trailing edge -> upper -> leading edge -> lower ->
//              trailing edge), closure marker as for plain.
//  - lednicer: a name line, a line `N_upper N_lower` (integers, often written "65. 65."), then
//              the upper surface leading -> trailing edge and the lower surface leading -> trailing
//              edge. Assembled into one loop in Selig order; the shared leading-edge point and a
//              shared (sharp) trailing-edge point appear once.
//  - loop with boundary names: `x y name` lines; `name` is the boundary of the segment that
//              STARTS at this point (the closing segment starts at the last point). Lines without
//              a name take the previous segment's name (or the loop's default boundary).
//  - segments: `x0 y0 x1 y1 [name]` lines, each one directed segment, in any order; they are
//              chained into closed loops (chain_segments), which reports gaps and segments whose
//              direction disagrees with their neighbours'.
// Several loops in one point file (plain, selig, boundary names): a blank line, or a name line
// (one that does not start with a number), between two point lines ends one loop and starts the
// next; blank lines before the first point or right after a name line separate nothing, and
// comment-only lines are not blank. A name line with no points after it is an error.
// The format is detected from the content. Errors are InputError naming file:line.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "hymesh/vec2.hpp"

namespace hymesh {

enum class LoopFileFormat { plain, selig, lednicer, segments };
std::string_view loop_file_format_name(LoopFileFormat f);

// One closed loop as read: points (closure marker dropped), the file line of each point, and the
// boundary name of the segment starting at each point ("" where the file named none).
struct RawLoop {
  std::vector<Vec2> points;
  std::vector<long> lines;
  std::vector<std::string> segment_names;
  bool closure_marker = false;  // the file repeated the first point at the end
};

struct LoopFile {
  std::string path;   // as given, for messages
  std::string title;  // the name line, when there is one
  LoopFileFormat format = LoopFileFormat::plain;
  std::vector<RawLoop> loops;  // in file order (segment files: in the order chained)
};

LoopFile read_loop_file(const std::filesystem::path& path);
// The same from text in memory; `path` is only used in messages.
LoopFile parse_loop_file(std::string_view text, const std::string& path);

// A directed segment a -> b read from a segment file, with its file line and boundary name.
struct RawSegment {
  Vec2 a, b;
  long line = 0;
  std::string name;
};
// Chains segments into closed loops by exact endpoint matching. Throws InputError naming
// file:line when a segment's end is not the start of exactly one other segment: a gap (the loop
// is not closed, Figure 3.3(a)), or a segment whose direction is inconsistent with its
// neighbours' (Figure 3.3(b): two segments start, or end, at the same point).
std::vector<RawLoop> chain_segments(const std::vector<RawSegment>& segments,
                                    const std::string& path);

}  // namespace hymesh
