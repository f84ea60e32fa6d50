#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "hymesh/error.hpp"
#include "io/io_writer_common.hpp"
#include "io_test_support.hpp"

using namespace hymesh;
using namespace hymesh::io_detail;

namespace {

// The message check_structure gives for the mesh after `spoil`, or "ok".
std::string refusal(const std::function<void(MeshData&)>& spoil) {
  MeshData d = test::mixed_mesh();
  spoil(d);
  try {
    check_structure(d, "out.h5");
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "out.h5");
    return e.what();
  }
  return "ok";
}

void expect_refused(const std::function<void(MeshData&)>& spoil, const std::string& text) {
  const std::string m = refusal(spoil);
  EXPECT_NE(m.find(text), std::string::npos) << "got: " << m;
}

}  // namespace

TEST(IoWriterCommon, AGoodMeshPasses) {
  EXPECT_EQ(refusal([](MeshData&) {}), "ok");
  // A boundary edge without a marker is structure enough for the native format.
  EXPECT_EQ(refusal([](MeshData& d) { d.mesh.boundary[0].marker = kNoMarker; }), "ok");
}

// Every clause of the structure check, each naming what is wrong.
TEST(IoWriterCommon, EveryBrokenArrayIsNamed) {
  expect_refused([](MeshData& d) { d.mesh.points.clear(); }, "no points");
  expect_refused(
      [](MeshData& d) {
        Mesh points_only;
        points_only.points = d.mesh.points;
        d.mesh = points_only;
      },
      "no cells");
  expect_refused([](MeshData& d) { d.mesh.points[4].y = std::numeric_limits<double>::quiet_NaN(); },
                 "point 4 has a non-finite coordinate");
  expect_refused([](MeshData& d) { d.mesh.cell_offsets[0] = 1; }, "cell offsets start at 1");
  expect_refused([](MeshData& d) { d.mesh.cell_offsets[4] = d.mesh.cell_offsets[3] + 2; },
                 "cell 3 has 2 nodes");
  expect_refused([](MeshData& d) { d.mesh.cell_nodes.push_back(0); }, "cell offsets end at");
  expect_refused([](MeshData& d) { d.mesh.cell_nodes[6] = 13; }, "cell 1 refers to node 13 (13 points)");
  expect_refused([](MeshData& d) { d.mesh.cell_nodes[6] = -1; }, "cell 1 refers to node -1");
  expect_refused([](MeshData& d) { d.mesh.cell_region.pop_back(); }, "8 cell regions for 9 cells");
  expect_refused([](MeshData& d) { d.mesh.cell_region[2] = static_cast<Region>(7); },
                 "cell 2 has unknown region code 7");
  expect_refused([](MeshData& d) { d.mesh.boundary[1].b = 40; }, "boundary edge 1 joins nodes");
  expect_refused([](MeshData& d) { d.mesh.boundary[1].marker = 5; }, "boundary edge 1 has marker id 5");
  expect_refused([](MeshData& d) { d.mesh.boundary[1].marker = -2; }, "boundary edge 1 has marker id -2");
  expect_refused([](MeshData& d) { d.fields[0].name.clear(); }, "empty name");
  expect_refused([](MeshData& d) { d.fields[1].name = d.fields[0].name; }, "two cell fields are named");
  expect_refused([](MeshData& d) { d.fields[1].components = 0; }, "has 0 components");
  expect_refused([](MeshData& d) { d.fields[0].values.pop_back(); }, "9 cells x 1 components need 9");
}

TEST(IoWriterCommon, XmlSpecialCharactersBecomeEntities) {
  fmt::memory_buffer out;
  append_xml_escaped(out, "a<b>&\"c'd");
  EXPECT_EQ(fmt::to_string(out), "a&lt;b&gt;&amp;&quot;c&apos;d");
  out.clear();
  append_xml_escaped(out, "plain \xc3\xa9");
  EXPECT_EQ(fmt::to_string(out), "plain \xc3\xa9");
}
