#include "hymesh/surface_spacing.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <deque>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/geometry.hpp"
#include "hymesh/geometry_io.hpp"
#include "hymesh/loop_curve.hpp"
#include "hymesh/uniform_refinement.hpp"

namespace hymesh {

namespace {

// Relative slack of the ceil: a segment whose metric length is 2 up to round-off is two pieces.
constexpr double kCeilSlack = 1e-6;
// A mesh point lies on a segment within this fraction of the segment's length.
constexpr double kOnSegment = 1e-9;

std::uint64_t edge_key(Index a, Index b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// The loop of a body as the mesher places it (case_file.cpp build_geometry: scale, rotation,
// translation, in that order).
std::vector<Vec2> placed_points(const CaseBody& b, const std::vector<Vec2>& raw) {
  const double t = b.rotation_deg * (std::numbers::pi / 180.0), ct = std::cos(t), st = std::sin(t);
  std::vector<Vec2> out;
  out.reserve(raw.size());
  for (const Vec2& p : raw) {
    const Vec2 q = b.scale * p;
    out.push_back(Vec2{ct * q.x - st * q.y, st * q.x + ct * q.y} + b.translation);
  }
  return out;
}

}  // namespace

SegmentMetric measure_segments(const Mesh& mesh, std::span<const Metric> metric,
                               std::span<const Vec2> loop, double corner_deg, bool chords) {
  if (metric.size() != static_cast<std::size_t>(mesh.num_cells()))
    throw InputError("surface spacing", fmt::format("{} metrics for a mesh of {} cells",
                                                    metric.size(), mesh.num_cells()));
  const std::size_t n = loop.size();
  SegmentMetric out;
  out.metric_length.assign(n, std::numeric_limits<double>::quiet_NaN());
  out.normal_spacing.assign(n, std::numeric_limits<double>::infinity());
  if (n < 3 || mesh.boundary.empty()) return out;

  // The cell each boundary edge bounds: the boundary edge a -> b has the domain on its left, so
  // it is an edge of the cell that lists a -> b counter-clockwise.
  std::unordered_map<std::uint64_t, Index> edge_of;
  edge_of.reserve(mesh.boundary.size() * 2);
  for (std::size_t e = 0; e < mesh.boundary.size(); ++e)
    edge_of.emplace(edge_key(mesh.boundary[e].a, mesh.boundary[e].b), static_cast<Index>(e));
  std::vector<Index> cell_of(mesh.boundary.size(), kNoCell);
  for (Index c = 0; c < mesh.num_cells(); ++c) {
    const auto nodes = mesh.cell(c);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const auto it = edge_of.find(edge_key(nodes[k], nodes[(k + 1) % nodes.size()]));
      if (it != edge_of.end()) cell_of[static_cast<std::size_t>(it->second)] = c;
    }
  }

