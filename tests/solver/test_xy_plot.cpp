#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <unistd.h>

#include "hymesh/error.hpp"
#include "hymesh/xy_plot.hpp"
#include "png_image.hpp"

using namespace hymesh;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / fmt::format("hymesh_xy_plot_{}", ::getpid());
  fs::create_directories(d);
  return d;
}

// Mean row of the pixels near the first series colour (matplotlib's blue) in columns [x0, x1).
double mean_blue_row(const RgbImage& im, int x0, int x1) {
  double sum = 0.0;
  int n = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = x0; x < x1; ++x) {
      const auto p = im.pixel(x, y);
      if (p[0] < 80 && p[1] > 90 && p[1] < 150 && p[2] > 150) {
        sum += y;
        ++n;
      }
    }
  return n > 0 ? sum / n : -1.0;
}

}  // namespace

TEST(XyPlot, NiceTicksAreRoundStepsInsideTheRange) {
  for (const auto& [lo, hi] : {std::pair{0.0, 1.0}, {-3.7, 12.1}, {0.3321, 0.3329}, {-250.0, -1.0}, {1e-3, 7e5}}) {
    const std::vector<double> t = nice_ticks(lo, hi, 6);
    ASSERT_GE(t.size(), 3u) << lo << " " << hi;
    EXPECT_LE(t.size(), 13u);
    const double step = t[1] - t[0];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 || std::abs(mantissa - 5) < 1e-6)
        << step;
    for (std::size_t i = 0; i < t.size(); ++i) {
      EXPECT_GE(t[i], lo - 1e-9 * step);
      EXPECT_LE(t[i], hi + 1e-9 * step);
      if (i > 0) {
        EXPECT_NEAR(t[i] - t[i - 1], step, 1e-9 * step);
      }
    }
    EXPECT_LT(t.front() - lo, step * (1 + 1e-9));  // no tick missing at either end
    EXPECT_LT(hi - t.back(), step * (1 + 1e-9));
  }
  EXPECT_TRUE(nice_ticks(1.0, 1.0).empty());
  EXPECT_TRUE(nice_ticks(0.0, NAN).empty());
}

TEST(XyPlot, RisingSeriesIsDrawnUpwardOrDownwardWhenInverted) {
  const fs::path dir = temp_dir();
  XySeries s{"rising", {}, {}, false};
  for (int i = 0; i <= 100; ++i) {
    s.x.push_back(i);
    s.y.push_back(1.0 + i);
  }
  XyPanel up{"up", "x", "y", false, false, {s}};
  XyPanel down{"down", "x", "y", false, true, {s}};
  XyPanel log{"log", "x", "y", true, false, {s}};
  write_xy_png(dir / "chart.png", {up, down, log}, 400, 300);
  const RgbImage im = read_png(dir / "chart.png");
  ASSERT_EQ(im.width, 1200);
  ASSERT_EQ(im.height, 300);
  // Panel k spans columns [400 k, 400 k + 400); compare its left and right plot quarters (the
  // legend sits top right, so the right quarter stops short of it).
  for (int k = 0; k < 3; ++k) {
    const double left = mean_blue_row(im, 400 * k + 80, 400 * k + 160);
    const double right = mean_blue_row(im, 400 * k + 240, 400 * k + 270);
    ASSERT_GT(left, 0.0) << k;
    ASSERT_GT(right, 0.0) << k;
    if (k == 1) {
      EXPECT_LT(left, right - 40.0);  // inverted: the curve descends to the right
    } else {
      EXPECT_GT(left, right + 20.0);  // image rows grow downward: a rising curve
    }
  }
  fs::remove_all(dir);
}

TEST(XyPlot, BadInputThrowsAndWritesNothing) {
  const fs::path dir = temp_dir();
  XyPanel p{"bad", "x", "y", false, false, {XySeries{"s", {0.0, 1.0}, {1.0}, false}}};
  EXPECT_THROW(write_xy_png(dir / "bad.png", {p}), InputError);
  EXPECT_THROW(write_xy_png(dir / "bad.png", {}), InputError);
  XyPanel ok{"ok", "x", "y", false, false, {XySeries{"s", {0.0, 1.0}, {1.0, 2.0}, false}}};
  EXPECT_THROW(write_xy_png(dir / "bad.png", {ok}, 10, 10), InputError);
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
  // Nothing drawable (log axis, no positive y) still gives a picture with empty axes.
  XyPanel empty{"empty", "x", "y", true, false, {XySeries{"s", {0.0, 1.0}, {0.0, -1.0}, false}}};
  write_xy_png(dir / "empty.png", {empty});
  EXPECT_TRUE(fs::exists(dir / "empty.png"));
  fs::remove_all(dir);
}
