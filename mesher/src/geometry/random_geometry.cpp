#include "hymesh/random_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <ostream>
#include <random>

#include "hymesh/atomic_file.hpp"
#include "hymesh/error.hpp"
#include "hymesh/geometry_check.hpp"

namespace hymesh {

namespace {

// Smallest distance between non-neighbouring parts of one loop: a point against segments that
// do not share a corner region with it (more than `skip` segments away along the loop).
double self_clearance(const std::vector<Vec2>& loop, std::size_t skip) {
  const std::size_t n = loop.size();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t ahead = (j + n - i) % n, behind = (i + n - j) % n;
      if (ahead <= skip || behind <= skip + 1) continue;
      best = std::min(best, distance_to_segment(loop[i], loop[j], loop[(j + 1) % n]));
    }
  return best;
}

struct Candidate {
  std::vector<Vec2> loop;
  double size = 0.0;
  double segment = 0.0;
};

Candidate star_body(std::mt19937_64& rng, const RandomGeometryOptions& o, Vec2 centre,
                    double size) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int m = o.min_corners +
                static_cast<int>(std::floor(u(rng) * (o.max_corners - o.min_corners + 1)));
  const double two_pi = 2.0 * std::numbers::pi;
  // Angles: jittered around equal spacing so no two corners are closer than a third of it.
  const double step = two_pi / m;
  const double phase = u(rng) * two_pi;
  std::vector<Vec2> corners;
  for (int k = 0; k < m; ++k) {
    const double t = phase + step * (k + (u(rng) - 0.5) * (2.0 / 3.0));
    const double r = size * (o.min_radius_ratio + (1.0 - o.min_radius_ratio) * u(rng));
    // Clockwise: angles decrease.
    corners.push_back({centre.x + r * std::cos(-t), centre.y + r * std::sin(-t)});
  }
  Candidate c;
  c.size = size;
  c.segment = o.segment_fraction * size;
  for (int k = 0; k < m; ++k) {
    const Vec2 a = corners[static_cast<std::size_t>(k)];
    const Vec2 b = corners[static_cast<std::size_t>((k + 1) % m)];
    const int pieces = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) /
                                                              c.segment)));
    for (int i = 0; i < pieces; ++i) {
      const double s = static_cast<double>(i) / pieces;
      c.loop.push_back({a.x + s * (b.x - a.x), a.y + s * (b.y - a.y)});
    }
  }
  return c;
}

bool validates(const std::vector<std::vector<Vec2>>& bodies) {
  Geometry g;
  Loop outer;
  outer.name = "outer";
  outer.is_outer = true;
  outer.points = {{-1.0, -1.0}, {2.0, -1.0}, {2.0, 2.0}, {-1.0, 2.0}};
  outer.segment_marker.assign(4, g.marker_id("farfield"));
  g.loops.push_back(outer);
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    Loop l;
    l.name = fmt::format("body_{}", k);
    l.points = bodies[k];
    l.segment_marker.assign(bodies[k].size(), g.marker_id("wall"));
    g.loops.push_back(std::move(l));
  }
  try {
    (void)validate_geometry(g);
  } catch (const InputError&) {
    return false;
  }
  return true;
}

}  // namespace

double loop_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double best = std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    const auto& p = pass == 0 ? a : b;
    const auto& q = pass == 0 ? b : a;
    for (Vec2 v : p)
      for (std::size_t j = 0; j < q.size(); ++j)
        best = std::min(best, distance_to_segment(v, q[j], q[(j + 1) % q.size()]));
  }
  return best;
}

