#pragma once
// PNG line charts (cairo) for the solver's histories and wall pressure: one or more panels side
// by side, each with its own axes (linear or log10 y, optionally inverted), 1-2-5 ticks, a grid,
// and one curve or point set per series with a legend. Written in-process so that `hymesh solve`
// does not pay a Python interpreter and matplotlib start-up per picture. Files are written
// atomically.
#include <filesystem>
#include <string>
#include <vector>

namespace hymesh {

struct XySeries {
  std::string label;       // legend entry (empty: none)
  std::vector<double> x, y;  // same length; non-finite points (and y <= 0 on a log axis) are skipped
  bool points = false;     // dots instead of a polyline
};

struct XyPanel {
  std::string title, xlabel, ylabel;
  bool log_y = false;
  bool invert_y = false;  // larger y downward (pressure coefficients, negative up)
  std::vector<XySeries> series;
};

// Axis ticks covering [lo, hi] with a 1, 2 or 5 times a power of ten step, about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

// Throws InputError for an empty panel list, series with x and y of different lengths, a bad
// size, or when the file cannot be written. A panel without drawable points gets empty axes.
void write_xy_png(const std::filesystem::path& path, const std::vector<XyPanel>& panels, int panel_width = 600,
                  int height = 480);

}  // namespace hymesh
