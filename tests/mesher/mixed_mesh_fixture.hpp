#pragma once
// A small hand-made hybrid mesh for the format tests: two triangles, a pentagon (a quad whose
// right side carries the hanging node of its two refined neighbours), two quads; all three
// regions; four markers (one unused, one not ASCII); a 1- and a 4-component field holding
// values that only an exact writer keeps (1/3, -0, a denormal); metadata whose order is not
// alphabetical. Plus a scratch folder per test.
//
//   6 ------- 7 ------------- 8 ---- 9
//   |  T2   / |               |  Q2  |
//   |    /    |       P       4 ---- 5
//   | /   T1  |               |  Q1  |
//   0 ------- 1 ------------- 2 ---- 3
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include "hymesh/mesh.hpp"

namespace hymesh::testing {

inline MeshData mixed_mesh_data() {
  MeshData d;
  Mesh& m = d.mesh;
  for (const Vec2 p : {Vec2{0, 0}, Vec2{1, 0}, Vec2{2, 0}, Vec2{2.5, 0}, Vec2{2, 0.5}, Vec2{2.5, 0.5},
                       Vec2{0, 1}, Vec2{1, 1}, Vec2{2, 1}, Vec2{2.5, 1}})
    m.add_point(p);
  m.add_cell({0, 1, 7}, Region::stitch);
  m.add_cell({0, 7, 6}, Region::stitch);
  m.add_cell({1, 2, 4, 8, 7}, Region::background);
  m.add_cell({2, 3, 5, 4}, Region::viscous);
  m.add_cell({4, 5, 9, 8}, Region::viscous);
  const int wall = m.marker_id("wall");
  const int out = m.marker_id("outflow \xc3\xbc");
  const int far = m.marker_id("farfield");
  m.marker_id("symmetry");  // declared, used by no edge
  for (auto [a, b] : {std::pair{0, 1}, {1, 2}, {2, 3}}) m.add_boundary_edge(a, b, wall);
  for (auto [a, b] : {std::pair{3, 5}, {5, 9}}) m.add_boundary_edge(a, b, out);
  for (auto [a, b] : {std::pair{9, 8}, {8, 7}, {7, 6}, {6, 0}}) m.add_boundary_edge(a, b, far);
  d.fields.push_back({"pressure", 1, {1.0 / 3.0, -0.0, 1e-300, 4.9406564584124654e-324, 12345.678}});
  CellField state{"state", 4, {}};
  for (int k = 0; k < 20; ++k) state.values.push_back(0.1 * k - 3.14159265358979 / (k + 1));
  d.fields.push_back(state);
  d.metadata = {{"case", "mixed \xc3\xbcnicode"}, {"note", "<&\"'> in xml"}, {"a_last", "order kept"}};
  return d;
}

// A fresh empty folder for one test, removed afterwards.
class ScratchDir : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("hymesh_") + info->test_suite_name() + "_" + info->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { if (!std::getenv("HYMESH_KEEP_SCRATCH")) std::filesystem::remove_all(dir_); }
  std::filesystem::path path(const std::string& name) const { return dir_ / name; }
  // Names of the files in the folder, sorted.
  std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  std::filesystem::path dir_;
};

// True when the tags of an XML text nest properly (a well-formedness check without a parser:
// enough to catch a missing or misordered closing tag in what our writers emit).
inline bool xml_tags_balanced(const std::string& text, std::string* problem = nullptr) {
  std::vector<std::string> open;
  for (std::size_t pos = text.find('<'); pos != std::string::npos; pos = text.find('<', pos + 1)) {
    if (text.compare(pos, 2, "<?") == 0 || text.compare(pos, 2, "<!") == 0) continue;
    const std::size_t end = text.find('>', pos);
    if (end == std::string::npos) {
      if (problem) *problem = "unterminated tag";
      return false;
    }
    const bool closing = text[pos + 1] == '/';
    const bool self_closing = text[end - 1] == '/';
    std::size_t name_start = pos + (closing ? 2 : 1);
    std::size_t name_end = text.find_first_of(" \t\n/>", name_start);
    const std::string name = text.substr(name_start, name_end - name_start);
    if (closing) {
      if (open.empty() || open.back() != name) {
        if (problem) *problem = "unexpected </" + name + ">";
        return false;
      }
      open.pop_back();
    } else if (!self_closing) {
      open.push_back(name);
    }
  }
  if (!open.empty() && problem) *problem = "unclosed <" + open.back() + ">";
  return open.empty();
}

}  // namespace hymesh::testing
