#pragma once
// Loops shorter than this run on one thread: below it, waking the OpenMP team costs more than
// the loop (and on a loaded machine a descheduled thread stalls every barrier).
#include "hymesh/mesh.hpp"

namespace hymesh {
inline constexpr Index kMinParallelLoop = 4096;
}
