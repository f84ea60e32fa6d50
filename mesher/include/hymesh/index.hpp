#pragma once
// The integer id of everything the mesher indexes (points, cells, tree nodes, items of the
// spatial indexes), defined once for the data model and the boxes: 32 bits keep the flat
// arrays small.
#include <cstdint>

namespace hymesh {

using Index = std::int32_t;

}  // namespace hymesh
