#pragma once
// Venkatakrishnan's limiter (Venkatakrishnan, AIAA 93-0880, eq. 5): per cell and primitive
// variable, phi = min over faces of
//   (D1^2 + eps^2 + 2 D1 D2) / (D1^2 + 2 D2^2 + D1 D2 + eps^2),
// D2 = grad q . (x_face - x_cell), D1 = (max or min of the neighbours' q) - q_cell, with
// eps^2 = (K h)^3 q_ref^2, h = sqrt(cell area). q_ref scales eps to each variable's size so the
// limiter behaves the same in any units. "Freezing" (keeping phi fixed once the residual has
// dropped) is done by the caller: it simply stops calling this.
#include <span>

#include "hymesh/gradient.hpp"

namespace hymesh {

using LimiterValues = std::array<double, 4>;

void venkatakrishnan_limiter(const FvGeometry& g, std::span<const Primitive> W,
                             std::span<const Primitive> face_W, std::span<const PrimitiveGradient> grad,
                             double K, const std::array<double, 4>& q_ref,
                             std::span<LimiterValues> phi);

}  // namespace hymesh
