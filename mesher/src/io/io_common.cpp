#include "io_common.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <unordered_map>

#include "hymesh/io.hpp"
#include "io_writer_common.hpp"
#include "core/edge_key.hpp"

namespace hymesh::io_detail {

std::string read_whole_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(name, "is a directory, not a mesh file");
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Closer> f(std::fopen(name.c_str(), "rb"));
  if (!f) throw InputError(name, fmt::format("cannot open for reading: {}", std::strerror(errno)));
  // One allocation of the file's size and one read; the loop only runs on for files that grow
  // while being read (or report no size, as pipes do).
  std::string text;
  const auto size = std::filesystem::file_size(path, ec);
  text.resize(ec ? std::size_t{1} << 16 : static_cast<std::size_t>(size) + 1);
  std::size_t used = 0;
  for (;;) {
    used += std::fread(text.data() + used, 1, text.size() - used, f.get());
    if (used < text.size()) break;
    text.resize(2 * text.size());
  }
  if (std::ferror(f.get())) throw InputError(name, "read error");
  text.resize(used);
  return text;
}

TextReader::TextReader(const std::filesystem::path& path, char comment)
    : file_(path.string()), text_(read_whole_file(path)), comment_(comment) {}

std::string_view trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && is_blank(s[b])) ++b;
  while (e > b && is_blank(s[e - 1])) --e;
  return s.substr(b, e - b);
}

void split_blanks(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  const std::size_t n = s.size();
  while (i < n) {
    while (i < n && is_blank(s[i])) ++i;
    const std::size_t start = i;
    while (i < n && !is_blank(s[i])) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
}

bool TextReader::next_line() {
  while (pos_ < text_.size()) {
    const char* begin = text_.data() + pos_;
    const void* nl = std::memchr(begin, '\n', text_.size() - pos_);
    const std::size_t len =
        nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : text_.size() - pos_;
    pos_ += len + 1;
    ++line_;
    std::string_view s(begin, len);
    if (comment_ != '\0') {
      const auto c = s.find(comment_);
      if (c != std::string_view::npos) s = s.substr(0, c);
    }
    s = trim(s);
    if (s.empty()) continue;
    if (s.find('\0') != std::string_view::npos) fail("binary data in a text mesh file");
    current_ = s;
    tokenized_ = false;
    return true;
  }
  current_ = {};
  tokens_.clear();
  tokenized_ = true;
  return false;
}

const std::vector<std::string_view>& TextReader::tokens() {
  if (!tokenized_) {
    split_blanks(current_, tokens_);
    tokenized_ = true;
  }
  return tokens_;
}

double parse_real(const TextReader& in, std::string_view token, std::string_view what) {
  double value = 0.0;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range)
    in.fail(fmt::format("{} '{}' is out of the range of a double", what, token));
  if (ec != std::errc() || ptr != last || first == last)
    in.fail(fmt::format("{}: expected a number, found '{}'", what, token));
  if (!std::isfinite(value)) in.fail(fmt::format("{} is '{}', not a finite number", what, token));
  return value;
}

namespace {

using detail::undirected_key;

bool name_is_plain(std::string_view s) {
  if (s.empty()) return false;
  for (char ch : s)
    if (is_blank(ch) || ch == '\n' || ch == '"' || ch == '%' || ch == '=' || ch == '\0') return false;
  return true;
}

}  // namespace

void orient_boundary_by_cells(Mesh& mesh, std::span<const long> edge_lines, const std::string& file) {
  const std::size_t ne = mesh.boundary.size();
  // Boundary edges are few (about the square root of the cells): hash them, then sweep the cells.
  std::unordered_map<std::uint64_t, Index> first_edge;
  first_edge.reserve(2 * ne + 1);
  std::vector<Index> next_same(ne, -1);
  for (std::size_t k = 0; k < ne; ++k) {
    const auto [it, inserted] =
        first_edge.try_emplace(undirected_key(mesh.boundary[k].a, mesh.boundary[k].b), static_cast<Index>(k));
    if (!inserted) {
      next_same[k] = it->second;
      it->second = static_cast<Index>(k);
    }
  }
  std::vector<char> matched(ne, 0);
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    const auto nodes = mesh.cell(c);
    const std::size_t n = nodes.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Index a = nodes[i], b = nodes[(i + 1) % n];
      const auto it = first_edge.find(undirected_key(a, b));
      if (it == first_edge.end()) continue;
      for (Index k = it->second; k != -1; k = next_same[k]) {
        if (matched[k]) continue;  // an interior marker edge: the first cell decides
        matched[k] = 1;
        mesh.boundary[k].a = a;
        mesh.boundary[k].b = b;
      }
    }
  }
  for (std::size_t k = 0; k < ne; ++k) {
    if (matched[k]) continue;
    const auto& e = mesh.boundary[k];
    const std::string marker = e.marker >= 0 && e.marker < static_cast<int>(mesh.markers.size())
                                   ? mesh.markers[e.marker]
                                   : std::string("?");
    throw InputError(file_line(file, k < edge_lines.size() ? edge_lines[k] : 0),
                     fmt::format("boundary edge {}-{} of marker '{}' is not a side of any cell", e.a,
                                 e.b, marker));
  }
}

void check_writable(const MeshData& data, const std::filesystem::path& path) {
  const std::string where = path.string();
  check_structure(data, where);
  const Mesh& m = data.mesh;
  auto refuse = [&](const std::string& what) { throw InputError(where, "refusing to write: " + what); };
  for (std::size_t k = 0; k < m.boundary.size(); ++k)
    if (m.boundary[k].marker == kNoMarker)
      refuse(fmt::format("boundary edge {} ({}-{}) has no marker, and the format stores boundary "
                         "edges only as members of a named marker",
                         k, m.boundary[k].a, m.boundary[k].b));
  for (const auto& name : m.markers)
    if (!name_is_plain(name))
      refuse(fmt::format("marker name '{}' is empty or has blanks or one of \" % =", name));
  for (const auto& f : data.fields)
    if (f.name.find_first_of("\"\n") != std::string::npos)
      refuse(fmt::format("field name '{}' has a quote or line break", f.name));
}

}  // namespace hymesh::io_detail
