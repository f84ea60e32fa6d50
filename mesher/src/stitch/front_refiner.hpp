#pragma once
// The stitch's Delaunay refinement that never splits a front edge (class Refiner below).
// Included by stitch_cdt.cpp only, the one translation unit that compiles CGAL
// (mesher/CMakeLists.txt): the pieces live in their own files, the compile stays one.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <iterator>
#include <limits>
#include <numbers>
#include <queue>
#include <unordered_set>
#include <utility>
#include <vector>

#include "cdt_types.hpp"
#include "hymesh/error.hpp"
#include "hymesh/predicates.hpp"
#include "stitch_angles.hpp"
#include "stitch_cdt.hpp"

namespace hymesh::detail {
namespace {

struct Item {
  double key;  // smaller is worse: processed first
  VH v[3];
  bool operator>(const Item& o) const { return key > o.key; }
};

// Delaunay refinement that never splits a front edge (see stitch.hpp). A front edge a-b keeps its
// own triangle a-b-p until a point is inserted inside that triangle's circumcircle; the triangle is
// bad for good once p sees a-b under more than 180 - 2 target degrees (the edge's lens), since a
// later apex can only see it under a larger angle. So where Ruppert's algorithm splits a segment
// that a circumcentre encroaches:
//  1. a point that would see a front edge of its cavity under more than `accept_apex_` (a
//     diametral lens, Shewchuk 2002, section 3.3, wider than the forced one so the triangles left
//     on the edge keep some margin) is not inserted, unless the edge's new triangle still meets
//     the target with a degree to spare and the angle is short of the forced lens;
//  2. when that, or a front edge between the bad face and its circumcentre, blocks the
//     circumcentre (or Ungor's off-centre), the candidates are the blocking edge's own apexes
//     (points seeing it under max(60 degrees, its current apex angle + 5) and more, base angles
//     split evenly or not: the "split" of an edge that may not be split), the apexes of the bad
//     face's own front edges, nearer points of its bisector and points inside it; the one whose
//     new faces have the largest smallest angle goes in, if that beats the face it replaces;
//  3. faces the fronts force below the target (CdtRefinement::forced) are left alone, and so are
//     the corner triangles of narrow front wedges (keep_corner_triangles);
//  4. before all that, fans of points grade the corners between front edges of very unequal
//     lengths (seed_corner_fans).
class Refiner {
 public:
  Refiner(Cdt& cdt, const CdtRefinement& r, Index first_id)
      : cdt_(cdt),
        r_(r),
        target_(r.min_angle_deg * kDeg),
        target_bar_(target_),
        next_id_(first_id),
        first_id_(first_id) {
    forced_apex_ = std::numbers::pi - 2.0 * target_;
    accept_apex_ = std::min(120.0 * kDeg, forced_apex_);
  }

  // Front corners u -> v -> w whose front edges differ much in length need a fan of triangles
  // at v growing from the short edge to the long one (a wedge alpha filled by k triangles with
  // length ratio rho^(1/k) each); local refinement tends to split the wedge unevenly instead
  // and leaves a sliver at v. Seeds the fan's k - 1 points, each where it fits. A point may see
  // the wedge's own edges badly for now (the next points of the fan give them their triangles);
  // the fan stays when it leaves the wedge's faces at the target or better than before it,
  // and is taken out again otherwise.
  void seed_corner_fans(std::span<const Vec2> points, std::span<const std::vector<Index>> loops,
                        const std::vector<VH>& handle, CdtOutput& out) {
    const double margin = target_ + 2.0 * kDeg;
    for (const auto& loop : loops) {
      const std::size_t n = loop.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Index u = loop[(i + n - 1) % n], v = loop[i], w = loop[(i + 1) % n];
        const Vec2 o = points[v], out_dir = points[w] - o, in_dir = points[u] - o;
        double alpha = std::atan2(cross(out_dir, in_dir), dot(out_dir, in_dir));
        if (alpha < 0.0) alpha += 2.0 * std::numbers::pi;
        if (alpha < 2.0 * margin || alpha >= std::numbers::pi) continue;
        const double lo = norm(out_dir), li = norm(in_dir);
        const double rho = std::max(lo, li) / std::min(lo, li);
        if (rho < 2.0 && min_angle(points[u], o, points[w]) >= target_) continue;
        // The fan with the best smallest angle (sides 1 and r at angle phi in each triangle).
        int best_k = 0;
        double best = target_;
        for (int k = 2; k <= static_cast<int>(alpha / margin); ++k) {
          const double phi = alpha / k, r = std::pow(rho, 1.0 / k);
          const double c = std::sqrt(1.0 + r * r - 2.0 * r * std::cos(phi));
          const double smallest = std::min(phi, std::asin(std::min(1.0, std::sin(phi) / c)));
          if (smallest > best) {
            best = smallest;
            best_k = k;
          }
        }
        if (best_k == 0) continue;
        // From the short edge towards the long one, counter-clockwise from out_dir or clockwise
        // from in_dir.
        const bool from_out = lo <= li;
        const Vec2 start = from_out ? out_dir : in_dir;
        const double turn = from_out ? alpha / best_k : -alpha / best_k;
        // A fan point's neighbours are v and the previous point of the fan (first: the short
        // edge's other end): the near check is against the nearer of them.
        Vec2 previous = from_out ? points[w] : points[u];
        const double before = wedge_min(handle[v], out_dir, alpha);
        fan_.clear();
        for (int j = 1; j < best_k; ++j) {
          const double len = std::min(lo, li) * std::pow(rho, static_cast<double>(j) / best_k);
          const double t = j * turn, cs = std::cos(t), sn = std::sin(t);
          const Vec2 d{(start.x * cs - start.y * sn) / norm(start),
                       (start.x * sn + start.y * cs) / norm(start)};
          const Vec2 x = o + len * d;
          const FH f = corner_face(handle[v], 0.5 * len * d);
          if (f == FH()) break;
          const Vec2 from = (vec(f->vertex(0)) + vec(f->vertex(1)) + vec(f->vertex(2))) / 3.0;
          const Evaluation e =
              evaluate({x, std::min(len, norm(x - previous)), f, from, {}, handle[v]}, FH(), true);
          previous = x;
          if (e.outcome != Outcome::fits) break;
          insert(x, e.loc, out);
          fan_.push_back(steiner_.back());
        }
        if (fan_.empty()) continue;
        const double after = wedge_min(handle[v], out_dir, alpha);
        if (!(after >= target_ || after > before + 0.01 * kDeg)) remove_last(fan_, out);
      }
    }
    queue_ = {};  // run() queues every face again; rolled-back fans left stale entries
  }

