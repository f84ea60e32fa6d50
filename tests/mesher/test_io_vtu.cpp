// VTK XML .vtu writer: the counts, connectivity, VTK cell types and cell data read back from the
// text, and refused writes leave no file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "hymesh/error.hpp"
#include "hymesh/io.hpp"
#include "mixed_mesh_fixture.hpp"

using namespace hymesh;
using hymesh::testing::mixed_mesh_data;
using hymesh::testing::xml_tags_balanced;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The value of attribute `name` in the first tag after `from` that has it.
std::string attribute(const std::string& text, const std::string& name, std::size_t from = 0) {
  const std::string key = " " + name + "=\"";
  const auto at = text.find(key, from);
  if (at == std::string::npos) return "";
  const auto start = at + key.size();
  return text.substr(start, text.find('"', start) - start);
}

// Decodes base64 text, skipping line breaks; stops at padding.
std::string base64_decode(std::string_view text) {
  std::string out;
  unsigned acc = 0;
  int bits = 0;
  for (char ch : text) {
    int v;
    if (ch >= 'A' && ch <= 'Z') v = ch - 'A';
    else if (ch >= 'a' && ch <= 'z') v = ch - 'a' + 26;
    else if (ch >= '0' && ch <= '9') v = ch - '0' + 52;
    else if (ch == '+') v = 62;
    else if (ch == '/') v = 63;
    else if (ch == '=') break;
    else continue;
    acc = (acc << 6) | unsigned(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xff));
    }
  }
  return out;
}

// The DataArray called `name`: its opening tag and its values, decoded the way VTK reads
// uncompressed inline binary (one base64 stream: UInt64 byte count, then the values).
struct Array {
  std::string tag;
  std::uint64_t declared_bytes = 0;
  std::size_t payload_bytes = 0;
  std::vector<double> values;
};
Array data_array(const std::string& text, const std::string& name) {
  Array a;
  const auto at = text.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return a;
  const auto open = text.rfind('<', at);
  const auto body = text.find('>', at) + 1;
  const auto close = text.find("</DataArray>", body);
  a.tag = text.substr(open, body - open);
  const std::string bytes = base64_decode(std::string_view(text).substr(body, close - body));
  if (bytes.size() < 8) return a;
  std::memcpy(&a.declared_bytes, bytes.data(), 8);
  a.payload_bytes = bytes.size() - 8;
  const char* p = bytes.data() + 8;
  const std::string type = attribute(a.tag, "type");
  const std::size_t size = type == "Float64" ? 8 : type == "Int32" ? 4 : 1;
  for (std::size_t k = 0; k + size <= a.payload_bytes; k += size) {
    if (type == "Float64") {
      double v;
      std::memcpy(&v, p + k, 8);
      a.values.push_back(v);
    } else if (type == "Int32") {
      std::int32_t v;
      std::memcpy(&v, p + k, 4);
      a.values.push_back(v);
    } else {
      a.values.push_back(static_cast<unsigned char>(p[k]));
    }
  }
  return a;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

class VtuIo : public hymesh::testing::ScratchDir {};

}  // namespace

