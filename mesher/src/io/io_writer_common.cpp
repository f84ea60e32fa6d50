#include "io_writer_common.hpp"

#include <cmath>
#include <fmt/format.h>
#include <iterator>
#include <unordered_set>

#include "hymesh/error.hpp"

namespace hymesh::io_detail {

void check_structure(const MeshData& data, const std::string& where) {
  const Mesh& m = data.mesh;
  if (m.points.empty()) throw InputError(where, "the mesh has no points");
  if (m.cell_offsets.empty() || m.num_cells() == 0)
    throw InputError(where, "the mesh has no cells");
  const Index np = m.num_points();
  for (Index p = 0; p < np; ++p)
    if (!std::isfinite(m.points[p].x) || !std::isfinite(m.points[p].y))
      throw InputError(where, fmt::format("point {} has a non-finite coordinate ({}, {})", p,
                                          m.points[p].x, m.points[p].y));
  if (m.cell_offsets.front() != 0)
    throw InputError(where, fmt::format("cell offsets start at {}, not 0", m.cell_offsets.front()));
  const Index nc = m.num_cells();
  for (Index c = 0; c < nc; ++c)
    if (m.cell_offsets[c + 1] - m.cell_offsets[c] < 3)
      throw InputError(where, fmt::format("cell {} has {} nodes (at least 3 needed)", c,
                                          m.cell_offsets[c + 1] - m.cell_offsets[c]));
  if (static_cast<std::size_t>(m.cell_offsets.back()) != m.cell_nodes.size())
    throw InputError(where, fmt::format("cell offsets end at {} but there are {} cell nodes",
                                        m.cell_offsets.back(), m.cell_nodes.size()));
  for (Index c = 0; c < nc; ++c)
    for (Index v : m.cell(c))
      if (v < 0 || v >= np)
        throw InputError(where, fmt::format("cell {} refers to node {} ({} points)", c, v, np));
  if (m.cell_region.size() != static_cast<std::size_t>(nc))
    throw InputError(where, fmt::format("{} cell regions for {} cells", m.cell_region.size(), nc));
  for (Index c = 0; c < nc; ++c)
    if (static_cast<int>(m.cell_region[c]) >= kNumRegions)
      throw InputError(where, fmt::format("cell {} has unknown region code {}", c,
                                          static_cast<int>(m.cell_region[c])));
  const auto nmark = static_cast<int>(m.markers.size());
  for (std::size_t e = 0; e < m.boundary.size(); ++e) {
    const BoundaryEdge& b = m.boundary[e];
    if (b.a < 0 || b.a >= np || b.b < 0 || b.b >= np)
      throw InputError(where, fmt::format("boundary edge {} joins nodes {} and {} ({} points)", e,
                                          b.a, b.b, np));
    if (b.marker < kNoMarker || b.marker >= nmark)
      throw InputError(where, fmt::format("boundary edge {} has marker id {} ({} markers)", e,
                                          b.marker, nmark));
  }
  std::unordered_set<std::string_view> names;
  for (const CellField& f : data.fields) {
    if (f.name.empty()) throw InputError(where, "a cell field has an empty name");
    if (!names.insert(f.name).second)
      throw InputError(where, fmt::format("two cell fields are named '{}'", f.name));
    if (f.components < 1)
      throw InputError(where, fmt::format("field '{}' has {} components", f.name, f.components));
    const std::size_t expected = static_cast<std::size_t>(nc) * static_cast<std::size_t>(f.components);
    if (f.values.size() != expected)
      throw InputError(where, fmt::format("field '{}' has {} values; {} cells x {} components "
                                          "need {}",
                                          f.name, f.values.size(), nc, f.components, expected));
  }
}

void append_xml_escaped(fmt::memory_buffer& out, std::string_view text) {
  for (char ch : text) {
    switch (ch) {
      case '&': fmt::format_to(std::back_inserter(out), "&amp;"); break;
      case '<': fmt::format_to(std::back_inserter(out), "&lt;"); break;
      case '>': fmt::format_to(std::back_inserter(out), "&gt;"); break;
      case '"': fmt::format_to(std::back_inserter(out), "&quot;"); break;
      case '\'': fmt::format_to(std::back_inserter(out), "&apos;"); break;
      default: out.push_back(ch);
    }
  }
}

}  // namespace hymesh::io_detail
