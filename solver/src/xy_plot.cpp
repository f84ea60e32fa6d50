#include "hymesh/xy_plot.hpp"

// The solver's CMake target does not carry cairo's include directory (only the mesher's plot
// module uses it); the header's own includes are relative, so the full path works. Linking comes
// through hymesh_mesher.
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <memory>

#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"

namespace hymesh {

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(std::isfinite(lo) && std::isfinite(hi)) || !(hi > lo) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * p;
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};

constexpr std::array<std::array<double, 3>, 6> kColours{{{0.12, 0.47, 0.71},
                                                          {1.00, 0.50, 0.05},
                                                          {0.17, 0.63, 0.17},
                                                          {0.84, 0.15, 0.16},
                                                          {0.58, 0.40, 0.74},
                                                          {0.55, 0.34, 0.29}}};

struct Range {
  double lo = 0.0, hi = 1.0;
};

// Finite data range of a panel (y as log10 on a log axis), widened when degenerate.
std::pair<Range, Range> data_ranges(const XyPanel& panel) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const XySeries& s : panel.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      double y = s.y[i];
      if (!std::isfinite(s.x[i]) || !std::isfinite(y) || (panel.log_y && !(y > 0.0))) continue;
      if (panel.log_y) y = std::log10(y);
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  const auto widen = [](double lo, double hi) {
    if (!(lo <= hi)) return Range{0.0, 1.0};
    if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
      const double d = std::max(0.5 * std::abs(lo), 0.5);
      return Range{lo - d, hi + d};
    }
    return Range{lo, hi};
  };
  Range xr = widen(x0, x1), yr = widen(y0, y1);
  if (panel.log_y) {
    yr.lo = std::floor(yr.lo);
    yr.hi = std::ceil(yr.hi);
  } else {
    const double pad = 0.04 * (yr.hi - yr.lo);
    yr.lo -= pad;
    yr.hi += pad;
  }
  return {xr, yr};
}

std::string tick_label(double v, double step) {
  const int decimals = step > 0.0 ? std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))) : 0;
  return fmt::format("{:.{}f}", v, decimals);
}

void text(cairo_t* cr, const std::string& s, double x, double y, double size, double align_x, double align_y) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  cairo_move_to(cr, x - align_x * e.width - e.x_bearing, y - align_y * e.height - e.y_bearing);
  cairo_show_text(cr, s.c_str());
}

