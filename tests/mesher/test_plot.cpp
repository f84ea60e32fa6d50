// PNG pictures: file signature and size, region colours where the cells are, culling, scalar
// colouring with a colour bar, bad options refused without leaving a file.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "hymesh/error.hpp"
#include "hymesh/plot.hpp"
#include "png_image.hpp"

using namespace hymesh;
namespace fs = std::filesystem;

namespace {

// Two unit squares [0,1]x[0,1] (viscous) and [1,2]x[0,1] (background), and a triangle on top of
// the first (stitch).
Mesh three_cells() {
  Mesh m;
  for (Vec2 p : {Vec2{0, 0}, {1, 0}, {2, 0}, {0, 1}, {1, 1}, {2, 1}, {0.5, 2}}) m.add_point(p);
  m.add_cell({0, 1, 4, 3}, Region::viscous);
  m.add_cell({1, 2, 5, 4}, Region::background);
  m.add_cell({3, 4, 6}, Region::stitch);
  mark_open_edges(m, "wall");
  return m;
}

class PlotTest : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hymesh_test_plot_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// Pixel of world point (x, y) for a window filling the whole image (no title, no colour bar).
std::array<int, 2> pixel_of(const PlotWindow& w, int width, int height, double x, double y) {
  return {static_cast<int>((x - w.xmin) / (w.xmax - w.xmin) * width),
          static_cast<int>((w.ymax - y) / (w.ymax - w.ymin) * height)};
}

std::size_t files_in(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

}  // namespace

TEST_F(PlotTest, WritesPngWithRegionColours) {
  const Mesh m = three_cells();
  PlotOptions opt;
  opt.window = PlotWindow{-0.5, 2.5, -0.5, 2.5};
  opt.width = 300;
  const fs::path out = dir_ / "mesh.png";
  write_mesh_png(out, m, opt);
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(files_in(dir_), 1u);  // no temporary left behind
  {
    std::ifstream is(out, std::ios::binary);
    char sig[8];
    is.read(sig, 8);
    ASSERT_TRUE(is);
    EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  }
  const RgbImage img = read_png(out);
  EXPECT_EQ(img.width, 300);
  EXPECT_EQ(img.height, 300);  // square window -> square picture
  const auto at = [&](double x, double y) {
    const auto p = pixel_of(*opt.window, img.width, img.height, x, y);
    return img.pixel(p[0], p[1]);
  };
  EXPECT_EQ(at(0.5, 0.5), region_fill_rgb(Region::viscous));
  EXPECT_EQ(at(1.5, 0.5), region_fill_rgb(Region::background));
  EXPECT_EQ(at(0.5, 1.3), region_fill_rgb(Region::stitch));
  EXPECT_EQ(at(1.8, 1.8), (std::array<std::uint8_t, 3>{255, 255, 255}));  // outside: white
  // Viscous green differs from background red and stitch blue.
  EXPECT_NE(region_fill_rgb(Region::viscous), region_fill_rgb(Region::background));
  EXPECT_NE(region_fill_rgb(Region::stitch), region_fill_rgb(Region::background));
}

TEST_F(PlotTest, HeightFollowsTheWindowAndTitleAddsABand) {
  const Mesh m = three_cells();
  PlotOptions opt;
  opt.window = PlotWindow{0.0, 2.0, 0.0, 1.0};
  opt.width = 400;
  write_mesh_png(dir_ / "a.png", m, opt);
  EXPECT_EQ(read_png(dir_ / "a.png").height, 200);
  opt.title = "two squares";
  write_mesh_png(dir_ / "b.png", m, opt);
  const RgbImage img = read_png(dir_ / "b.png");
  EXPECT_EQ(img.height, 240);
  // Some dark title pixels in the band above the plot.
  int dark = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < img.width; ++x) dark += img.pixel(x, y)[0] < 100 ? 1 : 0;
  EXPECT_GT(dark, 20);
}

TEST_F(PlotTest, CellsOutsideTheWindowAreCulled) {
  const Mesh m = three_cells();
  PlotOptions opt;
  opt.window = PlotWindow{10.0, 11.0, 10.0, 11.0};
  opt.width = 100;
  write_mesh_png(dir_ / "empty.png", m, opt);
  const RgbImage img = read_png(dir_ / "empty.png");
  // Nothing but white away from the corner text.
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < img.width; ++x)
      ASSERT_EQ(img.pixel(x, y), (std::array<std::uint8_t, 3>{255, 255, 255})) << x << "," << y;
}