RandomGeometry random_geometry(std::uint64_t seed, const RandomGeometryOptions& o) {
  if (o.min_bodies < 1 || o.max_bodies < o.min_bodies)
    throw InputError("random-geometry", fmt::format("body count range [{}, {}] is empty",
                                                    o.min_bodies, o.max_bodies));
  if (!(o.min_size > 0.0) || o.max_size < o.min_size || o.max_size > 0.5)
    throw InputError("random-geometry", "body size range must lie in (0, 0.5]");
  if (o.min_corners < 3 || o.max_corners < o.min_corners)
    throw InputError("random-geometry", "corner count range must start at 3 or more");
  if (!(o.min_radius_ratio > 0.0 && o.min_radius_ratio < 1.0) || !(o.segment_fraction > 0.0) ||
      !(o.min_gap > 0.0) || o.passage_gap < o.min_gap || o.max_attempts < 1)
    throw InputError("random-geometry", "radius ratio, segment fraction or gaps out of range");

  RandomGeometry out;
  out.seed = seed;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int count =
      o.min_bodies + static_cast<int>(std::floor(u(rng) * (o.max_bodies - o.min_bodies + 1)));
  std::vector<Candidate> accepted;
  for (int body = 0; body < count; ++body) {
    const bool passage = !accepted.empty() && u(rng) < 0.5;
    bool placed = false;
    for (int attempt = 0; attempt < o.max_attempts && !placed; ++attempt) {
      const double size = o.min_size + (o.max_size - o.min_size) * u(rng);
      Vec2 centre{u(rng), u(rng)};
      if (passage && attempt < o.max_attempts / 2) {
        // Next to an earlier body: on a ray from its centre, at the sum of the sizes; the
        // star shapes then leave gaps of all widths, and the gap test below keeps the ones
        // that form a narrow passage.
        const Candidate& near =
            accepted[static_cast<std::size_t>(std::floor(u(rng) * static_cast<double>(accepted.size())))];
        Vec2 nc{0.0, 0.0};
        for (Vec2 p : near.loop) nc = nc + p;
        nc = (1.0 / static_cast<double>(near.loop.size())) * nc;
        const double t = 2.0 * std::numbers::pi * u(rng);
        const double d = (near.size + size) * (0.7 + 0.4 * u(rng));
        centre = {nc.x + d * std::cos(t), nc.y + d * std::sin(t)};
      }
      Candidate c = star_body(rng, o, centre, size);
      bool ok = true;
      for (Vec2 p : c.loop) ok = ok && p.x >= 0.0 && p.x <= 1.0 && p.y >= 0.0 && p.y <= 1.0;
      // The sides of the star must stay apart where they are not neighbours (no pinched
      // notches narrower than the gap between bodies).
      ok = ok && self_clearance(c.loop, 2) >= o.min_gap;
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; ok && k < accepted.size(); ++k)
        nearest = std::min(nearest, loop_distance(c.loop, accepted[k].loop));
      ok = ok && nearest >= o.min_gap;
      if (ok && passage && attempt < o.max_attempts / 2) ok = nearest <= o.passage_gap;
      if (ok) {
        std::vector<std::vector<Vec2>> trial;
        for (const Candidate& a : accepted) trial.push_back(a.loop);
        trial.push_back(c.loop);
        ok = validates(trial);
      }
      if (ok) {
        accepted.push_back(std::move(c));
        placed = true;
      } else {
        ++out.rejected;
      }
    }
  }
  if (accepted.empty())
    throw InputError("random-geometry", fmt::format("seed {}: no body could be placed", seed));
  out.narrowest_gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < accepted.size(); ++i) {
    out.bodies.push_back(accepted[i].loop);
    for (std::size_t j = 0; j < i; ++j) {
      const double d = loop_distance(accepted[i].loop, accepted[j].loop);
      if (d < out.narrowest_gap) {
        out.narrowest_gap = d;
        // The gap's place: the point of body i nearest to body j.
        double best = std::numeric_limits<double>::infinity();
        for (Vec2 p : accepted[i].loop)
          for (std::size_t s = 0; s < accepted[j].loop.size(); ++s) {
            const double e = distance_to_segment(
                p, accepted[j].loop[s], accepted[j].loop[(s + 1) % accepted[j].loop.size()]);
            if (e < best) {
              best = e;
              out.narrowest_at = p;
            }
          }
      }
    }
  }
  if (accepted.size() == 1) out.narrowest_gap = 0.0;
  return out;
}

void write_random_case(const RandomGeometry& g, const std::filesystem::path& dir,
                       double first_height) {
  std::filesystem::create_directories(dir);
  for (std::size_t k = 0; k < g.bodies.size(); ++k)
    write_file_atomically(dir / fmt::format("body_{}.dat", k), [&](std::ostream& os) {
      os << fmt::format("# random body {} of seed {} (hymesh random-geometry), clockwise\n", k,
                        g.seed);
      for (Vec2 p : g.bodies[k]) os << fmt::format("{:.17g} {:.17g}\n", p.x, p.y);
    });
  write_file_atomically(dir / "case.toml", [&](std::ostream& os) {
    os << fmt::format("# Random multi-body geometry, seed {} (hymesh random-geometry --seed {}).\n"
                      "name = \"random_{}\"\nchord = 1.0\n\n",
                      g.seed, g.seed, g.seed);
    for (std::size_t k = 0; k < g.bodies.size(); ++k)
      os << fmt::format("[[body]]\nfile = \"body_{}.dat\"\nfirst_height = {:.6g}\ngrowth = 0.2\n\n",
                        k, first_height);
    os << "[outer]\ntype = \"circle\"\ndistance = 10.0\nsegments = 128\ncenter = [0.5, 0.5]\n\n"
          "[mesh]\naspect_ratio_limit = 4\nmin_spacing = 1.0e-4\noutput = \"polygon\"\n"
          "formats = [\"h5\"]\n\n"
          "[[zoom]]\nname = \"bodies\"\nmin = [-0.05, -0.05]\nmax = [1.05, 1.05]\n\n";
    if (g.bodies.size() > 1) {
      const double w = std::max(0.05, 4.0 * g.narrowest_gap);
      os << fmt::format("[[zoom]]\nname = \"passage\"\nmin = [{:.6g}, {:.6g}]\nmax = [{:.6g}, {:.6g}]\n",
                        g.narrowest_at.x - w, g.narrowest_at.y - w, g.narrowest_at.x + w,
                        g.narrowest_at.y + w);
    }
  });
}

}  // namespace hymesh
