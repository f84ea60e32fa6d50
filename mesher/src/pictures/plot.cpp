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

// Boundary edges as polylines: an edge that starts where the previous one ended continues the
// line, and a point within a quarter pixel of the last one drawn is passed over (its line still
// ends at the chain's last point). A wall of 10^6 segments is then a few hundred segments on the
// page instead of 10^6 round-capped strokes, which cairo draws in minutes. Stroked in chunks:
// cairo's stroker slows down badly on one path of millions of segments.
class BoundaryPen {
public:
  explicit BoundaryPen(cairo_t* cr) : cr_(cr) { cairo_new_path(cr_); }
  void edge(Index a, Vec2 pa, Index b, Vec2 pb) {
    if (a != end_) {
      lift();
      cairo_move_to(cr_, pa.x, pa.y);
      drawn_ = pa;
      open_ = true;
    }
    end_ = b;
    end_px_ = pb;
    if (std::hypot(pb.x - drawn_.x, pb.y - drawn_.y) >= 0.25) draw_to_end();
    else pending_ = true;
  }
  // Ends the current line (at its last point) and strokes what the path holds.
  void lift() {
    if (pending_) draw_to_end();
    if (open_ || segments_ > 0) cairo_stroke(cr_);
    open_ = false;
    segments_ = 0;
    end_ = kNoIndex;
  }

private:
  static constexpr Index kNoIndex = -1;
  static constexpr int kChunk = 4096;
  void draw_to_end() {
    cairo_line_to(cr_, end_px_.x, end_px_.y);
    drawn_ = end_px_;
    pending_ = false;
    if (++segments_ == kChunk) {
      // Stroke and go on from the same point: the chunk's end is the next chunk's start.
      cairo_stroke(cr_);
      cairo_move_to(cr_, drawn_.x, drawn_.y);
      segments_ = 0;
    }
  }
  cairo_t* cr_;
  Index end_ = kNoIndex;  // the node the line ends at
  Vec2 end_px_{}, drawn_{};
  bool pending_ = false, open_ = false;
  int segments_ = 0;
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

namespace {

// Where things go in the picture: the plot area (below the title, left of the colour bar) and
// the window fitted into it.
struct Layout {
  int title_h = 0, bar_w = 0;
  int plot_w = 0, plot_h = 0, width = 0, height = 0;
  Transform tf{};
  // What the plot area shows, which is at least the window.
  double vx0 = 0.0, vx1 = 0.0, vy0 = 0.0, vy1 = 0.0;
};

Layout plan_layout(const std::string& where, const PlotWindow& win, const PlotOptions& opt,
                   bool scalar) {
  Layout l;
  l.title_h = opt.title.empty() ? 0 : 40;
  l.bar_w = scalar ? 150 : 0;
  if (opt.width < 32 + l.bar_w || opt.width > kMaxPixels)
    throw InputError(where, fmt::format("image width {} must be between {} and {}", opt.width,
                                        32 + l.bar_w, kMaxPixels));
  l.width = opt.width;
  l.plot_w = opt.width - l.bar_w;
  const double dx = win.xmax - win.xmin, dy = win.ymax - win.ymin;
  int height = opt.height;
  if (height == 0) {
    const double h = std::ceil(l.plot_w * dy / dx) + l.title_h;
    if (h > kMaxPixels)
      throw InputError(where, fmt::format("the window's aspect ratio gives an image {} pixels "
                                          "high; choose a wider window or give a height",
                                          h));
    height = std::max(32 + l.title_h, static_cast<int>(h));
  }
  if (height < 32 + l.title_h || height > kMaxPixels)
    throw InputError(where, fmt::format("image height {} must be between {} and {}", height,
                                        32 + l.title_h, kMaxPixels));
  l.height = height;
  l.plot_h = height - l.title_h;

  // The window fits the plot area with equal scales on both axes, centred.
  Transform& tf = l.tf;
  tf.scale = std::min(l.plot_w / dx, l.plot_h / dy);
  tf.ox = 0.5 * (l.plot_w - dx * tf.scale);
  tf.oy = l.title_h + 0.5 * (l.plot_h - dy * tf.scale);
  tf.xmin = win.xmin;
  tf.ymax = win.ymax;
  l.vx0 = win.xmin - tf.ox / tf.scale;
  l.vx1 = l.vx0 + l.plot_w / tf.scale;
  l.vy1 = win.ymax + (tf.oy - l.title_h) / tf.scale;
  l.vy0 = l.vy1 - l.plot_h / tf.scale;
  return l;
}

// The cells drawn and how: the pieces of write_mesh_png, in the order it draws them.
class Painter {
public:
  Painter(const Mesh& mesh, const PlotOptions& opt, const Layout& layout, cairo_surface_t* surface,
          cairo_t* cr)
      : mesh_(mesh), opt_(opt), l_(layout), tf_(layout.tf), surface_(surface), cr_(cr) {}