TEST_F(PlotTest, ScalarColouringAndColourBar) {
  const Mesh m = three_cells();
  PlotOptions opt;
  opt.window = PlotWindow{-0.5, 2.5, -0.5, 2.5};
  opt.width = 450;
  opt.height = 300;
  opt.colour = PlotOptions::Colour::scalar;
  opt.scalar = {0.0, 1.0, 0.5};
  opt.scalar_name = "value";
  write_mesh_png(dir_ / "s.png", m, opt);
  const RgbImage img = read_png(dir_ / "s.png");
  EXPECT_EQ(img.width, 450);
  // The plot area is 300 x 300 (the colour bar takes 150): the lowest and highest values get the
  // two ends of the colour map, which differ; the colour bar shows the same ends.
  const auto lo = img.pixel(100, 200), hi = img.pixel(200, 200);  // centres of cells 0 and 1
  EXPECT_NE(lo, hi);
  EXPECT_LT(lo[0] + lo[1], hi[0] + hi[1]);  // dark purple below bright yellow
  const auto near = [](std::array<std::uint8_t, 3> a, std::array<std::uint8_t, 3> b) {
    for (int k = 0; k < 3; ++k)
      if (std::abs(int(a[k]) - int(b[k])) > 8) return false;
    return true;
  };
  EXPECT_TRUE(near(img.pixel(300 + 34, 51), hi));           // top of the bar
  EXPECT_TRUE(near(img.pixel(300 + 34, 300 - 44), lo));     // bottom of the bar
  EXPECT_FALSE(near(img.pixel(300 + 34, 155), lo));         // the middle is neither
  EXPECT_FALSE(near(img.pixel(300 + 34, 155), hi));
  opt.scalar.pop_back();
  EXPECT_THROW(write_mesh_png(dir_ / "bad.png", m, opt), InputError);
  EXPECT_FALSE(fs::exists(dir_ / "bad.png"));
}

TEST_F(PlotTest, BadOptionsThrowAndLeaveNoFile) {
  const Mesh m = three_cells();
  PlotOptions opt;
  opt.window = PlotWindow{1.0, 0.0, 0.0, 1.0};
  EXPECT_THROW(write_mesh_png(dir_ / "x.png", m, opt), InputError);
  opt.window = PlotWindow{0.0, 1.0, 0.0, std::nan("")};
  EXPECT_THROW(write_mesh_png(dir_ / "x.png", m, opt), InputError);
  opt.window = PlotWindow{0.0, 1.0, 0.0, 1000.0};  // would be 1.6 million pixels high
  EXPECT_THROW(write_mesh_png(dir_ / "x.png", m, opt), InputError);
  opt.window.reset();
  opt.width = 0;
  EXPECT_THROW(write_mesh_png(dir_ / "x.png", m, opt), InputError);
  opt.width = 200;
  EXPECT_THROW(write_mesh_png(dir_ / "no_such_dir" / "x.png", m, opt), InputError);
  EXPECT_EQ(files_in(dir_), 0u);
  EXPECT_THROW(read_png(dir_ / "missing.png"), InputError);
}

TEST_F(PlotTest, DefaultWindowCoversTheMesh) {
  const Mesh m = three_cells();
  const PlotWindow w = default_window(m);
  EXPECT_LT(w.xmin, 0.0);
  EXPECT_GT(w.xmax, 2.0);
  EXPECT_LT(w.ymin, 0.0);
  EXPECT_GT(w.ymax, 2.0);
  PlotOptions opt;
  opt.width = 200;
  write_mesh_png(dir_ / "d.png", m, opt);
  const RgbImage img = read_png(dir_ / "d.png");
  const auto p = pixel_of(w, img.width, img.height, 0.5, 0.5);
  EXPECT_EQ(img.pixel(p[0], p[1]), region_fill_rgb(Region::viscous));
}

// A boundary of many tiny edges draws as the same line as one of a few long edges: the chained
// edges become one polyline, points within a quarter pixel of the last one drawn passed over
// (tests/bench/baselines/plot_boundary.json: a 10^6-edge wall as separate strokes against polylines). The fine square
// here has 8000 edges, so its line is stroked in two chunks.
TEST_F(PlotTest, ABoundaryOfTinyEdgesDrawsAsItsLine) {
  const auto square = [](int per_side) {
    Mesh m;
    const Vec2 corners[5] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
    std::vector<Index> nodes;
    for (int side = 0; side < 4; ++side)
      for (int k = 0; k < per_side; ++k) {
        const double t = static_cast<double>(k) / per_side;
        const Vec2 a = corners[side], b = corners[side + 1];
        nodes.push_back(m.add_point({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}));
      }
    m.add_cell(std::span<const Index>(nodes), Region::background);
    mark_open_edges(m, "wall");
    return m;
  };
  PlotOptions opt;
  opt.window = PlotWindow{-0.1, 1.1, -0.1, 1.1};
  opt.width = 240;
  write_mesh_png(dir_ / "coarse.png", square(1), opt);
  write_mesh_png(dir_ / "fine.png", square(2000), opt);
  const RgbImage a = read_png(dir_ / "coarse.png"), b = read_png(dir_ / "fine.png");
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  const std::array<std::uint8_t, 3> fill = region_fill_rgb(Region::background), white{255, 255, 255};
  int line = 0, differ = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const auto pa = a.pixel(x, y), pb = b.pixel(x, y);
      if (pa != fill && pa != white) ++line;
      int d = 0;
      for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(int(pa[k]) - int(pb[k])));
      if (d > 40) ++differ;
    }
  EXPECT_GT(line, 4 * 200);  // the square's four sides, some pixels thick, and the corner text
  EXPECT_LT(differ, line / 50) << differ << " of " << line << " line pixels differ";
}
