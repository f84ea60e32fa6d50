#include <gtest/gtest.h>

#include "hymesh/error.hpp"
#include "hymesh/geometry_check.hpp"
#include "hymesh/random_geometry.hpp"

using namespace hymesh;

namespace {

Geometry with_box(const RandomGeometry& r) {
  Geometry g;
  Loop outer;
  outer.is_outer = true;
  outer.points = {{-1.0, -1.0}, {2.0, -1.0}, {2.0, 2.0}, {-1.0, 2.0}};
  outer.segment_marker.assign(4, g.marker_id("farfield"));
  g.loops.push_back(outer);
  for (const auto& b : r.bodies) {
    Loop l;
    l.points = b;
    l.segment_marker.assign(b.size(), g.marker_id("wall"));
    g.loops.push_back(l);
  }
  return g;
}

TEST(RandomGeometry, EverySeedIsValidAndKeepsItsGaps) {
  const RandomGeometryOptions o;
  int with_passage = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE(seed);
    const RandomGeometry r = random_geometry(seed, o);
    ASSERT_GE(static_cast<int>(r.bodies.size()), 1);
    ASSERT_LE(static_cast<int>(r.bodies.size()), o.max_bodies);
    Geometry g = with_box(r);
    const GeometryReport rep = validate_geometry(g);
    // Bodies come clockwise already: nothing is reversed.
    EXPECT_TRUE(rep.notes.empty());
    for (std::size_t i = 0; i < r.bodies.size(); ++i) {
      for (Vec2 p : r.bodies[i]) {
        EXPECT_GE(p.x, 0.0);
        EXPECT_LE(p.y, 1.0);
      }
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_GE(loop_distance(r.bodies[i], r.bodies[j]), o.min_gap);
    }
    if (r.bodies.size() > 1 && r.narrowest_gap <= o.passage_gap) ++with_passage;
  }
  // The generator aims at narrow passages: most seeds have one.
  EXPECT_GT(with_passage, 20);
}

TEST(RandomGeometry, SameSeedSameGeometryOtherSeedOther) {
  const RandomGeometry a = random_geometry(11), b = random_geometry(11), c = random_geometry(12);
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (std::size_t k = 0; k < a.bodies.size(); ++k) EXPECT_EQ(a.bodies[k], b.bodies[k]);
  EXPECT_NE(a.bodies.front(), c.bodies.front());
}

TEST(RandomGeometry, BadOptionsAreInputErrors) {
  RandomGeometryOptions o;
  o.max_bodies = 0;
  EXPECT_THROW(random_geometry(1, o), InputError);
  o = {};
  o.min_gap = 0.0;
  EXPECT_THROW(random_geometry(1, o), InputError);
  o = {};
  o.min_corners = 2;
  EXPECT_THROW(random_geometry(1, o), InputError);
}

}  // namespace