  // Segments' boxes for a cheap rejection before the distance test.
  std::vector<Box> boxes(n);
  std::vector<double> tol(n);
  const std::vector<char> corners = corner_deg > 0.0 ? loop_corners(loop, corner_deg) : std::vector<char>{};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = loop[i], b = loop[(i + 1) % n];
    tol[i] = kOnSegment * norm(b - a);
    if (corner_deg > 0.0)
      for (double s : {0.25, 0.5, 0.75})
        tol[i] = std::max(tol[i], 1.5 * distance_to_segment(loop_curve_point(loop, corners, i, s), a, b));
    boxes[i].include(a);
    boxes[i].include(b);
    boxes[i].lo = {boxes[i].lo.x - tol[i], boxes[i].lo.y - tol[i]};
    boxes[i].hi = {boxes[i].hi.x + tol[i], boxes[i].hi.y + tol[i]};
  }
  auto inside = [](const Box& bx, Vec2 p) {
    return p.x >= bx.lo.x && p.x <= bx.hi.x && p.y >= bx.lo.y && p.y <= bx.hi.y;
  };
  // Segment i seen along d in the metric of cell c: its metric length grows by |d|_M, its normal
  // spacing is the smallest the cells beside it ask for across d.
  const auto add_to_segment = [&](std::size_t i, Index c, Vec2 d) {
    const Metric& m = metric[static_cast<std::size_t>(c)];
    const double l = metric_length(m, d);
    if (!std::isfinite(l))
      throw InputError("surface spacing", fmt::format("cell {} has a non-finite metric at the boundary", c));
    double& total = out.metric_length[i];
    total = std::isnan(total) ? l : total + l;
    const Vec2 t = normalized(d);
    out.normal_spacing[i] = std::min(out.normal_spacing[i], 1.0 / metric_length(m, {-t.y, t.x}));
  };
  std::vector<char> matched(mesh.boundary.size(), 0);
  for (std::size_t e = 0; e < mesh.boundary.size(); ++e) {
    const Index c = cell_of[e];
    if (c == kNoCell) continue;
    const Vec2 p = mesh.points[mesh.boundary[e].a], q = mesh.points[mesh.boundary[e].b];
    for (std::size_t i = 0; i < n; ++i) {
      if (!inside(boxes[i], p) || !inside(boxes[i], q)) continue;
      const Vec2 a = loop[i], b = loop[(i + 1) % n];
      if (distance_to_segment(p, a, b) > tol[i] || distance_to_segment(q, a, b) > tol[i]) continue;
      add_to_segment(i, c, q - p);
      matched[e] = 1;
      break;
    }
  }
  if (!chords) return out;
  // Edges from one loop vertex to another across several segments (a previous cycle merged
  // them): each segment they span is measured, along its own direction, in the metric of the
  // cell beside the chord. The shorter way round the loop is the spanned one.
  const auto vertex_at = [&](Vec2 p) -> std::ptrdiff_t {
    for (std::size_t i = 0; i < n; ++i)
      if (norm(p - loop[i]) <= std::min(tol[i], tol[(i + n - 1) % n])) return static_cast<std::ptrdiff_t>(i);
    return -1;
  };
  for (std::size_t e = 0; e < mesh.boundary.size(); ++e) {
    const Index c = cell_of[e];
    if (matched[e] || c == kNoCell) continue;
    const std::ptrdiff_t ia = vertex_at(mesh.points[mesh.boundary[e].a]);
    const std::ptrdiff_t ib = ia < 0 ? -1 : vertex_at(mesh.points[mesh.boundary[e].b]);
    if (ib < 0 || ia == ib) continue;
    const std::size_t forward = static_cast<std::size_t>((ib - ia + static_cast<std::ptrdiff_t>(n)) % static_cast<std::ptrdiff_t>(n));
    const std::size_t span = std::min(forward, n - forward);
    const std::size_t first = forward <= n - forward ? static_cast<std::size_t>(ia) : static_cast<std::size_t>(ib);
    for (std::size_t k = 0; k < span; ++k) {
      const std::size_t i = (first + k) % n;
      add_to_segment(i, c, loop[(i + 1) % n] - loop[i]);
    }
  }
  return out;
}