  // Cull: keep the cells whose bounding box meets the visible area. Cells under two pixels
  // across are "dense": their edges would only paint them solid, so they are filled instead of
  // stroked, which keeps whole views of 10^6-cell meshes fast.
  void cull() {
    const Index nc = mesh_.num_cells();
    visible_.reserve(static_cast<std::size_t>(nc));
    dense_.reserve(static_cast<std::size_t>(nc));
    const Index np = mesh_.num_points();
    const double dense_size = 2.0 / tf_.scale;
    for (Index c = 0; c < nc; ++c) {
      double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
      bool bad = mesh_.cell_size(c) < 2;
      for (Index v : mesh_.cell(c)) {
        if (v < 0 || v >= np) { bad = true; break; }
        const Vec2 p = mesh_.points[v];
        x0 = std::min(x0, p.x);
        x1 = std::max(x1, p.x);
        y0 = std::min(y0, p.y);
        y1 = std::max(y1, p.y);
      }
      if (bad || !(x1 >= l_.vx0 && x0 <= l_.vx1 && y1 >= l_.vy0 && y0 <= l_.vy1)) continue;
      visible_.push_back(c);
      dense_.push_back(std::max(x1 - x0, y1 - y0) < dense_size ? 1 : 0);
    }
  }
  std::size_t num_visible() const { return visible_.size(); }

  // Cells coloured by opt.scalar, edges on top; returns the value range of the colour bar.
  std::array<double, 2> fill_scalar() {
    double smin = std::numeric_limits<double>::infinity();
    double smax = -smin;
    for (double v : opt_.scalar)
      if (std::isfinite(v)) {
        smin = std::min(smin, v);
        smax = std::max(smax, v);
      }
    if (!(smax >= smin)) smin = smax = 0.0;
    // Cells filled one by one: without antialiasing their shared edges leave no seams.
    cairo_set_antialias(cr_, CAIRO_ANTIALIAS_NONE);
    for (Index c : visible_) {
      const double v = opt_.scalar[static_cast<std::size_t>(c)];
      if (std::isfinite(v))
        set_colour(cr_, scalar_colour(smax > smin ? (v - smin) / (smax - smin) : 0.5));
      else
        set_colour(cr_, {0.6, 0.6, 0.6});
      add_cell_path(c);
      cairo_fill(cr_);
    }
    cairo_set_antialias(cr_, CAIRO_ANTIALIAS_DEFAULT);
    if (opt_.edges) stroke_cells({0.1, 0.1, 0.1}, 0.5, [](Index) { return true; });
    return {smin, smax};
  }

  // One fill per region (cells do not overlap, so no seams); dense cells take the edge colour.
  void fill_regions() {
    const bool coloured = opt_.colour == PlotOptions::Colour::region;
    for (int r = 0; r < kNumRegions; ++r) {
      const auto region = static_cast<Region>(r);
      const Rgb fill = coloured ? to_unit(region_fill_rgb(region)) : Rgb{1.0, 1.0, 1.0};
      const Rgb edge = coloured ? to_unit(region_edge_rgb(region)) : Rgb{0.2, 0.2, 0.2};
      cairo_new_path(cr_);
      bool any = false;
      for (std::size_t i = 0; i < visible_.size(); ++i)
        if (region_of(visible_[i]) == region && dense_[i] == 0) {
          add_cell_path(visible_[i]);
          any = true;
        }
      if (any) {
        set_colour(cr_, fill);
        cairo_fill(cr_);
      }
      cairo_new_path(cr_);
      DenseCoverage cover(0, l_.title_h, l_.plot_w, l_.height);
      std::vector<double> dpx, dpy;
      for (std::size_t i = 0; i < visible_.size(); ++i) {
        if (region_of(visible_[i]) != region || dense_[i] == 0) continue;
        const auto nodes = mesh_.cell(visible_[i]);
        dpx.resize(nodes.size());
        dpy.resize(nodes.size());
        for (std::size_t k = 0; k < nodes.size(); ++k) {
          dpx[k] = tf_.px(mesh_.points[nodes[k]].x);
          dpy[k] = tf_.py(mesh_.points[nodes[k]].y);
        }
        cover.add(dpx, dpy);
      }
      cover.paint(surface_, opt_.edges ? edge : fill);
      if (opt_.edges) stroke_cells(edge, 1.0, [&](Index c) { return region_of(c) == region; });
    }
  }

