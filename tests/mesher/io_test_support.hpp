#pragma once
// Shared by the format tests: a scratch folder, a hand-made mixed mesh and comparisons.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "hymesh/mesh.hpp"

namespace hymesh::test {

// A fresh folder under the system temp dir, removed with everything in it at the end.
class TempDir {
public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("hymesh_io_test_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  const std::filesystem::path& path() const { return path_; }
  // Writes `text` to a file in the folder and returns its path.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  std::size_t num_entries() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(path_)) ++n;
    return n;
  }

private:
  std::filesystem::path path_;
};

// 3 x 2 unit boxes on [0,3] x [0,2] (area 6):
//
//   9 ---- 10 ---- 11 ---- 12        top row: two stitch triangles, a background quad,
//   |  \ S  |   B   | S  / S|        three stitch triangles around the hanging node 7
//   | S  \  |       |  /  S |
//   4 ---- 5 ------ 6 - 7 - 8        bottom row: two viscous quads and a background
//   |   V   |   V   |   B   |        pentagon 2 3 8 7 6 (node 7 hangs on its top side)
//   0 ----- 1 ----- 2 ----- 3
//
// Markers wall (bottom), outflow (right), farfield (top), inflow (left) and symmetry (no edges);
// fields density (1 component, awkward values) and velocity (2 components).
inline MeshData mixed_mesh() {
  MeshData d;
  Mesh& m = d.mesh;
  for (Vec2 p : {Vec2{0, 0}, {1, 0}, {2, 0}, {3, 0}, {0, 1}, {1, 1}, {2, 1}, {2.5, 1}, {3, 1}, {0, 2},
                 {1, 2}, {2, 2}, {3, 2}})
    m.add_point(p);
  m.add_cell({0, 1, 5, 4}, Region::viscous);
  m.add_cell({1, 2, 6, 5}, Region::viscous);
  m.add_cell({2, 3, 8, 7, 6}, Region::background);
  m.add_cell({4, 5, 10}, Region::stitch);
  m.add_cell({4, 10, 9}, Region::stitch);
  m.add_cell({5, 6, 11, 10}, Region::background);
  m.add_cell({6, 7, 11}, Region::stitch);
  m.add_cell({7, 12, 11}, Region::stitch);
  m.add_cell({7, 8, 12}, Region::stitch);
  const int wall = m.marker_id("wall"), outflow = m.marker_id("outflow"),
            farfield = m.marker_id("farfield"), inflow = m.marker_id("inflow");
  m.marker_id("symmetry");
  m.add_boundary_edge(0, 1, wall);
  m.add_boundary_edge(1, 2, wall);
  m.add_boundary_edge(2, 3, wall);
  m.add_boundary_edge(3, 8, outflow);
  m.add_boundary_edge(8, 12, outflow);
  m.add_boundary_edge(12, 11, farfield);
  m.add_boundary_edge(11, 10, farfield);
  m.add_boundary_edge(10, 9, farfield);
  m.add_boundary_edge(9, 4, inflow);
  m.add_boundary_edge(4, 0, inflow);
  CellField density{"density", 1, {}};
  CellField velocity{"velocity", 2, {}};
  for (Index c = 0; c < m.num_cells(); ++c) {
    density.values.push_back(1.0 / 3.0 + c * 1e-17 + (c == 4 ? 1e-300 : 0.0) + (c == 5 ? -7.25e12 : 0.0));
    velocity.values.push_back(0.1 * c);
    velocity.values.push_back(-2.0 / (c + 1.0));
  }
  d.fields = {density, velocity};
  return d;
}

inline double total_area(const Mesh& m) {
  double a = 0.0;
  for (Index c = 0; c < m.num_cells(); ++c) a += cell_area(m, c);
  return a;
}

inline Index count_cells_of_size(const Mesh& m, Index n) {
  Index k = 0;
  for (Index c = 0; c < m.num_cells(); ++c) k += m.cell_size(c) == n ? 1 : 0;
  return k;
}

// Number of boundary edges of marker `name` (0 when it does not exist).
inline Index edges_of_marker(const Mesh& m, const std::string& name) {
  const int id = m.find_marker(name);
  Index k = 0;
  for (const auto& e : m.boundary) k += e.marker == id && id != kNoMarker ? 1 : 0;
  return k;
}

// Points, cells, regions, markers and boundary edges identical (coordinates bit for bit).
inline void expect_same_mesh(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.num_points(), b.num_points());
  for (Index p = 0; p < a.num_points(); ++p) {
    ASSERT_EQ(a.points[p].x, b.points[p].x) << "point " << p;
    ASSERT_EQ(a.points[p].y, b.points[p].y) << "point " << p;
  }
  EXPECT_EQ(a.cell_offsets, b.cell_offsets);
  EXPECT_EQ(a.cell_nodes, b.cell_nodes);
  EXPECT_EQ(a.cell_region, b.cell_region);
  EXPECT_EQ(a.markers, b.markers);
  ASSERT_EQ(a.boundary.size(), b.boundary.size());
  for (std::size_t k = 0; k < a.boundary.size(); ++k) {
    EXPECT_EQ(a.boundary[k].a, b.boundary[k].a) << "edge " << k;
    EXPECT_EQ(a.boundary[k].b, b.boundary[k].b) << "edge " << k;
    EXPECT_EQ(a.boundary[k].marker, b.boundary[k].marker) << "edge " << k;
  }
}

}  // namespace hymesh::test