std::vector<Index> segment_pieces(std::span<const Vec2> loop, std::span<const double> metric_length,
                                  const SurfaceSpacingOptions& options) {
  if (!(options.gradation > 1.0) || !std::isfinite(options.gradation))
    throw InputError("surface spacing",
                     fmt::format("gradation {} must be above 1", options.gradation));
  const std::size_t n = loop.size();
  if (metric_length.size() != n)
    throw InputError("surface spacing", fmt::format("{} metric lengths for {} segments",
                                                    metric_length.size(), n));
  std::vector<double> len(n);
  for (std::size_t i = 0; i < n; ++i) len[i] = norm(loop[(i + 1) % n] - loop[i]);
  auto checked = [&](std::size_t i, double pieces) {
    if (pieces > static_cast<double>(options.max_pieces))
      throw InputError("surface spacing",
                       fmt::format("segment {} would need {:.0f} pieces (more than {})", i,
                                   pieces, options.max_pieces));
    return static_cast<Index>(pieces);
  };
  // The spacing each segment asks for, never coarser than the segment itself.
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double l = metric_length[i];
    h[i] = len[i];
    if (std::isnan(l)) continue;
    if (l < 0.0 || !std::isfinite(l))
      throw InputError("surface spacing", fmt::format("segment {} has metric length {}", i, l));
    if (l > 1.0) h[i] = len[i] / l;
  }
  // Graded as a continuous spacing along the loop, then made whole pieces: grading the piece
  // counts themselves cannot go below a ratio of 2 between one and two pieces, so with a limit
  // under 2 a single split would spread round the whole loop. The worklist revisits a segment
  // only when a neighbour's spacing shrank; spacings only shrink and never below the finest
  // asked for, so it ends.
  std::deque<std::size_t> work;
  std::vector<char> queued(n, 1);
  for (std::size_t i = 0; i < n; ++i) work.push_back(i);
  while (!work.empty() && n > 1) {
    const std::size_t i = work.front();
    work.pop_front();
    queued[i] = 0;
    for (const std::size_t j : {(i + n - 1) % n, (i + 1) % n}) {
      // The original polygon's own ratio is allowed where it exceeds the limit.
      const double allowed = std::max(options.gradation, len[j] / len[i]) * h[i];
      if (h[j] <= allowed * (1.0 + 1e-12)) continue;
      h[j] = allowed;
      if (!queued[j]) {
        queued[j] = 1;
        work.push_back(j);
      }
    }
  }
  std::vector<Index> pieces(n);
  for (std::size_t i = 0; i < n; ++i)
    pieces[i] = checked(i, std::max(1.0, std::ceil(len[i] / h[i] - kCeilSlack)));
  return pieces;
}

std::vector<double> turn_pieces(std::span<const Vec2> loop, double corner_deg, double max_turn_deg) {
  if (!(max_turn_deg > 0.0) || !std::isfinite(max_turn_deg))
    throw InputError("surface spacing", fmt::format("turning limit {} deg must be positive", max_turn_deg));
  const std::size_t n = loop.size();
  std::vector<double> turn = loop_turning_deg(loop);
  const std::vector<char> corners = loop_corners(loop, corner_deg);
  for (std::size_t i = 0; i < n; ++i)
    if (corners[i]) turn[i] = 0.0;
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = 0.5 * (turn[i] + turn[(i + 1) % n]) / max_turn_deg;
  return out;
}

std::vector<double> metric_first_height_factors(std::span<const Vec2> loop, std::span<const Index> pieces,
                                                std::span<const double> normal_spacing,
                                                double first_height, double ratio) {
  const std::size_t n = loop.size();
  if (pieces.size() != n || normal_spacing.size() != n)
    throw InputError("surface spacing", fmt::format("{} pieces and {} normal spacings for {} segments",
                                                    pieces.size(), normal_spacing.size(), n));
  if (!(first_height > 0.0) || !std::isfinite(first_height))
    throw InputError("surface spacing",
                     fmt::format("the first height must be a positive number, got {}", first_height));
  std::vector<double> piece(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (pieces[i] < 1) throw InputError("surface spacing", fmt::format("segment {} has {} pieces", i, pieces[i]));
    piece[i] = norm(loop[(i + 1) % n] - loop[i]) / static_cast<double>(pieces[i]);
  }
  // The factor a spacing s asks for where the wall's pieces are `along` long; 1 where the
  // metric did not reach the segment (s infinite).
  const auto factor = [&](double s, double along) {
    if (!std::isfinite(s)) return 1.0;
    return std::max(1.0, std::min(s, along) / first_height);
  };
  std::vector<double> g;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t im = (i + n - 1) % n;
    g.push_back(factor(std::min(normal_spacing[im], normal_spacing[i]), std::min(piece[im], piece[i])));
    for (Index j = 1; j < pieces[i]; ++j) g.push_back(factor(normal_spacing[i], piece[i]));
  }
  grade_layer_factors(g, ratio);
  return g;
}