  // Boundary edges, thicker, one colour per marker; returns which markers (the last entry: edges
  // without a known marker) have edges in view.
  std::vector<bool> draw_boundary(double boundary_width) {
    const Index np = mesh_.num_points();
    cairo_set_line_width(cr_, boundary_width);
    cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
    std::vector<bool> marker_drawn(mesh_.markers.size() + 1, false);
    for (std::size_t m = 0; m <= mesh_.markers.size(); ++m) {
      const int marker = m < mesh_.markers.size() ? static_cast<int>(m) : kNoMarker;
      set_colour(cr_, marker == kNoMarker ? Rgb{0.5, 0.5, 0.5} : kMarkerColours[m % kMarkerColours.size()]);
      BoundaryPen pen(cr_);
      for (const auto& e : mesh_.boundary) {
        const bool match = marker == kNoMarker
                               ? (e.marker < 0 || e.marker >= static_cast<int>(mesh_.markers.size()))
                               : e.marker == marker;
        if (!match || e.a < 0 || e.a >= np || e.b < 0 || e.b >= np) continue;
        const Vec2 a = mesh_.points[e.a], b = mesh_.points[e.b];
        if (std::max(a.x, b.x) < l_.vx0 || std::min(a.x, b.x) > l_.vx1 ||
            std::max(a.y, b.y) < l_.vy0 || std::min(a.y, b.y) > l_.vy1) {
          pen.lift();
          continue;
        }
        pen.edge(e.a, {tf_.px(a.x), tf_.py(a.y)}, e.b, {tf_.px(b.x), tf_.py(b.y)});
        marker_drawn[m] = true;
      }
      pen.lift();
    }
    return marker_drawn;
  }

  void draw_overlays() {
    if (opt_.overlay_polylines.empty()) return;
    cairo_set_line_width(cr_, std::max(1.0, 2.0 * opt_.line_width));
    cairo_set_source_rgb(cr_, 0, 0, 0);
    for (const auto& line : opt_.overlay_polylines) {
      if (line.size() < 2) continue;
      cairo_new_path(cr_);
      cairo_move_to(cr_, tf_.px(line[0].x), tf_.py(line[0].y));
      for (std::size_t i = 1; i < line.size(); ++i) cairo_line_to(cr_, tf_.px(line[i].x), tf_.py(line[i].y));
      cairo_stroke(cr_);
    }
  }

  // Marker legend in the top-left corner of the plot area.
  void draw_legend(const std::vector<bool>& marker_drawn, double boundary_width) {
    double y = l_.title_h + 22.0;
    int rows = 0;
    for (std::size_t m = 0; m < marker_drawn.size(); ++m) rows += marker_drawn[m] ? 1 : 0;
    if (rows == 0) return;
    double widest = 0.0;
    cairo_set_font_size(cr_, 14);
    for (std::size_t m = 0; m < marker_drawn.size(); ++m) {
      if (!marker_drawn[m]) continue;
      const std::string name = m == mesh_.markers.size() ? std::string("(no marker)") : mesh_.markers[m];
      cairo_text_extents_t ext;
      cairo_text_extents(cr_, name.c_str(), &ext);
      widest = std::max(widest, ext.x_advance);
    }
    cairo_set_source_rgba(cr_, 1, 1, 1, 0.85);
    cairo_rectangle(cr_, 6, l_.title_h + 6, 56 + widest, 20.0 * rows + 8);
    cairo_fill(cr_);
    for (std::size_t m = 0; m < marker_drawn.size(); ++m) {
      if (!marker_drawn[m]) continue;
      const bool unmarked = m == mesh_.markers.size();
      set_colour(cr_, unmarked ? Rgb{0.5, 0.5, 0.5} : kMarkerColours[m % kMarkerColours.size()]);
      cairo_set_line_width(cr_, boundary_width);
      cairo_move_to(cr_, 14, y - 5);
      cairo_line_to(cr_, 44, y - 5);
      cairo_stroke(cr_);
      cairo_set_source_rgb(cr_, 0, 0, 0);
      text(cr_, unmarked ? std::string("(no marker)") : mesh_.markers[m], 52, y, 14, 0.0);
      y += 20.0;
    }
  }

  // The window's extent, bottom left.
  void draw_extent() {
    const std::string extent = fmt::format("x [{:.6g}, {:.6g}]  y [{:.6g}, {:.6g}]  {} cells shown",
                                           l_.vx0, l_.vx1, l_.vy0, l_.vy1, visible_.size());
    cairo_set_font_size(cr_, 12);
    cairo_text_extents_t ext;
    cairo_text_extents(cr_, extent.c_str(), &ext);
    cairo_set_source_rgba(cr_, 1, 1, 1, 0.85);
    cairo_rectangle(cr_, 0, l_.height - 20, ext.x_advance + 12, 20);
    cairo_fill(cr_);
    cairo_set_source_rgb(cr_, 0, 0, 0);
    text(cr_, extent, 6, l_.height - 6, 12, 0.0);
  }

