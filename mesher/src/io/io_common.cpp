#include "io_common.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <unordered_map>

#include "hymesh/io.hpp"
#include "hymesh/predicates.hpp"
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

// +1 counter-clockwise, -1 clockwise, 0 degenerate. For a simple polygon the turn at its
// lexicographically lowest vertex (a vertex of its convex hull) has the polygon's orientation.
int polygon_orientation(const Mesh& mesh, std::span<const Index> nodes) {
  const std::size_t n = nodes.size();
  std::size_t low = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const Vec2 p = mesh.points[nodes[i]], q = mesh.points[nodes[low]];
    if (p.x < q.x || (p.x == q.x && p.y < q.y)) low = i;
  }
  const int turn = orient2d(mesh.points[nodes[(low + n - 1) % n]], mesh.points[nodes[low]],
                            mesh.points[nodes[(low + 1) % n]]);
  if (turn != 0) return turn;
  // Neighbours collinear with the hull vertex only happen in degenerate cells; the signed area
  // is then the best remaining evidence.
  double twice = 0.0;
  const Vec2 o = mesh.points[nodes[0]];
  for (std::size_t i = 1; i + 1 < n; ++i)
    twice += cross(mesh.points[nodes[i]] - o, mesh.points[nodes[i + 1]] - o);
  return twice > 0.0 ? 1 : (twice < 0.0 ? -1 : 0);
}

double min_angle_score(Vec2 a, Vec2 b, Vec2 c) {
  // Only ranks candidate ears; validity was decided exactly before.
  auto angle = [](Vec2 p, Vec2 q, Vec2 r) { return std::atan2(std::abs(cross(q - p, r - p)), dot(q - p, r - p)); };
  return std::min({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

// Triangulates one cell into `out` (triples of node ids). Strictly convex cells fan from their
// first node; any other cell (non-convex, or with flat vertices such as hanging mid-edge nodes,
// where a fan would produce zero-area slivers) is ear-clipped, taking at each step the valid ear
// with the largest minimum angle.
void triangulate_one(const Mesh& mesh, Index c, std::vector<std::array<Index, 3>>& out) {
  const auto nodes = mesh.cell(c);
  const std::size_t n = nodes.size();
  auto P = [&](Index v) { return mesh.points[v]; };
  bool strictly_convex = true;
  for (std::size_t i = 0; i < n && strictly_convex; ++i)
    strictly_convex = orient2d(P(nodes[(i + n - 1) % n]), P(nodes[i]), P(nodes[(i + 1) % n])) > 0;
  if (strictly_convex) {
    for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({nodes[0], nodes[i], nodes[i + 1]});
    return;
  }
  // Ear clipping would happily cut a bow-tie into overlapping triangles: refuse outlines whose
  // sides touch anywhere other than at shared corners, or fold back onto each other.
  auto refuse = [&] {
    throw InputError(fmt::format("cell {}", c),
                     fmt::format("cannot split the {}-node cell into triangles: it is not a simple "
                                 "counter-clockwise polygon",
                                 n));
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = P(nodes[i]), b = P(nodes[(i + 1) % n]), d = P(nodes[(i + 2) % n]);
    if (orient2d(a, b, d) == 0 && dot(b - a, d - b) <= 0) refuse();
    for (std::size_t j = i + 2; j < n; ++j) {
      if ((j + 1) % n == i) continue;  // adjacent through the wrap-around
      if (segments_intersect(a, b, P(nodes[j]), P(nodes[(j + 1) % n]))) refuse();
    }
  }
  std::vector<Index> ring(nodes.begin(), nodes.end());
  while (ring.size() > 3) {
    const std::size_t m = ring.size();
    std::size_t best = m;
    double best_score = -1.0;
    for (std::size_t k = 0; k < m; ++k) {
      const Index a = ring[(k + m - 1) % m], b = ring[k], d = ring[(k + 1) % m];
      if (orient2d(P(a), P(b), P(d)) <= 0) continue;
      bool empty = true;
      for (std::size_t j = 0; j < m && empty; ++j) {
        const Index q = ring[j];
        if (q == a || q == b || q == d) continue;
        empty = !(orient2d(P(a), P(b), P(q)) >= 0 && orient2d(P(b), P(d), P(q)) >= 0 &&
                  orient2d(P(d), P(a), P(q)) >= 0);
      }
      if (!empty) continue;
      const double score = min_angle_score(P(a), P(b), P(d));
      if (score > best_score) {
        best_score = score;
        best = k;
      }
    }
    if (best == m) refuse();
    out.push_back({ring[(best + m - 1) % m], ring[best], ring[(best + 1) % m]});
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(best));
  }
  if (orient2d(P(ring[0]), P(ring[1]), P(ring[2])) <= 0) refuse();
  out.push_back({ring[0], ring[1], ring[2]});
}

bool name_is_plain(std::string_view s) {
  if (s.empty()) return false;
  for (char ch : s)
    if (is_blank(ch) || ch == '\n' || ch == '"' || ch == '%' || ch == '=' || ch == '\0') return false;
  return true;
}

}  // namespace

Index orient_cells_counter_clockwise(Mesh& mesh) {
  Index reversed = 0;
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    if (polygon_orientation(mesh, mesh.cell(c)) < 0) {
      std::reverse(mesh.cell_nodes.begin() + mesh.cell_offsets[c],
                   mesh.cell_nodes.begin() + mesh.cell_offsets[c + 1]);
      ++reversed;
    }
  }
  return reversed;
}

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

MeshData split_cells_larger_than(const MeshData& data, int max_nodes) {
  const Mesh& in = data.mesh;
  MeshData out;
  out.mesh.points = in.points;
  out.mesh.boundary = in.boundary;
  out.mesh.markers = in.markers;
  out.metadata = data.metadata;
  std::vector<Index> parent;
  parent.reserve(static_cast<std::size_t>(in.num_cells()));
  out.mesh.cell_offsets.reserve(in.cell_offsets.size());
  out.mesh.cell_nodes.reserve(in.cell_nodes.size());
  out.mesh.cell_region.reserve(in.cell_region.size());
  std::vector<std::array<Index, 3>> pieces;
  for (Index c = 0; c < in.num_cells(); ++c) {
    if (in.cell_size(c) <= max_nodes) {
      out.mesh.add_cell(in.cell(c), in.cell_region[c]);
      parent.push_back(c);
      continue;
    }
    pieces.clear();
    triangulate_one(in, c, pieces);
    for (const auto& t : pieces) {
      out.mesh.add_cell(std::span<const Index>(t.data(), 3), in.cell_region[c]);
      parent.push_back(c);
    }
  }
  out.fields.reserve(data.fields.size());
  for (const auto& f : data.fields) {
    CellField g{f.name, f.components, {}};
    const auto k = static_cast<std::size_t>(f.components);
    g.values.reserve(parent.size() * k);
    for (Index p : parent)
      g.values.insert(g.values.end(), f.values.begin() + static_cast<std::ptrdiff_t>(p * k),
                      f.values.begin() + static_cast<std::ptrdiff_t>((p + 1) * k));
    out.fields.push_back(std::move(g));
  }
  return out;
}

}  // namespace hymesh::io_detail

namespace hymesh {

MeshData triangulate_cells(const MeshData& data) { return io_detail::split_cells_larger_than(data, 3); }

}  // namespace hymesh