std::vector<Index> merged_outer_points(std::span<const Vec2> loop, std::span<const double> metric_length,
                                       std::span<const char> mergeable, double corner_deg, double gradation) {
  const std::size_t n = loop.size();
  if (metric_length.size() != n || mergeable.size() != n)
    throw InputError("surface spacing", fmt::format("{} metric lengths and {} merge flags for {} segments",
                                                    metric_length.size(), mergeable.size(), n));
  if (!(gradation > 1.0) || !std::isfinite(gradation))
    throw InputError("surface spacing", fmt::format("the merge gradation must be > 1, got {}", gradation));
  for (std::size_t i = 0; i < n; ++i)
    if (metric_length[i] < 0.0)
      throw InputError("surface spacing", fmt::format("segment {} has a negative metric length {}", i, metric_length[i]));
  std::vector<Index> kept;
  if (n < 3) {
    for (std::size_t i = 0; i < n; ++i) kept.push_back(static_cast<Index>(i));
    return kept;
  }
  const auto may_merge = [&](std::size_t i) { return mergeable[i] && !std::isnan(metric_length[i]); };
  std::vector<char> fixed(n, 0);
  fixed[0] = 1;
  const std::vector<double> turn = loop_turning_deg(loop);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t im = (i + n - 1) % n;
    if (!may_merge(im) || !may_merge(i) || turn[i] > corner_deg) fixed[i] = 1;
  }
  // Walk from each kept point to the next, grouping segments; a group never passes a kept point.
  std::size_t i = 0;
  double previous = 1.0;  // segments in the group before (1 after a kept point's single segment)
  while (i < n) {
    kept.push_back(static_cast<Index>(i));
    if (!may_merge(i)) {
      ++i;
      previous = 1.0;
      continue;
    }
    const double cap = std::ceil(gradation * previous - 1e-9);
    double length = metric_length[i];
    std::size_t k = 1;
    while (i + k < n && !fixed[i + k] && static_cast<double>(k + 1) <= cap &&
           length + metric_length[i + k] <= 1.0)
      length += metric_length[i + k], ++k;
    previous = static_cast<double>(k);
    i += k;
    if (i < n && fixed[i]) previous = 1.0;
  }
  return kept;
}

void grade_layer_factors(std::vector<double>& factors, double ratio) {
  if (!(ratio > 1.0) || !std::isfinite(ratio))
    throw InputError("surface spacing", fmt::format("the layer factor gradation must be > 1, got {}", ratio));
  const std::size_t n = factors.size();
  if (n < 2) return;
  // Each sweep goes twice round the closed loop, so a small factor spreads across the wrap from
  // the last point to the first; factors only fall, so the passes end.
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 1; k <= 2 * n; ++k) {
      double& f = factors[k % n];
      const double limit = ratio * factors[(k - 1) % n];
      if (f > limit) f = limit, changed = true;
    }
    for (std::size_t k = 2 * n; k-- > 0;) {
      double& f = factors[k % n];
      const double limit = ratio * factors[(k + 1) % n];
      if (f > limit) f = limit, changed = true;
    }
  }
}

