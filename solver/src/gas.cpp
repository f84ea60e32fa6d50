#include "hymesh/gas.hpp"

#include <numbers>

namespace hymesh {

Primitive freestream_state(double mach, double alpha_deg) {
  const double a = alpha_deg * std::numbers::pi / 180.0;
  return {1.0, mach * std::cos(a), mach * std::sin(a), 1.0 / kGamma};
}

}  // namespace hymesh
