#include "hymesh/geometry_io.hpp"

#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <utility>

#include "hymesh/error.hpp"
#include "hymesh/text_file.hpp"

namespace hymesh {

std::string_view loop_file_format_name(LoopFileFormat f) {
  switch (f) {
    case LoopFileFormat::plain: return "plain";
    case LoopFileFormat::selig: return "selig";
    case LoopFileFormat::lednicer: return "lednicer";
    case LoopFileFormat::segments: return "segments";
  }
  return "unknown";
}

namespace {

struct Line {
  long number = 0;
  std::vector<std::string_view> tokens;
  std::string_view text;
  bool after_blank = false;  // a blank line (not a comment) comes between it and the previous one
};

bool parse_number(std::string_view s, double& v) {
  // from_chars rejects a leading '+', which some coordinate files have.
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  return r.ec == std::errc() && r.ptr == end;
}

std::vector<Line> split_lines(std::string_view text) {
  std::vector<Line> out;
  long number = 0;
  std::size_t pos = 0;
  bool blank = false;
  while (pos <= text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view line = text.substr(pos, eol - pos);
    ++number;
    pos = eol + 1;
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) blank = true;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    Line l;
    l.number = number;
    std::size_t k = 0;
    while (k < line.size()) {
      while (k < line.size() && (line[k] == ' ' || line[k] == '\t' || line[k] == '\r' ||
                                 line[k] == ','))
        ++k;
      std::size_t e = k;
      while (e < line.size() && !(line[e] == ' ' || line[e] == '\t' || line[e] == '\r' ||
                                  line[e] == ','))
        ++e;
      if (e > k) l.tokens.push_back(line.substr(k, e - k));
      k = e;
    }
    if (!l.tokens.empty()) {
      l.text = line;
      l.after_blank = blank;
      blank = false;
      out.push_back(std::move(l));
    }
    if (eol == text.size()) break;
  }
  return out;
}

bool all_numbers(const Line& l, std::size_t count) {
  double v;
  if (l.tokens.size() < count) return false;
  for (std::size_t k = 0; k < count; ++k)
    if (!parse_number(l.tokens[k], v)) return false;
  return true;
}

double number_at(const Line& l, std::size_t k, const std::string& path) {
  double v = 0.0;
  if (!parse_number(l.tokens[k], v))
    throw InputError(file_line(path, l.number),
                     fmt::format("'{}' is not a number (expected 'x y [boundary]')", l.tokens[k]));
  // Here, as written: placed (scaled, rotated), a NaN x would make y NaN too.
  if (!std::isfinite(v))
    throw InputError(file_line(path, l.number),
                     fmt::format("coordinate {} of the line, '{}', is not a finite number", k + 1, l.tokens[k]));
  return v;
}

bool is_count(double v) { return v >= 2.0 && v < 1e9 && v == std::floor(v); }

void drop_closure_marker(RawLoop& loop) {
  if (loop.points.size() > 1 && loop.points.front() == loop.points.back()) {
    loop.points.pop_back();
    loop.lines.pop_back();
    loop.segment_names.pop_back();
    loop.closure_marker = true;
  }
}

// `x y [name]` point lines into one loop.
RawLoop read_points(const std::vector<Line>& lines, std::size_t first, std::size_t last,
                    const std::string& path) {
  RawLoop loop;
  std::string current;
  for (std::size_t k = first; k < last; ++k) {
    const Line& l = lines[k];
    if (l.tokens.size() < 2 || l.tokens.size() > 3)
      throw InputError(file_line(path, l.number),
                       fmt::format("expected 'x y' or 'x y boundary', got '{}'", l.text));
    const double x = number_at(l, 0, path), y = number_at(l, 1, path);
    if (l.tokens.size() == 3) {
      double v;
      if (parse_number(l.tokens[2], v))
        throw InputError(file_line(path, l.number),
                         fmt::format("the third column must name a boundary, got the number '{}'",
                                     l.tokens[2]));
      current = std::string(l.tokens[2]);
    }
    loop.points.push_back({x, y});
    loop.lines.push_back(l.number);
    loop.segment_names.push_back(current);
  }
  return loop;
}

bool is_name_line(const Line& l) {
  double v;
  return !parse_number(l.tokens[0], v);
}

// The point lines from `first` on as loops: a blank line, or a name line (one not starting with
// a number), ends one loop and starts the next. A name line with no point line after it is an
// error naming it; `title_line` is the file's first line when it names the first loop.
std::vector<RawLoop> read_point_loops(const std::vector<Line>& lines, std::size_t first, const Line* title_line,
                                      const std::string& path) {
  std::vector<RawLoop> loops;
  const Line* name = title_line;  // the name line of the loop being read, if any
  std::size_t start = first;
  auto close = [&](std::size_t end) {
    if (start == end) {
      if (name && end < lines.size())
        throw InputError(file_line(path, lines[end].number),
                         fmt::format("expected 'x y' after the loop name '{}' of line {}, got '{}'", name->text,
                                     name->number, lines[end].text));
      if (name)
        throw InputError(file_line(path, name->number),
                         fmt::format("the loop named '{}' has no points after it", name->text));
      return;
    }
    RawLoop loop = read_points(lines, start, end, path);
    drop_closure_marker(loop);
    loops.push_back(std::move(loop));
  };
  for (std::size_t k = first; k < lines.size(); ++k) {
    const Line& l = lines[k];
    if (is_name_line(l)) {
      close(k);
      name = &l;
      start = k + 1;
    } else if (l.after_blank && k > start) {
      close(k);
      name = nullptr;
      start = k;
    }
  }
  close(lines.size());
  return loops;
}

}  // namespace

