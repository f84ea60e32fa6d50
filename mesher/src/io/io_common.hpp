#pragma once
// Plumbing shared by the text mesh readers and writers (SU2, Gmsh): a whole-file line reader that
// knows its line numbers, number parsing that names file:line on failure, the orientation repair
// applied to meshes from elsewhere, the checks that refuse a broken mesh before any byte is
// written, and a chunked output buffer. Internal to the mesher library (not installed).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "hymesh/mesh.hpp"

namespace hymesh::io_detail {

// The whole file in memory, walked line by line. Reading everything at once and scanning with
// memchr keeps a 10^6-cell mesh to a few hundred milliseconds; a stream read per token does not.
class TextReader {
public:
  // `comment` starts a comment running to the end of the line ('\0' for none).
  TextReader(const std::filesystem::path& path, char comment);

  const std::string& file() const { return file_; }
  bool empty() const { return text_.empty(); }
  // Moves to the next line that has something other than blanks and comments; false at the end
  // of the file (the line number then stays on the last line read, for "truncated" messages).
  bool next_line();
  long line() const { return line_; }
  // The current line without its comment and surrounding blanks.
  std::string_view text() const { return current_; }
  // The current line split on blanks (valid until the next call of next_line).
  const std::vector<std::string_view>& tokens();

  // Bytes after the current line (none after a last line without a newline, which next_line
  // steps past as if it had one).
  std::size_t bytes_left() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }

  std::string where() const { return file_line(file_, line_); }
  std::string where(long line) const { return file_line(file_, line); }
  [[noreturn]] void fail(const std::string& what) const { throw InputError(where(), what); }
  // For a section that ended early: names the last line and what was still expected.
  [[noreturn]] void fail_truncated(const std::string& expected) const {
    throw InputError(where(line_ + 1), "unexpected end of file: " + expected);
  }

private:
  std::string file_;
  std::string text_;
  std::size_t pos_ = 0;
  long line_ = 0;
  char comment_;
  std::string_view current_;
  std::vector<std::string_view> tokens_;
  bool tokenized_ = false;
};

// How many of the `count` entries a section header announces to reserve room for: no more than
// the rest of the file has lines (each entry takes at least one, a character and its newline), so
// that a count a file makes up costs no memory before the entries it announces are read.
inline std::size_t reserve_count(const TextReader& in, long count) {
  return std::min(static_cast<std::size_t>(count), in.bytes_left() / 2 + 1);
}

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
std::string_view trim(std::string_view s);
void split_blanks(std::string_view s, std::vector<std::string_view>& out);

// An integer token, or InputError naming the reader's current line and `what` the token is.
template <class T>
T parse_int(const TextReader& in, std::string_view token, std::string_view what) {
  static_assert(std::is_integral_v<T>);
  T value{};
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range)
    in.fail(fmt::format("{} '{}' is out of range", what, token));
  if (ec != std::errc() || ptr != last || first == last)
    in.fail(fmt::format("{}: expected an integer, found '{}'", what, token));
  return value;
}

// A finite real token (NaN and infinity are refused: a mesh coordinate is never either).
double parse_real(const TextReader& in, std::string_view token, std::string_view what);

// Reads a whole file into memory; InputError when it cannot be opened or read.
std::string read_whole_file(const std::filesystem::path& path);

// Output assembled in memory and handed to the stream in large chunks.
class ChunkedWriter {
public:
  explicit ChunkedWriter(std::ostream& os) : os_(os) {}
  ~ChunkedWriter() = default;
  ChunkedWriter(const ChunkedWriter&) = delete;
  ChunkedWriter& operator=(const ChunkedWriter&) = delete;

  template <class... Args>
  void print(fmt::format_string<Args...> f, Args&&... args) {
    fmt::format_to(std::back_inserter(buf_), f, std::forward<Args>(args)...);
    if (buf_.size() > (1u << 20)) flush();
  }
  void flush() {
    os_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

private:
  std::ostream& os_;
  fmt::memory_buffer buf_;
};

// Boundary edges read from a file carry no reliable direction: turns each so that it runs like the
// counter-clockwise edge of the cell that uses it (domain on its left). `edge_lines[k]` is the file
// line of boundary edge k, for the InputError when an edge is not a side of any cell.
void orient_boundary_by_cells(Mesh& mesh, std::span<const long> edge_lines, const std::string& file);

// Refuses (InputError naming `path` and the first offending cell, edge or point) what no file
// should hold (check_structure of io_writer_common.hpp) and, beyond that, what the text formats cannot
// carry: boundary edges without a marker, marker names that are empty or have blanks, quotes, '%'
// or '=', field names with quotes or line breaks. Called before any file is created.
void check_writable(const MeshData& data, const std::filesystem::path& path);

}  // namespace hymesh::io_detail