  // The smallest angle of the gap faces at v inside the wedge from out_dir counter-clockwise
  // through alpha.
  double wedge_min(VH v, Vec2 out_dir, double alpha) const {
    double smallest = std::numbers::pi;
    auto fc = cdt_.incident_faces(v);
    const auto done = fc;
    do {
      if (cdt_.is_infinite(fc) || fc->info().side != 1) continue;
      const int i = fc->index(v);
      const Vec2 o = vec(v);
      const Vec2 mid = normalized(vec(fc->vertex(Cdt::ccw(i))) - o) +
                       normalized(vec(fc->vertex(Cdt::cw(i))) - o);
      double t = std::atan2(cross(out_dir, mid), dot(out_dir, mid));
      if (t < 0.0) t += 2.0 * std::numbers::pi;
      if (t <= alpha) smallest = std::min(smallest, face_angle(fc));
    } while (++fc != done);
    return smallest;
  }

  // Takes out the Steiner vertices inserted last (`inserted`, in insertion order), newest
  // first: each removal restores the triangulation before its insertion (free vertices, no
  // constraint at them).
  void remove_last(std::span<const VH> inserted, CdtOutput& out) {
    std::vector<VH> link;
    for (auto it = inserted.rbegin(); it != inserted.rend(); ++it) {
      link.clear();
      auto vc = cdt_.incident_vertices(*it);
      const auto done = vc;
      do link.push_back(vc);
      while (++vc != done);
      cdt_.remove(*it);
      for (const VH u : link) {
        auto fc = cdt_.incident_faces(u);
        const auto first = fc;
        do
          if (!cdt_.is_infinite(fc) && fc->info().side == 0) fc->info() = {1, false, 0};
        while (++fc != first);
      }
    }
    out.steiner.resize(out.steiner.size() - inserted.size());
    steiner_.resize(steiner_.size() - inserted.size());
    next_id_ -= static_cast<Index>(inserted.size());
  }

