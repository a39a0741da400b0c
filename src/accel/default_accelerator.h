#pragma once
// The structure a render uses unless told otherwise: the fastest this CPU can
// run (bvh8 with AVX2, else bvh4; docs/performance.md has the measurements).

#include <string>

namespace whitted {

std::string default_accelerator();

}  // namespace whitted
