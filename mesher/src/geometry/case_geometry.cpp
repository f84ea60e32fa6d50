// The geometry a case describes: its bodies read and placed (scale, rotation, translation, in
// that order) and its outer boundary generated or read.
#include "hymesh/case_file.hpp"

#include <cmath>
#include <fmt/format.h>

#include "hymesh/error.hpp"
#include "hymesh/geometry_io.hpp"

namespace hymesh {

namespace {

Loop loop_from_raw(const RawLoop& raw, const std::string& source, const std::string& name,
                   const std::string& boundary, Geometry& g) {
  Loop l;
  l.name = name;
  l.points = raw.points;
  l.source = source;
  l.source_line = raw.lines;
  l.segment_marker.reserve(raw.points.size());
  for (const std::string& s : raw.segment_names) l.segment_marker.push_back(g.marker_id(s.empty() ? boundary : s));
  return l;
}

LoopFile held_or_read(const std::optional<RawLoop>& loop, const std::filesystem::path& file) {
  if (!loop) return read_loop_file(file);
  LoopFile f;
  f.path = file.string();
  f.loops.push_back(*loop);
  return f;
}

}  // namespace

LoopFile body_loops(const CaseBody& b) { return held_or_read(b.loop, b.file); }
LoopFile outer_loops(const OuterBoundary& o) { return held_or_read(o.loop, o.file); }

Case one_loop_per_body(Case c) {
  std::vector<CaseBody> bodies;
  for (CaseBody& b : c.bodies) {
    LoopFile f = body_loops(b);
    if (f.loops.size() == 1) {
      bodies.push_back(std::move(b));
      continue;
    }
    if (!b.layer_scale.empty() || !b.first_height_scale.empty())
      throw InputError(b.file.string(), fmt::format("per-point layer factors for a file of {} loops", f.loops.size()));
    for (std::size_t k = 0; k < f.loops.size(); ++k) {
      CaseBody one = b;
      one.name = fmt::format("{}-{}", b.name, k + 1);
      one.loop = std::move(f.loops[k]);
      bodies.push_back(std::move(one));
    }
  }
  c.bodies = std::move(bodies);
  return c;
}

double case_chord(const Case& c, const Geometry& g) {
  if (c.chord) return *c.chord;
  Box b;
  for (const Loop& l : g.loops)
    if (!l.is_outer) b.include(bounding_box(l));
  return b.empty() || !(b.width() > 0.0) ? 1.0 : b.width();
}

Geometry build_geometry(const Case& c) {
  Geometry g;
  std::vector<Loop> bodies;
  for (const CaseBody& b : c.bodies) {
    const LoopFile f = body_loops(b);
    for (std::size_t k = 0; k < f.loops.size(); ++k) {
      // A file of several loops holds several bodies: name-1, name-2, ... in file order.
      const std::string name = f.loops.size() == 1 ? fmt::format("body '{}'", b.name)
                                                   : fmt::format("body '{}-{}'", b.name, k + 1);
      Loop l = loop_from_raw(f.loops[k], b.file.string(), name, b.boundary, g);
      const double t = b.rotation_deg * (M_PI / 180.0), ct = std::cos(t), st = std::sin(t);
      for (Vec2& p : l.points) {
        const Vec2 q = b.scale * p;
        p = Vec2{ct * q.x - st * q.y, st * q.x + ct * q.y} + b.translation;
      }
      l.first_height = b.first_height;
      l.growth = b.growth;
      // The adaptation loop's per-point factors, one per point of the file's single loop.
      const auto per_point = [&](const std::vector<double>& factors, const char* what) {
        if (!factors.empty() && (f.loops.size() != 1 || factors.size() != l.points.size()))
          throw InputError(b.file.string(), fmt::format("{} {} for a file of {} loop(s), {} points",
                                                        factors.size(), what, f.loops.size(), l.points.size()));
        return factors;
      };
      l.layer_scale = per_point(b.layer_scale, "layer factors");
      l.first_height_scale = per_point(b.first_height_scale, "first-height factors");
      bodies.push_back(std::move(l));
    }
  }
  Box bb;
  for (const Loop& l : bodies) bb.include(bounding_box(l));
  Geometry tmp;
  tmp.loops = bodies;
  const double chord = case_chord(c, tmp);
  const OuterBoundary& o = c.outer;
  Loop outer;
  outer.is_outer = true;
  outer.name = "outer boundary";
  if (o.kind == OuterBoundary::Kind::circle) {
    const Index n = o.segments > 0 ? o.segments : 128;
    const Vec2 centre = o.center.value_or(bb.center());
    const double r = o.distance * chord;
    const int m = g.marker_id(o.boundary);
    for (Index k = 0; k < n; ++k) {
      const double t = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
      outer.points.push_back({centre.x + r * std::cos(t), centre.y + r * std::sin(t)});
      outer.segment_marker.push_back(m);
    }
  } else if (o.kind == OuterBoundary::Kind::box) {
    const Index n = o.segments > 0 ? o.segments : 16;
    const Box box = bb.grown(o.distance * chord, o.distance * chord);
    const Vec2 corners[4] = {box.lo, {box.hi.x, box.lo.y}, box.hi, {box.lo.x, box.hi.y}};
    const std::string* names[4] = {&o.bottom, &o.right, &o.top, &o.left};
    for (int side = 0; side < 4; ++side) {
      const int m = g.marker_id(names[side]->empty() ? o.boundary : *names[side]);
      const Vec2 a = corners[side], b = corners[(side + 1) % 4];
      for (Index k = 0; k < n; ++k) {
        outer.points.push_back(a + (static_cast<double>(k) / static_cast<double>(n)) * (b - a));
        outer.segment_marker.push_back(m);
      }
    }
  } else {
    const LoopFile f = outer_loops(o);
    if (f.loops.size() != 1)
      throw InputError(o.file.string(), fmt::format("the outer boundary file must hold one loop, "
                                                    "it holds {}", f.loops.size()));
    outer = loop_from_raw(f.loops[0], o.file.string(), "outer boundary", o.boundary, g);
    outer.is_outer = true;
  }
  g.loops.push_back(std::move(outer));
  for (Loop& l : bodies) g.loops.push_back(std::move(l));
  return g;
}

}  // namespace hymesh