std::vector<RawLoop> chain_segments(const std::vector<RawSegment>& segments,
                                    const std::string& path) {
  auto key = [](Vec2 p) { return std::pair<double, double>(p.x, p.y); };
  std::map<std::pair<double, double>, std::size_t> starts, ends;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const RawSegment& seg = segments[s];
    if (seg.a == seg.b)
      throw InputError(file_line(path, seg.line), "zero-length segment (both ends are equal)");
    if (auto [it, fresh] = starts.emplace(key(seg.a), s); !fresh)
      throw InputError(file_line(path, seg.line),
                       fmt::format("inconsistent orientation: this segment starts at ({}, {}) "
                                   "where the segment of line {} also starts; one of them runs "
                                   "the wrong way",
                                   seg.a.x, seg.a.y, segments[it->second].line));
    if (auto [it, fresh] = ends.emplace(key(seg.b), s); !fresh)
      throw InputError(file_line(path, seg.line),
                       fmt::format("inconsistent orientation: this segment ends at ({}, {}) where "
                                   "the segment of line {} also ends; one of them runs the "
                                   "wrong way",
                                   seg.b.x, seg.b.y, segments[it->second].line));
  }
  for (const RawSegment& seg : segments)
    if (!starts.count(key(seg.b)))
      throw InputError(file_line(path, seg.line),
                       fmt::format("the loop is not closed: no segment starts at this segment's "
                                   "end ({}, {})",
                                   seg.b.x, seg.b.y));
  std::vector<RawLoop> loops;
  std::vector<bool> used(segments.size(), false);
  for (std::size_t s0 = 0; s0 < segments.size(); ++s0) {
    if (used[s0]) continue;
    RawLoop loop;
    std::size_t s = s0;
    while (!used[s]) {
      used[s] = true;
      loop.points.push_back(segments[s].a);
      loop.lines.push_back(segments[s].line);
      loop.segment_names.push_back(segments[s].name);
      s = starts.at(key(segments[s].b));
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

LoopFile parse_loop_file(std::string_view text, const std::string& path) {
  const std::vector<Line> lines = split_lines(text);
  LoopFile file;
  file.path = path;
  if (lines.empty()) throw InputError(file_line(path, 0), "no points in the file");
  std::size_t first = 0;
  if (!all_numbers(lines[0], 2)) {
    file.title = std::string(lines[0].text);
    first = 1;
  }
  // A title followed by two integer counts that add up to the remaining point lines is Lednicer.
  if (first == 1 && lines.size() > 1 && lines[1].tokens.size() == 2 && all_numbers(lines[1], 2)) {
    const double nu = number_at(lines[1], 0, path), nl = number_at(lines[1], 1, path);
    if (is_count(nu) && is_count(nl) &&
        static_cast<std::size_t>(nu + nl) == lines.size() - 2) {
      file.format = LoopFileFormat::lednicer;
      const std::size_t n_upper = static_cast<std::size_t>(nu);
      RawLoop upper = read_points(lines, 2, 2 + n_upper, path);
      RawLoop lower = read_points(lines, 2 + n_upper, lines.size(), path);
      RawLoop loop;
      for (std::size_t k = upper.points.size(); k-- > 0;) {
        loop.points.push_back(upper.points[k]);
        loop.lines.push_back(upper.lines[k]);
        loop.segment_names.push_back("");
      }
      const std::size_t skip = lower.points.front() == upper.points.front() ? 1 : 0;
      for (std::size_t k = skip; k < lower.points.size(); ++k) {
        loop.points.push_back(lower.points[k]);
        loop.lines.push_back(lower.lines[k]);
        loop.segment_names.push_back("");
      }
      drop_closure_marker(loop);
      file.loops.push_back(std::move(loop));
      return file;
    }
  }
  if (first < lines.size() && lines[first].tokens.size() >= 4 && all_numbers(lines[first], 4)) {
    file.format = LoopFileFormat::segments;
    std::vector<RawSegment> segs;
    for (std::size_t k = first; k < lines.size(); ++k) {
      const Line& l = lines[k];
      if (l.tokens.size() < 4 || l.tokens.size() > 5)
        throw InputError(file_line(path, l.number),
                         fmt::format("expected 'x0 y0 x1 y1 [boundary]', got '{}'", l.text));
      RawSegment s{{number_at(l, 0, path), number_at(l, 1, path)},
                   {number_at(l, 2, path), number_at(l, 3, path)},
                   l.number,
                   l.tokens.size() == 5 ? std::string(l.tokens[4]) : std::string()};
      segs.push_back(std::move(s));
    }
    file.loops = chain_segments(segs, path);
    return file;
  }
  file.format = first == 1 ? LoopFileFormat::selig : LoopFileFormat::plain;
  if (first == lines.size()) throw InputError(file_line(path, 0), "no points in the file");
  file.loops = read_point_loops(lines, first, first == 1 ? &lines[0] : nullptr, path);
  return file;
}

LoopFile read_loop_file(const std::filesystem::path& path) {
  return parse_loop_file(read_text_file(path, "geometry file"), path.string());
}

}  // namespace hymesh