TEST_F(VtuIo, CountsConnectivityTypesAndCellDataReadBack) {
  const MeshData d = mixed_mesh_data();
  write_vtu(path("mixed.vtu"), d);
  EXPECT_EQ(files(), (std::vector<std::string>{"mixed.vtu"}));
  const std::string t = slurp(path("mixed.vtu"));
  std::string problem;
  EXPECT_TRUE(xml_tags_balanced(t, &problem)) << problem;
  EXPECT_EQ(attribute(t, "type"), "UnstructuredGrid");
  EXPECT_EQ(attribute(t, "NumberOfPoints"), "10");
  EXPECT_EQ(attribute(t, "NumberOfCells"), "5");

  EXPECT_EQ(attribute(t, "byte_order"), "LittleEndian");
  EXPECT_EQ(attribute(t, "header_type"), "UInt64");
  // Each array's byte-count header matches what follows it.
  for (const char* name : {"Points", "connectivity", "offsets", "types", "region", "pressure", "state"}) {
    const Array a = data_array(t, name);
    EXPECT_NE(a.tag.find("format=\"binary\""), std::string::npos) << name;
    EXPECT_EQ(a.declared_bytes, a.payload_bytes) << name;
    // VTK's base64 reader seeks by character count: no line break inside the data.
    const auto body = t.find('>', t.find(fmt::format("Name=\"{}\"", name))) + 2;
    EXPECT_EQ(t.find('\n', body), t.find("</DataArray>", body) - 9) << name;
  }
  const Array points = data_array(t, "Points");
  EXPECT_NE(points.tag.find("NumberOfComponents=\"3\""), std::string::npos);
  ASSERT_EQ(points.values.size(), 30u);
  for (std::size_t p = 0; p < 10; ++p) {
    EXPECT_EQ(points.values[3 * p], d.mesh.points[p].x);
    EXPECT_EQ(points.values[3 * p + 1], d.mesh.points[p].y);
    EXPECT_EQ(points.values[3 * p + 2], 0.0);
  }
  const Array conn = data_array(t, "connectivity");
  ASSERT_EQ(conn.values.size(), d.mesh.cell_nodes.size());
  for (std::size_t k = 0; k < conn.values.size(); ++k) EXPECT_EQ(conn.values[k], d.mesh.cell_nodes[k]);
  // Offsets are end indices.
  EXPECT_EQ(data_array(t, "offsets").values, (std::vector<double>{3, 6, 11, 15, 19}));
  // Triangle 5, the pentagon with its hanging node as one VTK_POLYGON (7), quads 9.
  EXPECT_EQ(data_array(t, "types").values, (std::vector<double>{5, 5, 7, 9, 9}));

  EXPECT_NE(t.find("<CellData Scalars=\"region\">"), std::string::npos);
  EXPECT_EQ(data_array(t, "region").values, (std::vector<double>{2, 2, 0, 1, 1}));
  for (const CellField& f : d.fields) {
    const Array a = data_array(t, f.name);
    if (f.components > 1) {
      EXPECT_NE(a.tag.find(fmt::format("NumberOfComponents=\"{}\"", f.components)), std::string::npos) << a.tag;
    }
    EXPECT_NE(a.tag.find("type=\"Float64\""), std::string::npos) << a.tag;
    ASSERT_EQ(a.values.size(), f.values.size()) << f.name;
    // Binary: every value, -0 and the denormal included, comes back bit for bit.
    for (std::size_t k = 0; k < f.values.size(); ++k)
      EXPECT_TRUE(same_bits(a.values[k], f.values[k])) << f.name << "[" << k << "] " << a.values[k];
  }
}

TEST_F(VtuIo, FieldNamesAreEscaped) {
  MeshData d = mixed_mesh_data();
  d.fields[1].name = "M<1 & \"x\"";
  write_vtu(path("e.vtu"), d);
  const std::string t = slurp(path("e.vtu"));
  EXPECT_TRUE(xml_tags_balanced(t));
  EXPECT_NE(t.find("Name=\"M&lt;1 &amp; &quot;x&quot;\" NumberOfComponents=\"4\""), std::string::npos);
}

TEST_F(VtuIo, LongArraysAreComplete) {
  MeshData d;
  const int n = 120;
  for (int i = 0; i <= n; ++i) {
    d.mesh.add_point({double(i), 0});
    d.mesh.add_point({double(i), 1});
  }
  for (Index i = 0; i < n; ++i) d.mesh.add_cell({2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1});
  write_vtu(path("strip.vtu"), d);
  const std::string t = slurp(path("strip.vtu"));
  EXPECT_EQ(attribute(t, "NumberOfCells"), "120");
  const Array offsets = data_array(t, "offsets");
  ASSERT_EQ(offsets.values.size(), 120u);
  EXPECT_EQ(offsets.values.back(), 480);
  EXPECT_EQ(data_array(t, "types").values, std::vector<double>(120, 9));
  EXPECT_EQ(data_array(t, "region").values, std::vector<double>(120, 0));
}

TEST_F(VtuIo, NonFiniteFieldValuesSurvive) {
  // Quality metrics undefined for a cell type are NaN; binary arrays carry them unchanged.
  MeshData d = mixed_mesh_data();
  d.fields[1].values[9] = std::nan("");
  d.fields[1].values[10] = -INFINITY;
  write_vtu(path("nan.vtu"), d);
  const Array a = data_array(slurp(path("nan.vtu")), "state");
  ASSERT_EQ(a.values.size(), 20u);
  EXPECT_TRUE(std::isnan(a.values[9]));
  EXPECT_EQ(a.values[10], -INFINITY);
  EXPECT_EQ(a.values[11], d.fields[1].values[11]);
}

TEST_F(VtuIo, RefusedWritesLeaveNoFile) {
  const auto refused = [&](const MeshData& d, const char* expected) {
    try {
      write_vtu(path("bad.vtu"), d);
      ADD_FAILURE() << "no InputError, expected: " << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.vtu"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(files().empty());
  };
  MeshData d = mixed_mesh_data();
  d.fields[0].values.push_back(1.0);
  refused(d, "'pressure' has 6 values");
  d = mixed_mesh_data();
  d.fields[0].name = "region";
  refused(d, "'region'");
  d = mixed_mesh_data();
  d.mesh.cell_region.pop_back();
  refused(d, "4 cell regions for 5 cells");
  d = mixed_mesh_data();
  d.mesh.cell_offsets[1] = 2;
  refused(d, "cell 0 has 2 nodes");
  refused(MeshData{}, "no points");
}