  void run(CdtOutput& out) {
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f)
      if (f->info().side == 1) push(f);
    std::vector<Item> stuck;
    while (!queue_.empty()) {
      const Item item = queue_.top();
      queue_.pop();
      FH f;
      if (!cdt_.is_face(item.v[0], item.v[1], item.v[2], f) || f->info().side != 1) continue;
      if (static_cast<Index>(out.steiner.size()) >= r_.max_steiner) {
        out.hit_cap = true;
        return;
      }
      if (!refine(f, out) && angle_bad(f)) stuck.push_back(item);
    }
    repair(std::move(stuck), out);
    smooth();
    // Moved vertices can open the way for another repair.
    stuck.clear();
    for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f)
      if (f->info().side == 1 && angle_bad(f))
        stuck.push_back({face_angle(f), {f->vertex(0), f->vertex(1), f->vertex(2)}});
    if (stuck.empty()) return;
    repair(std::move(stuck), out);
    smooth();
  }

 private:
  static constexpr double kDeg = std::numbers::pi / 180.0;
  static constexpr double kNearest = 0.5;

  // Badness key of a gap face, or no value when it is good.
  bool badness(FH f, double& key) const {
    if (f->info().kept) return false;
    const Vec2 a = vec(f->vertex(0)), b = vec(f->vertex(1)), c = vec(f->vertex(2));
    if (target_bar_.min_angle_below(a, b, c, false)) {
      const double angle = min_angle(a, b, c);
      if (r_.forced &&
          r_.forced({f->vertex(0)->info().id, f->vertex(1)->info().id, f->vertex(2)->info().id},
                    {a, b, c}))
        return false;
      key = angle;
      return true;
    }
    if (r_.size_ratio > 0.0) {
      const double longest = std::max({norm(b - a), norm(c - b), norm(a - c)});
      const double h =
          (f->vertex(0)->info().h + f->vertex(1)->info().h + f->vertex(2)->info().h) / 3.0;
      if (longest > r_.size_ratio * h) {
        key = 10.0 + h / longest;  // after every angle-bad face; the most oversized first
        return true;
      }
    }
    return false;
  }

  void push(FH f) {
    double key;
    if (badness(f, key)) queue_.push({key, {f->vertex(0), f->vertex(1), f->vertex(2)}});
  }

  static double face_angle(FH f) {
    return min_angle(vec(f->vertex(0)), vec(f->vertex(1)), vec(f->vertex(2)));
  }
  // Below the target angle and not forced there by the fronts.
  bool angle_bad(FH f) const {
    double key;
    return badness(f, key) && key < 10.0;
  }

  // Repair (beyond the greedy rule of refine): a face that no single point improves is often
  // one step of a graded transition that needs several, e.g. at a step of a viscous front in a
  // narrow passage, where a short front edge sits between long ones: its apex makes slivers with
  // the long edges, whose own apexes then make good faces. So for each face left below the
  // target (worst first), a transaction inserts one of its candidates (best fan first) whatever
  // its fan, refines the faces it made by the greedy rule (at most kRepairPoints points), and is
  // kept only when the faces it made beat those it destroyed: fewer faces below the target not
  // forced by the fronts, or as many and a larger smallest angle. Otherwise its points are
  // removed again (free vertices: the constrained Delaunay triangulation returns to what it
  // was). Every kept transaction improves the mesh, and attempts are bounded, so this ends.
  void repair(std::vector<Item> stuck, CdtOutput& out) {
    auto worse = [](const Item& a, const Item& b) { return a.key > b.key; };
    std::make_heap(stuck.begin(), stuck.end(), worse);
    Index attempts = 4 * static_cast<Index>(stuck.size()) + 16;
    std::vector<std::pair<double, Candidate>> ranked;
    std::vector<Candidate> list;
    while (!stuck.empty() && attempts > 0) {
      std::pop_heap(stuck.begin(), stuck.end(), worse);
      const Item item = stuck.back();
      stuck.pop_back();
      for (int k = 0; k < kRepairTries && attempts > 0; ++k) {
        FH f;
        if (!cdt_.is_face(item.v[0], item.v[1], item.v[2], f) || f->info().side != 1 ||
            !angle_bad(f))
          break;
        if (static_cast<Index>(out.steiner.size()) >= r_.max_steiner) {
          out.hit_cap = true;
          return;
        }
        // The k-th best candidate by the smallest angle of the faces it would make at once
        // (the candidates are made again after a rolled-back try: its faces are new objects).
        FH loc;
        candidates_for(f, list, loc);
        ranked.clear();
        for (const Candidate& c : list) {
          const Evaluation ev = evaluate(c, f, false);
          if (ev.outcome == Outcome::fits) ranked.push_back({ev.fan_min, c});
        }
        if (static_cast<int>(ranked.size()) <= k) break;
        std::nth_element(ranked.begin(), ranked.begin() + k, ranked.end(),
                         [](const auto& a, const auto& b) { return a.first > b.first; });
        const Evaluation ev = evaluate(ranked[static_cast<std::size_t>(k)].second, f, false);
        --attempts;
        if (transaction(ranked[static_cast<std::size_t>(k)].second.x, ev.loc, out, stuck)) {
          std::make_heap(stuck.begin(), stuck.end(), worse);
          break;
        }
      }
    }
  }

  // Last, the Steiner vertices of the faces still below the target (and not forced there) are
  // moved, or removed, where that raises the smallest angle of the faces around them: a
  // vertex nearly on the line between two others (a sliver with an angle near 180 degrees) is
  // the typical case. The vertex goes to the centroid of its neighbours, or half-way there, or
  // away (the hole is triangulated again); it stays when none of these beats its star.
  //
  // Only the first pass scans every face. A face is bad in a later pass only if it was bad in
  // the pass before or a relocation made it; either way it has a vertex that the relocations
  // of that pass touched (the moved vertex, or one of its neighbours), so a later pass examines
  // the faces around those vertices alone. Scanning the whole triangulation each pass made
  // smoothing grow with the stitch's size times its passes (100 times the time for 10 times the
  // triangles, at 3.8M triangles 17 % of the meshing).
  void smooth() {
    std::vector<Item> bad;
    for (int pass = 0; pass < kSmoothPasses; ++pass) {
      bad.clear();
      if (pass == 0) {
        for (auto f = cdt_.finite_faces_begin(); f != cdt_.finite_faces_end(); ++f)
          if (f->info().side == 1 && angle_bad(f))
            bad.push_back({face_angle(f), {f->vertex(0), f->vertex(1), f->vertex(2)}});
      } else {
        bad_faces_near_touched(bad);
      }
      touched_.clear();
      std::sort(bad.begin(), bad.end(), [](const Item& a, const Item& b) { return a.key < b.key; });
      // The Steiner vertices of the bad faces, then those next to them (room for the first),
      // by id, not handle: a moved vertex is a new object.
      std::vector<Index> ids;
      for (const Item& b : bad)
        for (const VH v : b.v) ids.push_back(v->info().id);
      for (const Item& b : bad)
        for (const VH v : b.v) {
          auto vc = cdt_.incident_vertices(v);
          const auto done = vc;
          do
            if (!cdt_.is_infinite(vc)) ids.push_back(vc->info().id);
          while (++vc != done);
        }
      bool changed = false;
      for (const Index id : ids) {
        if (id < first_id_) continue;
        const VH u = steiner_[static_cast<std::size_t>(id - first_id_)];
        if (u != VH() && relocate(u)) changed = true;
      }
      if (!changed) break;
    }
  }

  // The bad faces around the vertices the last pass's relocations touched (touched_), each
  // once, in the order met: Steiner vertices by id (a moved one is a new object, a removed one
  // is gone), the fronts' vertices, which smoothing never moves, by handle.
  void bad_faces_near_touched(std::vector<Item>& bad) {
    std::unordered_set<const void*> seen;
    for (const auto& [id, handle] : touched_) {
      const VH t = id >= first_id_ ? steiner_[static_cast<std::size_t>(id - first_id_)] : handle;
      if (t == VH()) continue;
      auto fc = cdt_.incident_faces(t);
      const auto done = fc;
      do {
        if (cdt_.is_infinite(fc) || !seen.insert(&*fc).second) continue;
        const FH f = fc;
        if (f->info().side == 1 && angle_bad(f))
          bad.push_back({face_angle(f), {f->vertex(0), f->vertex(1), f->vertex(2)}});
      } while (++fc != done);
    }
  }

  // One vertex of smooth(): true when it moved or went.
  bool relocate(VH v) {
    std::vector<VH> link;
    double old_min = std::numbers::pi;
    // The optimal-Delaunay-triangulation point (Chen and Xu, 2004): the star's circumcentres
    // weighted by the faces' areas.
    Vec2 odt{0.0, 0.0};
    double area = 0.0;
    {
      auto fc = cdt_.incident_faces(v);
      const auto done = fc;
      do {
        old_min = std::min(old_min, face_angle(fc));
        const Vec2 a = vec(fc->vertex(0)), b = vec(fc->vertex(1)), c = vec(fc->vertex(2));
        const double w = 0.5 * std::abs(cross(b - a, c - a));
        odt = odt + w * circumcentre(a, b, c);
        area += w;
      } while (++fc != done);
      auto vc = cdt_.incident_vertices(v);
      const auto first = vc;
      do link.push_back(vc);
      while (++vc != first);
    }
    Vec2 centroid{0.0, 0.0};
    for (const VH u : link) centroid = centroid + vec(u);
    centroid = (1.0 / static_cast<double>(link.size())) * centroid;
    const Vec2 old = vec(v);
    const VertexInfo info = v->info();
    // Every face this relocation makes or changes has v (its new object) or a link vertex.
    touched_.push_back({info.id, VH()});
    for (const VH u : link)
      if (!cdt_.is_infinite(u)) touched_.push_back({u->info().id, u});
    steiner_[static_cast<std::size_t>(info.id - first_id_)] = VH();
    cdt_.remove(v);
    double hole_min = std::numbers::pi;
    for (const VH u : link) {
      auto fc = cdt_.incident_faces(u);
      const auto first = fc;
      do
        if (!cdt_.is_infinite(fc) && fc->info().side == 0) {
          fc->info() = {1, false, 0};
          hole_min = std::min(hole_min, face_angle(fc));
        }
      while (++fc != first);
    }
    double best = std::max(old_min, hole_min) + 0.01 * kDeg;
    AngleBar bar(best);
    Vec2 chosen = old;
    FH loc;
    Cdt::Locate_type lt;
    int li;
    // From a face at the hole: a locate without a hint walks from anywhere in the triangulation,
    // O(sqrt n) faces per vertex, which made smoothing grow faster than the stitch (7 % of a
    // 3.8M-triangle stitch against under 1.5 % at 380k).
    const FH start = cdt_.locate(Point(old.x, old.y), lt, li, link.front()->face());
    // Evaluating a point leaves the triangulation as it is, so many can be tried.
    auto consider = [&](Vec2 x) {
      const Evaluation ev = evaluate({x, 0.0, start, old, {}, {}}, FH(), false, &bar);
      if (ev.outcome != Outcome::fits || !(ev.fan_min > best)) return false;
      best = ev.fan_min;
      bar = AngleBar(best);
      chosen = x;
      loc = ev.loc;
      return true;
    };
    odt = (1.0 / area) * odt;
    for (const Vec2 x : {centroid, 0.5 * (old + centroid), 0.75 * old + 0.25 * centroid, odt,
                         0.5 * (old + odt)})
      consider(x);
    // Then a compass search from the best point so far, over eight directions with halving
    // steps from a quarter of the nearest neighbour's distance.
    double step = std::numeric_limits<double>::infinity();
    for (const VH u : link) step = std::min(step, norm(vec(u) - old));
    step *= 0.25;
    for (int k = 0; k < kCompassSteps; ++k) {
      const Vec2 from = chosen;
      bool moved = false;
      for (int d = 0; d < 8; ++d) {
        const double t = d * std::numbers::pi / 4.0;
        moved |= consider(from + step * Vec2{std::cos(t), std::sin(t)});
      }
      if (!moved) step *= 0.5;
    }
    if (loc == FH()) {
      if (hole_min > old_min + 0.01 * kDeg) return true;  // removed for good
      chosen = old;
      loc = start;
    }
    const VH w = cdt_.insert(Point(chosen.x, chosen.y), loc);
    w->info() = info;
    steiner_[static_cast<std::size_t>(info.id - first_id_)] = w;
    auto fc = cdt_.incident_faces(w);
    const auto done = fc;
    do fc->info() = {1, false, 0};
    while (++fc != done);
    return chosen != old;
  }

  // One repair transaction (see repair): true when kept; the faces it leaves below the target
  // join `stuck`.
  bool transaction(Vec2 x, FH loc, CdtOutput& out, std::vector<Item>& stuck) {
    stamp_ = ++last_stamp_;
    txn_vertices_.clear();
    txn_old_min_ = std::numbers::pi;
    txn_old_bad_ = 0;
    insert(x, loc, out);
    int points = 1;
    while (!queue_.empty() && points < kRepairPoints &&
           static_cast<Index>(out.steiner.size()) < r_.max_steiner) {
      const Item item = queue_.top();
      queue_.pop();
      FH f;
      if (!cdt_.is_face(item.v[0], item.v[1], item.v[2], f) || f->info().side != 1) continue;
      if (refine(f, out)) ++points;
    }
    queue_ = {};
    // The faces made and still there are all at a vertex the transaction inserted.
    // (A few hundred at most: a linear search keeps their order independent of addresses.)
    faces_.clear();
    for (const VH v : txn_vertices_) {
      auto fc = cdt_.incident_faces(v);
      const auto done = fc;
      do
        if (std::find(faces_.begin(), faces_.end(), FH(fc)) == faces_.end()) faces_.push_back(fc);
      while (++fc != done);
    }
    double new_min = std::numbers::pi;
    Index new_bad = 0;
    for (const FH f : faces_) {
      new_min = std::min(new_min, face_angle(f));
      if (angle_bad(f)) ++new_bad;
    }
    stamp_ = 0;
    if (new_bad < txn_old_bad_ || (new_bad == txn_old_bad_ && new_min > txn_old_min_ + 0.01 * kDeg)) {
      for (const FH f : faces_)
        if (angle_bad(f)) stuck.push_back({face_angle(f), {f->vertex(0), f->vertex(1), f->vertex(2)}});
      return true;
    }
    remove_last(txn_vertices_, out);
    return false;
  }

  // The gap face at vertex v whose corner holds direction d.
  FH corner_face(VH v, Vec2 d) const {
    auto fc = cdt_.incident_faces(v);
    const auto done = fc;
    do {
      if (!cdt_.is_infinite(fc) && fc->info().side == 1 && !fc->info().kept) {
        const int i = fc->index(v);
        const Vec2 p = vec(fc->vertex(Cdt::ccw(i))) - vec(v),
                   q = vec(fc->vertex(Cdt::cw(i))) - vec(v);
        if (cross(p, d) >= 0.0 && cross(d, q) >= 0.0) return fc;
      }
    } while (++fc != done);
    return FH();
  }

  // A front edge as the gap face on it and the edge's index in that face.
  struct FrontEdge {
    FH face;
    int i = -1;
  };
  enum class Outcome { fits, rejected, blocked };
  // A point to try: `spacing` is its distance to the vertices it was placed for; the walk to it
  // starts at `from`, inside the gap face `start`; `own` is the front edge whose apex it is.
  struct Candidate {
    Vec2 x;
    double spacing = 0.0;
    FH start;
    Vec2 from;
    FrontEdge own;
    VH corner;  // a fan point's corner: the front edges at it are not checked
  };
  struct Evaluation {
    Outcome outcome = Outcome::rejected;
    FrontEdge edge;        // blocked: the front edge in the way
    FH loc;                // fits: the face holding x
    double fan_min = 0.0;  // fits: the smallest angle of the faces x would make
  };

  // Walks the straight segment from s (inside gap face f) to x across free edges: the gap face
  // holding x (closed), or the first front edge the segment crosses (blocked).
  Evaluation walk(FH f, const Point& s, const Point& x) const {
    FH cur = f;
    for (int step = 0; step < 1 << 16; ++step) {
      int exit = -1;
      for (int i = 0; i < 3 && exit < 0; ++i) {
        const Point& a = cur->vertex(Cdt::ccw(i))->point();
        const Point& b = cur->vertex(Cdt::cw(i))->point();
        if (CGAL::orientation(a, b, x) != CGAL::RIGHT_TURN) continue;  // x not beyond a-b
        const auto oa = CGAL::orientation(s, x, a), ob = CGAL::orientation(s, x, b);
        if (oa == ob && oa != CGAL::COLLINEAR) continue;  // the segment passes a-b by
        exit = i;
      }
      if (exit < 0) return {Outcome::fits, {}, cur, 0.0};
      if (cur->is_constrained(exit)) return {Outcome::blocked, {cur, exit}, FH(), 0.0};
      cur = cur->neighbor(exit);
    }
    return {};
  }

  // Whether c may be inserted: in the gap, visible from the candidate's walk start, its cavity
  // holding `must_go` (so the bad face goes) and the own edge's face, seeing no other front edge
  // of its cavity under more than accept_apex_, and no nearer than kNearest * spacing to a vertex
  // it would join when `near_check`. Leaves the cavity's boundary in edges_. With `must_beat`,
  // the caller only wants a fit whose fan_min beats that bar: a point whose fan does not comes
  // out rejected as soon as that shows, whatever else would have been found.
  Evaluation evaluate(const Candidate& c, FH must_go, bool near_check,
                      const AngleBar* must_beat = nullptr) {
    if (!std::isfinite(c.x.x) || !std::isfinite(c.x.y)) return {};
    const Point x(c.x.x, c.x.y);
    Evaluation e = walk(c.start, Point(c.from.x, c.from.y), x);
    if (e.outcome != Outcome::fits) return e;
    Cdt::Locate_type lt;
    int li;
    const FH loc = cdt_.locate(x, lt, li, e.loc);
    if (lt != Cdt::FACE && lt != Cdt::EDGE) return {};
    if (loc->info().side != 1 || loc->info().kept) return {};
    if (lt == Cdt::EDGE && loc->is_constrained(li)) return {Outcome::blocked, {loc, li}, FH(), 0.0};
    // The edges of loc that bound the cavity (by CGAL's own rule: constrained, or the face
    // beyond not in conflict) give fan faces before the cavity is searched; the boundary edge
    // is reported from the face beyond, so a and b come in the order used below.
    if (must_beat != nullptr)
      for (int j = 0; j < 3; ++j) {
        const VH a = loc->vertex(Cdt::ccw(j)), b = loc->vertex(Cdt::cw(j));
        if (must_beat->min_angle_below(vec(a), vec(b), c.x, true) &&
            (loc->is_constrained(j) || !cdt_.test_conflict(x, loc->neighbor(j))))
          return {};
      }
    faces_.clear();
    edges_.clear();
    cdt_.get_conflicts_and_boundary(x, std::back_inserter(faces_), std::back_inserter(edges_), loc);
    if (must_go != FH() && std::find(faces_.begin(), faces_.end(), must_go) == faces_.end())
      return {};
    if (c.own.face != FH() && std::find(faces_.begin(), faces_.end(), c.own.face) == faces_.end())
      return {};
    if (must_beat != nullptr)
      for (const auto& [g, i] : edges_)
        if (must_beat->min_angle_below(vec(g->vertex(Cdt::cw(i))), vec(g->vertex(Cdt::ccw(i))),
                                       c.x, true))
          return {};
    const VH own_a = c.own.face != FH() ? c.own.face->vertex(Cdt::ccw(c.own.i)) : VH();
    const VH own_b = c.own.face != FH() ? c.own.face->vertex(Cdt::cw(c.own.i)) : VH();
    const double near = kNearest * c.spacing;
    double worst = accept_apex_;
    double fan_min = std::numbers::pi;
    Evaluation blocked;
    for (const auto& [g, i] : edges_) {
      const VH a = g->vertex(Cdt::cw(i)), b = g->vertex(Cdt::ccw(i));
      // x joins every vertex of its cavity's boundary: none may be much nearer than the vertices
      // x was placed for (a circumcentre's are the nearest of all; an off-centre can land next
      // to a vertex of a narrow place, which would start a cascade of ever smaller faces).
      if (near_check && norm(vec(a) - c.x) < near) return {};
      fan_min = std::min(fan_min, min_angle(vec(a), vec(b), c.x));
      if (!g->is_constrained(i) || (a == own_a && b == own_b) || (a == own_b && b == own_a) ||
          (c.corner != VH() && (a == c.corner || b == c.corner)))
        continue;
      // Inside the lens but short of the forced angle, x may still give the edge a good
      // triangle (an apex off to one side of a long edge).
      const double angle = apex_angle(c.x, vec(a), vec(b));
      if (angle > worst && (angle > forced_apex_ - 1.0 * kDeg ||
                            min_angle(vec(a), vec(b), c.x) < target_ + 1.0 * kDeg)) {
        worst = angle;
        const FH inside = g->neighbor(i);  // the cavity face on the edge, in the gap
        blocked = {Outcome::blocked, {inside, inside->index(g)}, FH(), 0.0};
      }
    }
    if (blocked.outcome == Outcome::blocked) return blocked;
    return {Outcome::fits, {}, loc, fan_min};
  }

  // Apexes of front edge e (see the class comment): on its gap side, inside the circumcircle of
  // its face (the current apex sees it under phi), seeing it under psi with base angles split
  // evenly, or unevenly to keep clear of a vertex near one end.
  void add_edge_apexes(FrontEdge e, std::vector<Candidate>& out) const {
    const Vec2 a = vec(e.face->vertex(Cdt::ccw(e.i))), b = vec(e.face->vertex(Cdt::cw(e.i)));
    const Vec2 p = vec(e.face->vertex(e.i));
    const double phi = apex_angle(p, a, b);
    const double limit = forced_apex_ - 1.0 * kDeg;
    if (!(phi < limit)) return;  // already inside the lens: forced by the fronts
    const Vec2 ab = b - a;
    const double len = norm(ab);
    const Vec2 from = (a + b + p) / 3.0;
    double tried = 0.0;
    for (const double deg : {60.0, 90.0, 115.0, 135.0}) {
      double psi = std::max(deg * kDeg, phi + 5.0 * kDeg);
      if (psi > limit) psi = 0.5 * (phi + limit);
      if (psi <= tried) continue;
      tried = psi;
      const double even = 0.5 * (std::numbers::pi - psi);
      const double low = std::max(target_ + 3.0 * kDeg, (std::numbers::pi - psi) / 3.0);
      for (const double at_a : {even, std::numbers::pi - psi - low, low}) {
        if (at_a < target_) continue;
        const double at_b = std::numbers::pi - psi - at_a;
        // Law of sines: |a x| / sin(at_b) = |a b| / sin(psi); x is at_a counter-clockwise of a->b.
        const double r = len * std::sin(at_b) / std::sin(psi);
        const double cs = std::cos(at_a), sn = std::sin(at_a);
        const Vec2 dir{(ab.x * cs - ab.y * sn) / len, (ab.x * sn + ab.y * cs) / len};
        const Vec2 x = a + r * dir;
        out.push_back({x, std::min(r, norm(x - b)), e.face, from, e, {}});
      }
    }
  }

  // Refines bad face f (see the class comment): true when a point went in.
  bool refine(FH f, CdtOutput& out) {
    FH loc;
    if (candidates_for(f, candidates_, loc)) {
      insert(candidates_.front().x, loc, out);
      return true;
    }
    // Each insertion must improve the faces it touches, so narrow places cannot cascade.
    const double bar = std::min(target_, face_angle(f) + 1.0 * kDeg);
    double best = bar;
    Vec2 chosen;
    AngleBar best_bar(best);
    for (const Candidate& c : candidates_) {
      const Evaluation ev = evaluate(c, f, false, &best_bar);
      if (ev.outcome == Outcome::fits && ev.fan_min > best) {
        best = ev.fan_min;
        best_bar = AngleBar(best);
        chosen = c.x;
        loc = ev.loc;
      }
    }
    if (loc == FH()) return false;
    insert(chosen, loc, out);
    return true;
  }

  // The points to try for bad face f. When the first choice (the circumcentre, or the
  // off-centre) fits, it is alone in `list` and true is returned with its face in `loc`.
  bool candidates_for(FH f, std::vector<Candidate>& list, FH& loc) {
    list.clear();
    // Shortest edge p-q, opposite vertex r: the new point goes on the bisector of p-q, on r's side.
    int k = 0;
    double shortest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      const double len = norm(vec(f->vertex(Cdt::ccw(i))) - vec(f->vertex(Cdt::cw(i))));
      if (len < shortest) {
        shortest = len;
        k = i;
      }
    }
    const Vec2 p = vec(f->vertex(Cdt::ccw(k))), q = vec(f->vertex(Cdt::cw(k))),
               r = vec(f->vertex(k));
    const Vec2 from = (p + q + r) / 3.0;
    const Vec2 cc = circumcentre(p, q, r);
    const Vec2 m = 0.5 * (p + q);
    const double d_cc = norm(cc - m);
    if (!(d_cc > 0.0) || !std::isfinite(d_cc)) return false;
    const Vec2 dir = (1.0 / d_cc) * (cc - m);
    // The circumcentre, or Ungor's off-centre when it is nearer (p-q-c' meets the target at c',
    // with a degree of margin).
    const double d_off = 0.5 * shortest / std::tan(0.5 * (target_ + 1.0 * kDeg));
    const Vec2 first = d_cc <= d_off ? cc : m + d_off * dir;
    const Evaluation e = evaluate({first, norm(first - p), f, from, {}, {}}, f, true);
    if (e.outcome == Outcome::fits) {
      list.push_back({first, norm(first - p), f, from, {}, {}});
      loc = e.loc;
      return true;
    }
    // Blocked or rejected: the blocking edge's apexes, the apexes of the face's own front edges,
    // and the points of the bisector that see p-q under 60 and 90 degrees (inside the
    // circumcircle: they destroy f). refine takes the one whose faces have the largest smallest
    // angle when that beats the face it destroys (or the target, for a face too large).
    if (e.outcome == Outcome::blocked) add_edge_apexes(e.edge, list);
    for (int i = 0; i < 3; ++i)
      if (f->is_constrained(i) &&
          !(e.outcome == Outcome::blocked && e.edge.face == f && e.edge.i == i))
        add_edge_apexes({f, i}, list);
    for (const double d : {0.5 * shortest / std::tan(30.0 * kDeg), 0.5 * shortest})
      if (d < d_cc) list.push_back({m + d * dir, norm(m + d * dir - p), f, from, {}, {}});
    // Inside f itself, where nothing else fits: its incentre, and the points that see each of
    // its other edges under 90 degrees when they lie inside f.
    {
      const double la = norm(q - r), lb = norm(r - p), lc = shortest;
      const Vec2 in = (la * p + lb * q + lc * r) / (la + lb + lc);
      list.push_back(
          {in, std::min({norm(in - p), norm(in - q), norm(in - r)}), f, from, {}, {}});
      for (const auto& [u, v] : {std::pair{q, r}, std::pair{r, p}}) {
        const Vec2 uv = v - u;
        const Vec2 x = 0.5 * (u + v) + 0.5 * Vec2{-uv.y, uv.x};  // f is counter-clockwise
        if (orient2d(p, q, x) > 0 && orient2d(q, r, x) > 0 && orient2d(r, p, x) > 0)
          list.push_back({x, 0.5 * norm(uv), f, from, {}, {}});
      }
    }
    return false;
  }

  static Vec2 circumcentre(Vec2 a, Vec2 b, Vec2 c) {
    // Relative to a, to keep round-off small far from the origin.
    const Vec2 u = b - a, v = c - a;
    const double d = 2.0 * cross(u, v);
    const double uu = dot(u, u), vv = dot(v, v);
    return a + Vec2{(v.y * uu - u.y * vv) / d, (u.x * vv - v.x * uu) / d};
  }

  void insert(Vec2 c, FH loc, CdtOutput& out) {
    // Linear interpolation of the size field over the face that contains c.
    const Vec2 a = vec(loc->vertex(0)), b = vec(loc->vertex(1)), d = vec(loc->vertex(2));
    const double total = cross(b - a, d - a);
    const double w0 = cross(b - c, d - c) / total, w1 = cross(d - c, a - c) / total;
    const double h = w0 * loc->vertex(0)->info().h + w1 * loc->vertex(1)->info().h +
                     (1.0 - w0 - w1) * loc->vertex(2)->info().h;
    if (stamp_ != 0) {
      // In a repair transaction: the faces it destroys that were there before it.
      faces_.clear();
      edges_.clear();
      cdt_.get_conflicts_and_boundary(Point(c.x, c.y), std::back_inserter(faces_),
                                      std::back_inserter(edges_), loc);
      for (const FH f : faces_)
        if (f->info().stamp != stamp_) {
          txn_old_min_ = std::min(txn_old_min_, face_angle(f));
          if (angle_bad(f)) ++txn_old_bad_;
        }
    }
    const VH v = cdt_.insert(Point(c.x, c.y), loc);
    v->info() = {next_id_++, h};
    steiner_.push_back(v);
    out.steiner.push_back(c);
    if (stamp_ != 0) txn_vertices_.push_back(v);
    // Every face the insertion made is incident to v and lies in the gap: flips never cross a
    // constrained edge, and c is strictly inside the gap.
    auto fc = cdt_.incident_faces(v);
    const auto done = fc;
    do {
      fc->info().side = 1;
      fc->info().stamp = stamp_;
      push(fc);
    } while (++fc != done);
  }

  Cdt& cdt_;
  CdtRefinement r_;
  double target_;
  AngleBar target_bar_;
  double forced_apex_ = 0.0;  // an apex seeing its front edge under more: bad for good
  double accept_apex_ = 0.0;  // a new point may see the front edges of its cavity under this
  Index next_id_;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue_;
  std::vector<FH> faces_;
  std::vector<Cdt::Edge> edges_;
  std::vector<Candidate> candidates_;
  static constexpr int kRepairTries = 3;     // candidates tried per face left below the target
  static constexpr int kRepairPoints = 48;   // points per repair transaction
  static constexpr int kSmoothPasses = 8;
  static constexpr int kCompassSteps = 24;
  Index first_id_ = 0;
  std::vector<VH> steiner_;                  // by id - first_id_; null once removed
  std::vector<std::pair<Index, VH>> touched_;  // smooth(): the vertices one pass touched
  unsigned stamp_ = 0;                       // the open repair transaction, or 0
  unsigned last_stamp_ = 0;
  std::vector<VH> txn_vertices_;
  std::vector<VH> fan_;
  double txn_old_min_ = 0.0;
  Index txn_old_bad_ = 0;
};

}  // namespace
}  // namespace hymesh::detail
