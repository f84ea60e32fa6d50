#include "hymesh/plot.hpp"

#include <algorithm>
#include <cairo.h>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"

namespace hymesh {

namespace {

constexpr int kMaxPixels = 20000;  // per side; larger pictures are almost surely a mistake

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

struct Rgb {
  double r, g, b;
};

Rgb to_unit(std::array<std::uint8_t, 3> c) { return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0}; }

// Boundary marker colours, dark enough to stand out on the light region fills.
constexpr std::array<Rgb, 6> kMarkerColours{{{0.0, 0.0, 0.0},
                                             {0.85, 0.37, 0.0},
                                             {0.45, 0.10, 0.60},
                                             {0.0, 0.50, 0.50},
                                             {0.55, 0.27, 0.07},
                                             {0.90, 0.0, 0.60}}};

// A perceptually ordered dark-blue -> teal -> green -> yellow map (in the spirit of viridis):
// piecewise linear through five stops.
Rgb scalar_colour(double t) {
  static constexpr std::array<Rgb, 5> stops{{{0.267, 0.005, 0.329},
                                             {0.231, 0.322, 0.545},
                                             {0.129, 0.569, 0.549},
                                             {0.369, 0.788, 0.384},
                                             {0.993, 0.906, 0.144}}};
  t = std::clamp(t, 0.0, 1.0) * static_cast<double>(stops.size() - 1);
  const auto i = std::min<std::size_t>(static_cast<std::size_t>(t), stops.size() - 2);
  const double f = t - static_cast<double>(i);
  const Rgb a = stops[i], b = stops[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

void set_colour(cairo_t* cr, Rgb c, double alpha = 1.0) { cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha); }

struct Transform {
  double scale, ox, oy, xmin, ymax;
  double px(double x) const { return ox + (x - xmin) * scale; }
  double py(double y) const { return oy + (ymax - y) * scale; }
};

// Cells under two pixels across, painted by their area instead of by cairo: each adds its area
// (in pixels) to the pixels its box covers, in proportion to the overlap, and a pixel then takes
// the colour by its covered fraction (at most 1), as an antialiased fill of cells that tile the
// plane would. cairo's scan conversion of the 10^6 tiny polygons of a whole view took seconds.
class DenseCoverage {
public:
  DenseCoverage(int x0, int y0, int x1, int y1)
      : x0_(x0), y0_(y0), w_(x1 - x0), h_(y1 - y0),
        cover_(static_cast<std::size_t>(std::max(0, w_)) * static_cast<std::size_t>(std::max(0, h_)), 0.0f) {}

  // The cell's outline in device pixels.
  void add(std::span<const double> px, std::span<const double> py) {
    const std::size_t n = px.size();
    double area2 = 0.0;
    double bx0 = px[0], bx1 = px[0], by0 = py[0], by1 = py[0];
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = (i + 1) % n;
      area2 += px[i] * py[j] - px[j] * py[i];
      bx0 = std::min(bx0, px[i]);
      bx1 = std::max(bx1, px[i]);
      by0 = std::min(by0, py[i]);
      by1 = std::max(by1, py[i]);
    }
    const double box = (bx1 - bx0) * (by1 - by0);
    if (!(box > 0.0) || !std::isfinite(box)) return;  // no area to paint
    const double density = 0.5 * std::abs(area2) / box;
    const int i0 = std::max(x0_, static_cast<int>(std::floor(bx0)));
    const int i1 = std::min(x0_ + w_ - 1, static_cast<int>(std::floor(bx1)));
    const int j0 = std::max(y0_, static_cast<int>(std::floor(by0)));
    const int j1 = std::min(y0_ + h_ - 1, static_cast<int>(std::floor(by1)));
    for (int j = j0; j <= j1; ++j) {
      const double oy = std::min(by1, j + 1.0) - std::max(by0, static_cast<double>(j));
      for (int i = i0; i <= i1; ++i) {
        const double ox = std::min(bx1, i + 1.0) - std::max(bx0, static_cast<double>(i));
        cover_[static_cast<std::size_t>(j - y0_) * static_cast<std::size_t>(w_) +
               static_cast<std::size_t>(i - x0_)] += static_cast<float>(density * ox * oy);
      }
    }
    any_ = true;
  }

  // Blends `colour` over the image surface by the covered fraction of each pixel.
  void paint(cairo_surface_t* surface, Rgb colour) const {
    if (!any_) return;
    cairo_surface_flush(surface);
    unsigned char* data = cairo_image_surface_get_data(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    const double c[3] = {255.0 * colour.r, 255.0 * colour.g, 255.0 * colour.b};
    for (int j = 0; j < h_; ++j) {
      auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(j + y0_) * stride);
      for (int i = 0; i < w_; ++i) {
        const float f = cover_[static_cast<std::size_t>(j) * static_cast<std::size_t>(w_) +
                               static_cast<std::size_t>(i)];
        if (!(f > 0.0f)) continue;
        const double a = std::min(1.0, static_cast<double>(f));
        std::uint32_t& pixel = row[i + x0_];
        std::uint32_t out = 0;
        for (int k = 0; k < 3; ++k) {
          const int shift = 16 - 8 * k;  // RGB24: 0x00RRGGBB
          const double old = static_cast<double>((pixel >> shift) & 0xffu);
          const auto v = static_cast<std::uint32_t>(std::lround(old + a * (c[k] - old)));
          out |= std::min<std::uint32_t>(v, 255u) << shift;
        }
        pixel = out;
      }
    }
    cairo_surface_mark_dirty(surface);
  }

private:
  int x0_, y0_, w_, h_;
  std::vector<float> cover_;
  bool any_ = false;
};

bool window_ok(const PlotWindow& w) {
  return std::isfinite(w.xmin) && std::isfinite(w.xmax) && std::isfinite(w.ymin) &&
         std::isfinite(w.ymax) && w.xmax > w.xmin && w.ymax > w.ymin;
}

void text(cairo_t* cr, const std::string& s, double x, double y, double size, double align_x) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  cairo_move_to(cr, x - align_x * ext.width - ext.x_bearing, y);
  cairo_show_text(cr, s.c_str());
}

}  // namespace

