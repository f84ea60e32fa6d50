#pragma once
// Venkatakrishnan's limiter (Venkatakrishnan, AIAA 93-0880, eq. 5): per cell and primitive
// variable, phi = min over faces of
//   (D1^2 + eps^2 + 2 D1 D2) / (D1^2 + 2 D2^2 + D1 D2 + eps^2),
// D2 = grad q . (x_face - x_cell), D1 = (max or min of the neighbours' q) - q_cell, with the
// threshold eps = kappa q_ref, q_ref the variable's free-stream scale.
//
// Why a threshold that does not shrink with the cell: in smooth flow D1 and D2 are O(h), and
// phi = 1 - O((D / eps)^2), so a fixed eps leaves the reconstruction untouched as h -> 0 and
// keeps second order (Wang's scaling, here in free-stream units so that phi stays a local,
// differentiable function of the state). Venkatakrishnan's own eps^2 = (K h)^3 shrinks faster
// than D^2 ~ h^2, so it switches on at every smooth extremum of a fine mesh: the manufactured
// solutions' density order fell to 1.4-1.6 with it. It also makes phi a ratio of round-off
// differences in the nearly uniform far field, where the limiter then flickers and stalls
// Newton's method. At a shock D1 is the jump, O(q_ref) >> eps: the limiter acts as usual.
#include <span>

#include "hymesh/gradient.hpp"

namespace hymesh {

using LimiterValues = std::array<double, 4>;

void venkatakrishnan_limiter(const FvGeometry& g, std::span<const Primitive> W,
                             std::span<const Primitive> face_W, std::span<const PrimitiveGradient> grad,
                             double kappa, const std::array<double, 4>& q_ref,
                             std::span<LimiterValues> phi);

}  // namespace hymesh
