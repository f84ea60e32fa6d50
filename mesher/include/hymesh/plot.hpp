#pragma once
// PNG pictures of a mesh (cairo): cells filled by region (as the thesis's figures: viscous green,
// background red, stitch blue, light fills with dark edges) or by a per-cell scalar with a colour
// bar, boundary edges drawn thicker in a colour per marker, optional title and overlay polylines.
// Cells whose bounding box misses the window are culled, so zoomed views of 10^6-cell meshes are
// fast; cells under two pixels across are painted by their area coverage of each pixel (in the
// region's edge colour) instead of through cairo, so whole views of them are too. The file is
// written atomically.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hymesh/mesh.hpp"

namespace hymesh {

struct PlotWindow {
  double xmin, xmax, ymin, ymax;
};

struct PlotOptions {
  std::optional<PlotWindow> window;  // default: the mesh's bounding box with a small margin
  int width = 1600;                  // pixels
  int height = 0;                    // 0: from the window's aspect ratio
  std::string title;
  enum class Colour { region, scalar, none } colour = Colour::region;
  std::vector<double> scalar;  // one value per cell, when colour == Colour::scalar
  std::string scalar_name;     // colour-bar label
  bool edges = true;           // draw cell edges
  double line_width = 0.6;     // cell edge width in pixels; boundary edges are drawn 3x thicker
  std::vector<std::vector<Vec2>> overlay_polylines;  // drawn on top in black
};

// The window write_mesh_png uses when options.window is empty: the bounding box of the points,
// widened by 2% on every side.
PlotWindow default_window(const Mesh& mesh);

// Throws InputError for a bad window (empty or not finite), a bad size, a scalar array of the wrong
// length, or when the file cannot be written.
void write_mesh_png(const std::filesystem::path& path, const Mesh& mesh, const PlotOptions& options);

// The fill and edge colours of a region's cells, 8-bit RGB (light fills, dark edges).
std::array<std::uint8_t, 3> region_fill_rgb(Region r);
std::array<std::uint8_t, 3> region_edge_rgb(Region r);

}  // namespace hymesh
