#include "hymesh/uniform_refinement.hpp"

#include <cmath>
#include <fmt/format.h>
#include <ostream>

#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/geometry_io.hpp"
#include "hymesh/loop_curve.hpp"

namespace hymesh {

namespace {
constexpr double kSourceShrink = 1e-6;
}  // namespace

std::vector<Vec2> split_loop_segments(const std::vector<Vec2>& points, int m) {
  return split_loop_segments(points,
                             std::vector<Index>(points.size(), static_cast<Index>(m)));
}

std::vector<Vec2> split_loop_segments(const std::vector<Vec2>& points,
                                      std::span<const Index> pieces) {
  std::vector<Vec2> out;
  const std::size_t n = points.size();
  std::size_t total = 0;
  for (std::size_t i = 0; i < n; ++i) total += static_cast<std::size_t>(pieces[i]);
  out.reserve(total);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = points[i], b = points[(i + 1) % n];
    const Index m = pieces[i];
    out.push_back(a);
    for (Index k = 1; k < m; ++k)
      out.push_back(a + (static_cast<double>(k) / static_cast<double>(m)) * (b - a));
  }
  return out;
}

void write_split_loop_file(const std::filesystem::path& source, std::span<const Index> pieces,
                           const std::filesystem::path& out, std::string_view how, double corner_deg) {
  const LoopFile f = read_loop_file(source);
  if (f.loops.size() != 1)
    throw InputError(source.string(),
                     fmt::format("splitting segments needs one loop per file, found {}",
                                 f.loops.size()));
  const RawLoop& loop = f.loops.front();
  if (pieces.size() != loop.points.size())
    throw InputError(source.string(),
                     fmt::format("{} segment counts for a loop of {} segments", pieces.size(),
                                 loop.points.size()));
  for (std::size_t i = 0; i < pieces.size(); ++i)
    if (pieces[i] < 1)
      throw InputError(file_line(source.string(), loop.lines[i]),
                       fmt::format("segment split into {} pieces", pieces[i]));
  std::vector<Vec2> split;
  try {
    split = corner_deg > 0.0 ? split_loop_on_curve(loop.points, pieces, corner_deg)
                             : split_loop_segments(loop.points, pieces);
  } catch (const InputError& e) {
    throw InputError(source.string(), e.what());  // the curve's complaint, named by its file
  }
  write_file_atomically(out, [&](std::ostream& os) {
    os << fmt::format("# {} {}\n", source.filename().string(), how);
    std::size_t k = 0;
    for (std::size_t i = 0; i < loop.points.size(); ++i)
      for (Index j = 0; j < pieces[i]; ++j, ++k) {
        os << fmt::format("{:.17g} {:.17g}", split[k].x, split[k].y);
        if (j == 0 && !loop.segment_names[i].empty()) os << ' ' << loop.segment_names[i];
        os << '\n';
      }
  });
}

namespace {

std::filesystem::path write_uniformly_split_loop_file(const std::filesystem::path& file, int m,
                                                      const std::filesystem::path& dir, double corner_deg) {
  const std::size_t n = read_loop_file(file).loops.front().points.size();
  const std::filesystem::path out = dir / fmt::format("{}_x{}.dat", file.stem().string(), m);
  write_split_loop_file(file, std::vector<Index>(n, static_cast<Index>(m)), out,
                        fmt::format("with every segment split into {} (hymesh adapt --uniform){}", m,
                                    corner_deg > 0.0 ? ", new points on the loop's curve" : ""),
                        corner_deg);
  return out;
}

}  // namespace

Case uniformly_refined_case(const Case& base, int m, const std::filesystem::path& dir, double corner_deg) {
  // The split-tree only halves: a level that is not a power of two would round the background's
  // spacing to the next power of two below while the surface took the exact factor.
  if (m < 1 || (m & (m - 1)) != 0)
    throw InputError("uniform refinement",
                     fmt::format("level {} must be a power of two (1, 2, 4, ...)", m));
  if (!base.spacing_meshes.empty())
    throw InputError(base.file.string(),
                     "uniform refinement cannot scale the spacing of a [[spacing_mesh]]");
  Case c = base;
  if (m == 1) return c;
  std::filesystem::create_directories(dir);
  for (CaseBody& b : c.bodies) {
    b.file = write_uniformly_split_loop_file(b.file, m, dir, corner_deg);
    b.first_height /= m;
    b.growth /= m;
  }
  switch (c.outer.kind) {
    case OuterBoundary::Kind::circle:
      c.outer.segments = (c.outer.segments > 0 ? c.outer.segments : 128) * m;
      break;
    case OuterBoundary::Kind::box:
      c.outer.segments = (c.outer.segments > 0 ? c.outer.segments : 16) * m;
      break;
    case OuterBoundary::Kind::file:
      c.outer.file = write_uniformly_split_loop_file(c.outer.file, m, dir, 0.0);
      break;
  }
  c.viscous.max_layers *= m;
  c.mesh.tree.min_spacing /= m;
  if (std::isfinite(c.mesh.tree.max_spacing)) c.mesh.tree.max_spacing /= m;
  for (SpacingBox& s : c.spacing_boxes) {
    s.h_along /= m;
    s.h_across /= m;
  }
  return c;
}

std::vector<MetricSource> scaled_mesh_sources(const Mesh& base, double factor) {
  if (!(factor > 0.0) || !std::isfinite(factor))
    throw InputError("uniform refinement", fmt::format("spacing factor {} must be positive", factor));
  const double s = 1.0 / (factor * factor);
  std::vector<MetricSource> out;
  out.reserve(static_cast<std::size_t>(base.num_cells()));
  const bool regions = base.cell_region.size() == static_cast<std::size_t>(base.num_cells());
  for (Index c = 0; c < base.num_cells(); ++c) {
    if (regions && base.cell_region[c] == Region::viscous) continue;
    Metric mc = implied_metric(base, c);
    if (!is_spd(mc)) continue;
    mc.a *= s;
    mc.b *= s;
    mc.c *= s;
    Box box;
    for (const Index v : base.cell(c)) box.include(base.points[v]);
    // Shrunk by a relative hair: the tree refines every leaf that touches a source's closed box,
    // so the full box would also refine the leaves beyond the cell's edges (level 1 then came
    // out with 25,293 cells instead of the base mesh's 17,963).
    const double sx = kSourceShrink * box.width(), sy = kSourceShrink * box.height();
    box.lo = {box.lo.x + sx, box.lo.y + sy};
    box.hi = {box.hi.x - sx, box.hi.y - sy};
    out.push_back({mc, box});
  }
  return out;
}

}  // namespace hymesh