namespace {

// Body b's wall split where the metric asks, with its layer and first-height factors; the
// body's figures go into st, its normal spacings and first-height factors onto the two lists.
void split_body_wall(CaseBody& b, const Mesh& mesh, std::span<const Metric> metric,
                     const SurfaceSpacingOptions& options, SurfaceSpacingStats& st,
                     std::vector<double>& normal, std::vector<double>& height_factors) {
  if (b.first_height > 0.0) st.first_height = std::min(st.first_height, b.first_height);
  const LoopFile f = body_loops(b);
  if (f.loops.size() != 1)
    throw InputError(b.file.string(),
                     fmt::format("metric surface spacing needs one loop per body file, found {}",
                                 f.loops.size()));
  const std::vector<Vec2> placed = placed_points(b, f.loops.front().points);
  SegmentMetric sm = measure_segments(mesh, metric, placed, options.curve_corner_deg);
  std::vector<Index> first(placed.size(), 1);
  std::vector<char> turned(placed.size(), 0);
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const double l = sm.metric_length[i];
    if (std::isnan(l)) {
      ++st.unmeasured_segments;
      continue;
    }
    first[i] = static_cast<Index>(std::max(1.0, std::ceil(l - kCeilSlack)));
    normal.push_back(sm.normal_spacing[i]);
  }
  if (options.max_turn_deg > 0.0) {
    if (!(options.curve_corner_deg > 0.0))
      throw InputError("surface spacing", "a turning limit needs the wall split on its curve "
                                          "(on the polygon, splitting keeps every corner)");
    const std::vector<double> turn = turn_pieces(placed, options.curve_corner_deg, options.max_turn_deg);
    for (std::size_t i = 0; i < placed.size(); ++i) {
      double& l = sm.metric_length[i];
      const double metric_pieces = std::isnan(l) ? 1.0 : std::max(1.0, std::ceil(l - kCeilSlack));
      if (std::ceil(turn[i] - kCeilSlack) > metric_pieces) {
        turned[i] = 1;
        ++st.turn_segments;
      }
      l = std::isnan(l) ? turn[i] : std::max(l, turn[i]);
    }
  }
  const std::vector<Index> pieces = segment_pieces(placed, sm.metric_length, options);
  st.segments += static_cast<Index>(placed.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    st.pieces += pieces[i];
    if (first[i] > 1) ++st.split_segments;
    else if (pieces[i] > 1 && !turned[i]) ++st.graded_segments;
    st.max_pieces_per_segment = std::max(st.max_pieces_per_segment, static_cast<double>(pieces[i]));
  }
  b.loop = split_loop(f, pieces, options.curve_corner_deg);
  b.layer_scale.clear();
  if (options.split_layers) {
    const std::size_t n = pieces.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double at_vertex = static_cast<double>(std::max(pieces[i], pieces[(i + n - 1) % n]));
      b.layer_scale.push_back(1.0 / at_vertex);
      for (Index j = 1; j < pieces[i]; ++j) b.layer_scale.push_back(1.0 / static_cast<double>(pieces[i]));
    }
    grade_layer_factors(b.layer_scale, options.layer_factor_gradation);
  }
  b.first_height_scale.clear();
  if (options.metric_first_height && b.first_height > 0.0) {
    b.first_height_scale = metric_first_height_factors(placed, pieces, sm.normal_spacing, b.first_height,
                                                       options.first_height_gradation);
    height_factors.insert(height_factors.end(), b.first_height_scale.begin(), b.first_height_scale.end());
  }
}