void draw_panel(cairo_t* cr, const XyPanel& panel, double px0, int width, int height) {
  const double L = px0 + 72.0, R = px0 + width - 16.0, T = 34.0, B = height - 52.0;
  // Plain variables, not a structured binding: clang before 16 cannot capture a binding in a lambda.
  const std::pair<Range, Range> ranges = data_ranges(panel);
  const Range xr = ranges.first, yr = ranges.second;
  const auto X = [&](double x) { return L + (x - xr.lo) / (xr.hi - xr.lo) * (R - L); };
  const auto Y = [&](double v) {
    const double f = (v - yr.lo) / (yr.hi - yr.lo);
    return panel.invert_y ? T + f * (B - T) : B - f * (B - T);
  };

  // Grid and ticks.
  cairo_set_line_width(cr, 1.0);
  const std::vector<double> xt = nice_ticks(xr.lo, xr.hi, 6);
  std::vector<double> yt;
  if (panel.log_y) {
    const int decades = static_cast<int>(yr.hi - yr.lo);
    const int stride = std::max(1, (decades + 7) / 8);
    for (int d = static_cast<int>(yr.lo); d <= static_cast<int>(yr.hi); d += stride) yt.push_back(d);
  } else {
    yt = nice_ticks(yr.lo, yr.hi, 6);
  }
  cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
  for (double t : xt) {
    cairo_move_to(cr, std::round(X(t)) + 0.5, T);
    cairo_line_to(cr, std::round(X(t)) + 0.5, B);
  }
  for (double t : yt) {
    cairo_move_to(cr, L, std::round(Y(t)) + 0.5);
    cairo_line_to(cr, R, std::round(Y(t)) + 0.5);
  }
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_rectangle(cr, L + 0.5, T + 0.5, R - L, B - T);
  cairo_stroke(cr);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double t : xt) text(cr, tick_label(t, xstep), X(t), B + 6.0, 12.0, 0.5, 0.0);
  for (double t : yt)
    text(cr, panel.log_y ? fmt::format("1e{}", static_cast<int>(t)) : tick_label(t, ystep), L - 6.0, Y(t), 12.0, 1.0,
         0.5);
  text(cr, panel.xlabel, 0.5 * (L + R), B + 28.0, 13.0, 0.5, 0.0);
  text(cr, panel.title, 0.5 * (L + R), 10.0, 14.0, 0.5, 0.0);
  if (!panel.ylabel.empty()) {
    cairo_save(cr);
    cairo_translate(cr, px0 + 14.0, 0.5 * (T + B));
    cairo_rotate(cr, -0.5 * M_PI);
    text(cr, panel.ylabel, 0.0, 0.0, 13.0, 0.5, 0.5);
    cairo_restore(cr);
  }

  // Curves, clipped to the plot area.
  cairo_save(cr);
  cairo_rectangle(cr, L, T, R - L, B - T);
  cairo_clip(cr);
  for (std::size_t k = 0; k < panel.series.size(); ++k) {
    const XySeries& s = panel.series[k];
    const auto& c = kColours[k % kColours.size()];
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_set_line_width(cr, 1.6);
    bool pen = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      double y = s.y[i];
      const bool ok = std::isfinite(s.x[i]) && std::isfinite(y) && (!panel.log_y || y > 0.0);
      if (!ok) {
        pen = false;
        continue;
      }
      if (panel.log_y) y = std::log10(y);
      if (s.points) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, X(s.x[i]), Y(y), 1.6, 0.0, 2.0 * M_PI);
      } else if (pen) {
        cairo_line_to(cr, X(s.x[i]), Y(y));
      } else {
        cairo_move_to(cr, X(s.x[i]), Y(y));
        pen = true;
      }
    }
    if (s.points)
      cairo_fill(cr);
    else
      cairo_stroke(cr);
  }
  cairo_restore(cr);

  // Legend, top right inside the frame.
  double ly = T + 16.0;
  for (std::size_t k = 0; k < panel.series.size(); ++k) {
    if (panel.series[k].label.empty()) continue;
    const auto& c = kColours[k % kColours.size()];
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, R - 110.0, ly);
    cairo_line_to(cr, R - 86.0, ly);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    text(cr, panel.series[k].label, R - 80.0, ly, 12.0, 0.0, 0.5);
    ly += 18.0;
  }
}

}  // namespace

void write_xy_png(const std::filesystem::path& path, const std::vector<XyPanel>& panels, int panel_width,
                  int height) {
  const std::string where = path.string();
  if (panels.empty()) throw InputError(where, "a chart needs at least one panel");
  if (panel_width < 200 || height < 200 || panel_width > 8000 || height > 8000)
    throw InputError(where, fmt::format("chart size {} x {} per panel must be within 200 .. 8000 pixels", panel_width,
                                        height));
  for (const XyPanel& p : panels)
    for (const XySeries& s : p.series)
      if (s.x.size() != s.y.size())
        throw InputError(where, fmt::format("series '{}' has {} x and {} y values", s.label, s.x.size(), s.y.size()));
  const int width = panel_width * static_cast<int>(panels.size());
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw InputError(where, std::string("cannot create the image: ") +
                                cairo_status_to_string(cairo_surface_status(surface.get())));
  std::unique_ptr<cairo_t, ContextDeleter> ctx(cairo_create(surface.get()));
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  for (std::size_t k = 0; k < panels.size(); ++k)
    draw_panel(cr, panels[k], static_cast<double>(k) * panel_width, panel_width, height);
  cairo_surface_flush(surface.get());
  AtomicPath out(path);
  const cairo_status_t st = cairo_surface_write_to_png(surface.get(), out.temp().c_str());
  if (st != CAIRO_STATUS_SUCCESS) throw InputError(where, std::string("cannot write the PNG: ") + cairo_status_to_string(st));
  out.commit();
}

}  // namespace hymesh