std::array<std::uint8_t, 3> region_fill_rgb(Region r) {
  switch (r) {
    case Region::viscous: return {178, 230, 178};
    case Region::stitch: return {184, 209, 250};
    case Region::background: break;
  }
  return {250, 190, 190};
}

std::array<std::uint8_t, 3> region_edge_rgb(Region r) {
  switch (r) {
    case Region::viscous: return {0, 100, 0};
    case Region::stitch: return {0, 50, 150};
    case Region::background: break;
  }
  return {150, 0, 0};
}

PlotWindow default_window(const Mesh& mesh) {
  PlotWindow w{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
               std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Vec2& p : mesh.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    w.xmin = std::min(w.xmin, p.x);
    w.xmax = std::max(w.xmax, p.x);
    w.ymin = std::min(w.ymin, p.y);
    w.ymax = std::max(w.ymax, p.y);
  }
  if (!(w.xmax >= w.xmin)) return {0.0, 1.0, 0.0, 1.0};
  double mx = 0.02 * (w.xmax - w.xmin), my = 0.02 * (w.ymax - w.ymin);
  const double m = std::max(mx, my);
  if (mx == 0.0) mx = m > 0.0 ? m : 0.5;
  if (my == 0.0) my = m > 0.0 ? m : 0.5;
  return {w.xmin - mx, w.xmax + mx, w.ymin - my, w.ymax + my};
}

