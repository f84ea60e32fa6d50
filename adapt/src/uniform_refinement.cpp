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

RawLoop split_loop(const LoopFile& source, std::span<const Index> pieces, double corner_deg) {
  if (source.loops.size() != 1)
    throw InputError(source.path,
                     fmt::format("splitting segments needs one loop per file, found {}",
                                 source.loops.size()));
  const RawLoop& loop = source.loops.front();
  if (pieces.size() != loop.points.size())
    throw InputError(source.path,
                     fmt::format("{} segment counts for a loop of {} segments", pieces.size(),
                                 loop.points.size()));
  for (std::size_t i = 0; i < pieces.size(); ++i)
    if (pieces[i] < 1)
      throw InputError(file_line(source.path, loop.lines[i]),
                       fmt::format("segment split into {} pieces", pieces[i]));
  RawLoop out;
  try {
    out.points = corner_deg > 0.0 ? split_loop_on_curve(loop.points, pieces, corner_deg)
                                  : split_loop_segments(loop.points, pieces);
  } catch (const InputError& e) {
    throw InputError(source.path, e.what());  // the curve's complaint, named by its file
  }
  out.lines.reserve(out.points.size());
  out.segment_names.reserve(out.points.size());
  for (std::size_t i = 0; i < loop.points.size(); ++i)
    for (Index j = 0; j < pieces[i]; ++j) {
      out.lines.push_back(loop.lines[i]);
      out.segment_names.push_back(loop.segment_names[i]);
    }
  return out;
}

void write_loop_file(const std::filesystem::path& out, const RawLoop& loop, std::string_view how) {
  write_file_atomically(out, [&](std::ostream& os) {
    os << fmt::format("# {}\n", how);
    // A name on a point names the segment starting there and the following unnamed ones (the
    // reader's rule), so a name is written where it changes.
    std::string current;
    for (std::size_t k = 0; k < loop.points.size(); ++k) {
      os << fmt::format("{:.17g} {:.17g}", loop.points[k].x, loop.points[k].y);
      if (loop.segment_names[k] != current && !loop.segment_names[k].empty())
        os << ' ' << loop.segment_names[k];
      current = loop.segment_names[k];
      os << '\n';
    }
  });
}

namespace {

RawLoop uniformly_split_loop(const LoopFile& source, int m, double corner_deg) {
  const std::size_t n = source.loops.empty() ? 0 : source.loops.front().points.size();
  return split_loop(source, std::vector<Index>(n, static_cast<Index>(m)), corner_deg);
}

}  // namespace

Case uniformly_refined_case(const Case& base, int m, double corner_deg) {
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
  for (CaseBody& b : c.bodies) {
    b.loop = uniformly_split_loop(body_loops(b), m, corner_deg);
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
      c.outer.loop = uniformly_split_loop(outer_loops(c.outer), m, 0.0);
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