  void draw_colour_bar(double smin, double smax) {
    const double x0 = l_.plot_w + 20.0, bw = 28.0;
    const double y0 = l_.title_h + 50.0, y1 = l_.height - 40.0;
    constexpr int steps = 256;
    for (int i = 0; i < steps; ++i) {
      const double t = (i + 0.5) / steps;
      set_colour(cr_, scalar_colour(t));
      const double ya = y1 - (y1 - y0) * (i + 1) / steps, yb = y1 - (y1 - y0) * i / steps;
      cairo_rectangle(cr_, x0, ya, bw, yb - ya + 0.5);
      cairo_fill(cr_);
    }
    cairo_set_source_rgb(cr_, 0, 0, 0);
    cairo_set_line_width(cr_, 1.0);
    cairo_rectangle(cr_, x0, y0, bw, y1 - y0);
    cairo_stroke(cr_);
    text(cr_, fmt::format("{:.4g}", smax), x0 + bw + 6, y0 + 5, 13, 0.0);
    text(cr_, fmt::format("{:.4g}", smin), x0 + bw + 6, y1 + 5, 13, 0.0);
    // The label shrinks to fit the band beside the plot.
    const std::string label = opt_.scalar_name.empty() ? std::string("value") : opt_.scalar_name;
    double size = 14.0;
    cairo_set_font_size(cr_, size);
    cairo_text_extents_t ext;
    cairo_text_extents(cr_, label.c_str(), &ext);
    if (ext.width > l_.bar_w - 12.0) size *= (l_.bar_w - 12.0) / ext.width;
    text(cr_, label, l_.plot_w + 0.5 * l_.bar_w, l_.title_h + 30.0, size, 0.5);
  }

private:
  Region region_of(Index c) const {
    return static_cast<std::size_t>(c) < mesh_.cell_region.size() ? mesh_.cell_region[c]
                                                                   : Region::background;
  }

  void add_cell_path(Index c) {
    const auto nodes = mesh_.cell(c);
    cairo_move_to(cr_, tf_.px(mesh_.points[nodes[0]].x), tf_.py(mesh_.points[nodes[0]].y));
    for (std::size_t i = 1; i < nodes.size(); ++i)
      cairo_line_to(cr_, tf_.px(mesh_.points[nodes[i]].x), tf_.py(mesh_.points[nodes[i]].y));
    cairo_close_path(cr_);
  }

  // Edges of the non-dense cells, stroked in chunks: cairo's stroker slows down badly on one
  // path of millions of segments.
  template <class Wanted>
  void stroke_cells(Rgb colour, double alpha, Wanted&& wanted) {
    constexpr int kChunk = 4096;
    cairo_set_line_width(cr_, opt_.line_width);
    set_colour(cr_, colour, alpha);
    cairo_new_path(cr_);
    int in_path = 0;
    for (std::size_t i = 0; i < visible_.size(); ++i) {
      if (dense_[i] || !wanted(visible_[i])) continue;
      add_cell_path(visible_[i]);
      if (++in_path == kChunk) {
        cairo_stroke(cr_);
        in_path = 0;
      }
    }
    if (in_path > 0) cairo_stroke(cr_);
    cairo_new_path(cr_);
  }

  const Mesh& mesh_;
  const PlotOptions& opt_;
  const Layout& l_;
  const Transform& tf_;
  cairo_surface_t* surface_;
  cairo_t* cr_;
  std::vector<Index> visible_;
  std::vector<std::uint8_t> dense_;
};

}  // namespace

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
  const Layout l = plan_layout(where, win, opt, scalar);

  Surface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, l.width, l.height));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw InputError(where, std::string("cannot create the image: ") +
                                cairo_status_to_string(cairo_surface_status(surface.get())));
  Context ctx(cairo_create(surface.get()));
  cairo_t* cr = ctx.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  Painter paint(mesh, opt, l, surface.get(), cr);
  paint.cull();
  cairo_save(cr);
  cairo_rectangle(cr, 0, l.title_h, l.plot_w, l.plot_h);
  cairo_clip(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_BEVEL);
  std::array<double, 2> range{0.0, 1.0};
  if (scalar)
    range = paint.fill_scalar();
  else
    paint.fill_regions();
  const double boundary_width = std::max(1.5, 3.0 * opt.line_width);
  const std::vector<bool> marker_drawn = paint.draw_boundary(boundary_width);
  paint.draw_overlays();
  paint.draw_legend(marker_drawn, boundary_width);
  paint.draw_extent();
  cairo_restore(cr);

  if (!opt.title.empty()) {
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, opt.title, 0.5 * opt.width, 27, 20, 0.5);
  }
  if (scalar) paint.draw_colour_bar(range[0], range[1]);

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