void write_mesh_png(const std::filesystem::path& path, const Mesh& mesh, const PlotOptions& opt) {
  const std::string where = path.string();
  const PlotWindow win = opt.window ? *opt.window : default_window(mesh);
  if (!window_ok(win))
    throw InputError(where, fmt::format("bad plot window x [{}, {}], y [{}, {}]: need finite "
                                        "bounds with xmin < xmax and ymin < ymax",
                                        win.xmin, win.xmax, win.ymin, win.ymax));
  const bool scalar = opt.colour == PlotOptions::Colour::scalar;
  if (scalar && opt.scalar.size() != static_cast<std::size_t>(mesh.num_cells()))
    throw InputError(where, fmt::format("scalar colouring needs one value per cell: {} values for "
                                        "{} cells",
                                        opt.scalar.size(), mesh.num_cells()));
  if (!(opt.line_width > 0.0) || !std::isfinite(opt.line_width))
    throw InputError(where, fmt::format("line width {} must be positive", opt.line_width));
  const int title_h = opt.title.empty() ? 0 : 40;
  const int bar_w = scalar ? 150 : 0;
  if (opt.width < 32 + bar_w || opt.width > kMaxPixels)
    throw InputError(where, fmt::format("image width {} must be between {} and {}", opt.width,
                                        32 + bar_w, kMaxPixels));
  const int plot_w = opt.width - bar_w;
  const double dx = win.xmax - win.xmin, dy = win.ymax - win.ymin;
  int height = opt.height;
  if (height == 0) {
    const double h = std::ceil(plot_w * dy / dx) + title_h;
    if (h > kMaxPixels)
      throw InputError(where, fmt::format("the window's aspect ratio gives an image {} pixels "
                                          "high; choose a wider window or give a height",
                                          h));
    height = std::max(32 + title_h, static_cast<int>(h));
  }
  if (height < 32 + title_h || height > kMaxPixels)
    throw InputError(where, fmt::format("image height {} must be between {} and {}", height,
                                        32 + title_h, kMaxPixels));
  const int plot_h = height - title_h;

  // The window fits the plot area with equal scales on both axes, centred.
  Transform tf;
  tf.scale = std::min(plot_w / dx, plot_h / dy);
  tf.ox = 0.5 * (plot_w - dx * tf.scale);
  tf.oy = title_h + 0.5 * (plot_h - dy * tf.scale);
  tf.xmin = win.xmin;
  tf.ymax = win.ymax;
  // What the plot area shows, which is at least the window.
  const double vx0 = win.xmin - tf.ox / tf.scale, vx1 = vx0 + plot_w / tf.scale;
  const double vy1 = win.ymax + (tf.oy - title_h) / tf.scale, vy0 = vy1 - plot_h / tf.scale;

  Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, opt.width, height));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw InputError(where, std::string("cannot create the image: ") +
                                cairo_status_to_string(cairo_surface_status(surface.get())));
  Context ctx(cairo_create(surface.get()));
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  // Cull: keep the cells whose bounding box meets the visible area. Cells under two pixels
  // across are "dense": their edges would only paint them solid, so they are filled instead of
  // stroked, which keeps whole views of 10^6-cell meshes fast.
  const Index nc = mesh.num_cells();
  std::vector<Index> visible;
  std::vector<std::uint8_t> dense;
  visible.reserve(static_cast<std::size_t>(nc));
  dense.reserve(static_cast<std::size_t>(nc));
  const Index np = mesh.num_points();
  const double dense_size = 2.0 / tf.scale;
  for (Index c = 0; c < nc; ++c) {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    bool bad = mesh.cell_size(c) < 2;
    for (Index v : mesh.cell(c)) {
      if (v < 0 || v >= np) { bad = true; break; }
      const Vec2 p = mesh.points[v];
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
    if (bad || !(x1 >= vx0 && x0 <= vx1 && y1 >= vy0 && y0 <= vy1)) continue;
    visible.push_back(c);
    dense.push_back(std::max(x1 - x0, y1 - y0) < dense_size ? 1 : 0);
  }
  const auto region_of = [&](Index c) {
    return static_cast<std::size_t>(c) < mesh.cell_region.size() ? mesh.cell_region[c]
                                                                  : Region::background;
  };
  const auto add_cell_path = [&](Index c) {
    const auto nodes = mesh.cell(c);
    cairo_move_to(cr, tf.px(mesh.points[nodes[0]].x), tf.py(mesh.points[nodes[0]].y));
    for (std::size_t i = 1; i < nodes.size(); ++i)
      cairo_line_to(cr, tf.px(mesh.points[nodes[i]].x), tf.py(mesh.points[nodes[i]].y));
    cairo_close_path(cr);
  };

  // Edges of the non-dense cells, stroked in chunks: cairo's stroker slows down badly on one
  // path of millions of segments.
  const auto stroke_cells = [&](Rgb colour, double alpha, auto&& wanted) {
    constexpr int kChunk = 4096;
    cairo_set_line_width(cr, opt.line_width);
    set_colour(cr, colour, alpha);
    cairo_new_path(cr);
    int in_path = 0;
    for (std::size_t i = 0; i < visible.size(); ++i) {
      if (dense[i] || !wanted(visible[i])) continue;
      add_cell_path(visible[i]);
      if (++in_path == kChunk) {
        cairo_stroke(cr);
        in_path = 0;
      }
    }
    if (in_path > 0) cairo_stroke(cr);
    cairo_new_path(cr);
  };

  cairo_save(cr);
  cairo_rectangle(cr, 0, title_h, plot_w, plot_h);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_BEVEL);

  double smin = 0.0, smax = 1.0;
  if (scalar) {
    smin = std::numeric_limits<double>::infinity();
    smax = -smin;
    for (double v : opt.scalar)
      if (std::isfinite(v)) {
        smin = std::min(smin, v);
        smax = std::max(smax, v);
      }
    if (!(smax >= smin)) smin = smax = 0.0;
    // Cells filled one by one: without antialiasing their shared edges leave no seams.
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    for (Index c : visible) {
      const double v = opt.scalar[static_cast<std::size_t>(c)];
      if (std::isfinite(v))
        set_colour(cr, scalar_colour(smax > smin ? (v - smin) / (smax - smin) : 0.5));
      else
        set_colour(cr, {0.6, 0.6, 0.6});
      add_cell_path(c);
      cairo_fill(cr);
    }
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
    if (opt.edges) stroke_cells({0.1, 0.1, 0.1}, 0.5, [](Index) { return true; });
  } else {
    // One fill per region (cells do not overlap, so no seams); dense cells take the edge colour.
    const bool coloured = opt.colour == PlotOptions::Colour::region;
    for (int r = 0; r < kNumRegions; ++r) {
      const auto region = static_cast<Region>(r);
      const Rgb fill = coloured ? to_unit(region_fill_rgb(region)) : Rgb{1.0, 1.0, 1.0};
      const Rgb edge = coloured ? to_unit(region_edge_rgb(region)) : Rgb{0.2, 0.2, 0.2};
      cairo_new_path(cr);
      bool any = false;
      for (std::size_t i = 0; i < visible.size(); ++i)
        if (region_of(visible[i]) == region && dense[i] == 0) {
          add_cell_path(visible[i]);
          any = true;
        }
      if (any) {
        set_colour(cr, fill);
        cairo_fill(cr);
      }
      cairo_new_path(cr);
      DenseCoverage cover(0, title_h, plot_w, height);
      std::vector<double> dpx, dpy;
      for (std::size_t i = 0; i < visible.size(); ++i) {
        if (region_of(visible[i]) != region || dense[i] == 0) continue;
        const auto nodes = mesh.cell(visible[i]);
        dpx.resize(nodes.size());
        dpy.resize(nodes.size());
        for (std::size_t k = 0; k < nodes.size(); ++k) {
          dpx[k] = tf.px(mesh.points[nodes[k]].x);
          dpy[k] = tf.py(mesh.points[nodes[k]].y);
        }
        cover.add(dpx, dpy);
      }
      cover.paint(surface.get(), opt.edges ? edge : fill);
      if (opt.edges) stroke_cells(edge, 1.0, [&](Index c) { return region_of(c) == region; });
    }
  }

  // Boundary edges, thicker, one colour per marker.
  const double boundary_width = std::max(1.5, 3.0 * opt.line_width);
  cairo_set_line_width(cr, boundary_width);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  std::vector<bool> marker_drawn(mesh.markers.size() + 1, false);
  for (std::size_t m = 0; m <= mesh.markers.size(); ++m) {
    const int marker = m < mesh.markers.size() ? static_cast<int>(m) : kNoMarker;
    cairo_new_path(cr);
    bool any = false;
    for (const auto& e : mesh.boundary) {
      const bool match = marker == kNoMarker
                             ? (e.marker < 0 || e.marker >= static_cast<int>(mesh.markers.size()))
                             : e.marker == marker;
      if (!match || e.a < 0 || e.a >= np || e.b < 0 || e.b >= np) continue;
      const Vec2 a = mesh.points[e.a], b = mesh.points[e.b];
      if (std::max(a.x, b.x) < vx0 || std::min(a.x, b.x) > vx1 || std::max(a.y, b.y) < vy0 ||
          std::min(a.y, b.y) > vy1)
        continue;
      cairo_move_to(cr, tf.px(a.x), tf.py(a.y));
      cairo_line_to(cr, tf.px(b.x), tf.py(b.y));
      any = true;
    }
    if (!any) continue;
    marker_drawn[m] = true;
    set_colour(cr, marker == kNoMarker ? Rgb{0.5, 0.5, 0.5} : kMarkerColours[m % kMarkerColours.size()]);
    cairo_stroke(cr);
  }

  if (!opt.overlay_polylines.empty()) {
    cairo_set_line_width(cr, std::max(1.0, 2.0 * opt.line_width));
    cairo_set_source_rgb(cr, 0, 0, 0);
    for (const auto& line : opt.overlay_polylines) {
      if (line.size() < 2) continue;
      cairo_new_path(cr);
      cairo_move_to(cr, tf.px(line[0].x), tf.py(line[0].y));
      for (std::size_t i = 1; i < line.size(); ++i) cairo_line_to(cr, tf.px(line[i].x), tf.py(line[i].y));
      cairo_stroke(cr);
    }
  }

  // Marker legend in the top-left corner of the plot area.
  {
    double y = title_h + 22.0;
    int rows = 0;
    for (std::size_t m = 0; m < marker_drawn.size(); ++m) rows += marker_drawn[m] ? 1 : 0;
    if (rows > 0) {
      double widest = 0.0;
      cairo_set_font_size(cr, 14);
      for (std::size_t m = 0; m < marker_drawn.size(); ++m) {
        if (!marker_drawn[m]) continue;
        const std::string name = m == mesh.markers.size() ? std::string("(no marker)") : mesh.markers[m];
        cairo_text_extents_t ext;
        cairo_text_extents(cr, name.c_str(), &ext);
        widest = std::max(widest, ext.x_advance);
      }
      cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
      cairo_rectangle(cr, 6, title_h + 6, 56 + widest, 20.0 * rows + 8);
      cairo_fill(cr);
      for (std::size_t m = 0; m < marker_drawn.size(); ++m) {
        if (!marker_drawn[m]) continue;
        const bool unmarked = m == mesh.markers.size();
        set_colour(cr, unmarked ? Rgb{0.5, 0.5, 0.5} : kMarkerColours[m % kMarkerColours.size()]);
        cairo_set_line_width(cr, boundary_width);
        cairo_move_to(cr, 14, y - 5);
        cairo_line_to(cr, 44, y - 5);
        cairo_stroke(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        text(cr, unmarked ? std::string("(no marker)") : mesh.markers[m], 52, y, 14, 0.0);
        y += 20.0;
      }
    }
  }
  // The window's extent, bottom left.
  {
    const std::string extent = fmt::format("x [{:.6g}, {:.6g}]  y [{:.6g}, {:.6g}]  {} cells shown",
                                           vx0, vx1, vy0, vy1, visible.size());
    cairo_set_font_size(cr, 12);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, extent.c_str(), &ext);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_rectangle(cr, 0, height - 20, ext.x_advance + 12, 20);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, extent, 6, height - 6, 12, 0.0);
  }
  cairo_restore(cr);

  if (!opt.title.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, opt.title, 0.5 * opt.width, 27, 20, 0.5);
  }

  if (scalar) {
    const double x0 = plot_w + 20.0, bw = 28.0;
    const double y0 = title_h + 50.0, y1 = height - 40.0;
    constexpr int steps = 256;
    for (int i = 0; i < steps; ++i) {
      const double t = (i + 0.5) / steps;
      set_colour(cr, scalar_colour(t));
      const double ya = y1 - (y1 - y0) * (i + 1) / steps, yb = y1 - (y1 - y0) * i / steps;
      cairo_rectangle(cr, x0, ya, bw, yb - ya + 0.5);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, x0, y0, bw, y1 - y0);
    cairo_stroke(cr);
    text(cr, fmt::format("{:.4g}", smax), x0 + bw + 6, y0 + 5, 13, 0.0);
    text(cr, fmt::format("{:.4g}", smin), x0 + bw + 6, y1 + 5, 13, 0.0);
    // The label shrinks to fit the band beside the plot.
    const std::string label = opt.scalar_name.empty() ? std::string("value") : opt.scalar_name;
    double size = 14.0;
    cairo_set_font_size(cr, size);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, label.c_str(), &ext);
    if (ext.width > bar_w - 12.0) size *= (bar_w - 12.0) / ext.width;
    text(cr, label, plot_w + 0.5 * bar_w, title_h + 30.0, size, 0.5);
  }

  cairo_surface_flush(surface.get());
  AtomicPath out(path);
  const cairo_status_t st = cairo_surface_write_to_png(surface.get(), out.temp().c_str());
  if (st != CAIRO_STATUS_SUCCESS)
    throw InputError(where, std::string("cannot write the PNG: ") + cairo_status_to_string(st));
  out.commit();
}

}  // namespace hymesh

#if defined(__SANITIZE_ADDRESS__)
// Fontconfig (used by cairo's text) keeps its caches until exit, which LeakSanitizer reports as
// leaks in every program that draws a title. This hook of LeakSanitizer, linked in with the
// plotting code, silences exactly that library's allocations.
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }
#endif
