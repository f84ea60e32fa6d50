#pragma once
// Exact geometric predicates on double coordinates. A fast floating-point evaluation is used when
// its error bound proves the sign; otherwise the determinant is evaluated exactly with
// floating-point expansions (error-free transformations: two-sum and fused multiply-add
// two-product), so in/out, orientation and crossing decisions never depend on an epsilon.
#include "hymesh/vec2.hpp"

namespace hymesh {

// Sign of the signed area of triangle (a, b, c): +1 counter-clockwise, -1 clockwise, 0 collinear.
int orient2d(Vec2 a, Vec2 b, Vec2 c);

// True when closed segments [p0,p1] and [q0,q1] share at least one point.
bool segments_intersect(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1);
// True when the segments cross at a single point interior to both (no shared endpoint, not
// collinear): the test that two mesh edges "cross".
bool segments_cross_properly(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1);

}  // namespace hymesh