// The case's outer loop split (and merged) where the metric asks, into c.outer; `base` is the
// case as given, whose geometry the loop is rebuilt from.
void split_outer_loop(const Case& base, Case& c, const Mesh& mesh, std::span<const Metric> metric,
                      const SurfaceSpacingOptions& options, SurfaceSpacingStats& st) {
  // The outer loop too: where the metric reaches it (the wake at the far field, the ramp's
  // walls) its segments were the geometry's (a 100-chord circle of 128: 4.9 chords each)
  // against voxels a hundred times finer, and the stitch between them was slivers (0.06 deg
  // at cycle 4 of the NACA 0012 loop). Its loop is rebuilt from the case's geometry (a
  // generated circle or box, or the file) and written as a loop file with boundary names.
  const Geometry g = build_geometry(base);
  const auto it = std::find_if(g.loops.begin(), g.loops.end(), [](const Loop& l) { return l.is_outer; });
  if (it != g.loops.end()) {
    const Loop& outer = *it;
    // chords: a previous cycle's merged far-field segments are measured too.
    const SegmentMetric sm = measure_segments(mesh, metric, outer.points, 0.0, !options.merge_markers.empty());
    const std::vector<Index> pieces = segment_pieces(outer.points, sm.metric_length, options);
    const std::size_t n = outer.points.size();
    st.outer_segments = static_cast<Index>(n);
    // Segments the metric leaves whole on a merge marker may merge (merged_outer_points); the
    // loop then starts a new segment only at the kept points.
    std::vector<char> starts(n, 1);
    if (!options.merge_markers.empty()) {
      std::vector<char> mergeable(n, 0);
      for (std::size_t i = 0; i < n; ++i) {
        const std::string& name = g.markers[static_cast<std::size_t>(outer.segment_marker[i])];
        mergeable[i] = pieces[i] == 1 && std::find(options.merge_markers.begin(), options.merge_markers.end(),
                                                   name) != options.merge_markers.end();
      }
      std::fill(starts.begin(), starts.end(), 0);
      for (Index k : merged_outer_points(outer.points, sm.metric_length, mergeable, kMergeCornerDeg,
                                         options.gradation))
        starts[static_cast<std::size_t>(k)] = 1;
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (starts[i]) st.outer_pieces += pieces[i];
      else ++st.outer_merged;
    }
    if (st.outer_pieces != st.outer_segments) {
      const std::vector<Vec2> split = split_loop_segments(outer.points, pieces);
      RawLoop kept;
      std::size_t k = 0;
      for (std::size_t i = 0; i < n; ++i)
        for (Index j = 0; j < pieces[i]; ++j, ++k)
          if (starts[i]) {
            kept.points.push_back(split[k]);
            kept.lines.push_back(0);
            kept.segment_names.push_back(g.markers[static_cast<std::size_t>(outer.segment_marker[i])]);
          }
      c.outer.kind = OuterBoundary::Kind::file;
      c.outer.file = "the case's outer boundary split by the solution's metric";
      c.outer.loop = std::move(kept);
      // The mesher holds the voxels beside the outer loop to a quarter of the free band between
      // it and the root box (pipeline.cpp, outer_sources: the carving needs room there), 2.5
      // chords for a 100-chord circle at the case's 5 % margin: merged segments longer than
      // that would still get the case's voxels. So the root box grows (outer_margin) until the
      // band is four of the longest merged segments wide; the shorter segments' sources keep
      // the case's reach (pipeline.cpp).
      if (st.outer_merged > 0) {
        double longest = 0.0;
        for (std::size_t i = 0, prev = 0; i <= n; ++i)
          if (i == n || starts[i]) {
            if (i > 0) longest = std::max(longest, norm(outer.points[i % n] - outer.points[prev]));
            prev = i;
          }
        const Box b = bounding_box(g);
        const double side = std::max(b.width(), b.height());
        if (side > 0.0) c.mesh.outer_margin = std::max(c.mesh.root_margin, 4.0 * longest / side);
      }
    }
  }
}

}  // namespace

Case surface_refined_case(const Case& base, const Mesh& mesh, std::span<const Metric> metric,
                          const SurfaceSpacingOptions& options, SurfaceSpacingStats* stats) {
  Case c = base;
  SurfaceSpacingStats st;
  st.first_height = std::numeric_limits<double>::infinity();
  std::vector<double> normal, height_factors;
  for (CaseBody& b : c.bodies) split_body_wall(b, mesh, metric, options, st, normal, height_factors);
  if (options.outer) split_outer_loop(base, c, mesh, metric, options, st);
  if (!normal.empty()) {
    std::sort(normal.begin(), normal.end());
    st.min_normal_spacing = normal.front();
    st.median_normal_spacing = normal[normal.size() / 2];
  }
  if (!std::isfinite(st.first_height)) st.first_height = 0.0;
  if (!height_factors.empty()) {
    std::sort(height_factors.begin(), height_factors.end());
    st.min_first_height_factor = height_factors.front();
    st.median_first_height_factor = height_factors[height_factors.size() / 2];
    st.max_first_height_factor = height_factors.back();
  }
  if (stats) *stats = st;
  return c;
}

}  // namespace hymesh
