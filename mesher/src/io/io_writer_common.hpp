#pragma once
// Helpers shared by the mesh writers (private to the mesher library). A writer calls
// check_structure before it creates any file, so inconsistent data is refused with a message
// naming the output file and the offending cell, edge or field instead of producing a file that
// readers reject or, worse, misread.
#include <fmt/format.h>
#include <string>
#include <string_view>

#include "hymesh/mesh.hpp"

namespace hymesh::io_detail {

// Throws InputError(where, ...) unless: the mesh has points and cells; every point is finite;
// the CSR offsets start at 0, never decrease, give every cell at least three nodes and end at
// cell_nodes.size(); every node id is a point; every cell has a region; boundary edges name
// existing points and a marker id in [kNoMarker, markers.size()); every field has a non-empty,
// unique name, components >= 1 and exactly num_cells * components values.
void check_structure(const MeshData& data, const std::string& where);

// Appends `text` with XML's five special characters replaced by entities (for names that go
// into attribute values or element text of .vtu and .xdmf files).
void append_xml_escaped(fmt::memory_buffer& out, std::string_view text);

}  // namespace hymesh::io_detail
