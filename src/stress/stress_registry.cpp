#include "stress/stress.h"

namespace whitted {

std::span<const StressTest> stress_tests() {
  static const StressTest kTests[] = {
      {"N1", "triangle re-intersection", stress_n1},
      {"N2", "convex re-intersection: spheres and quadrics", stress_n2},
      {"N3", "self-shadow acne in images", stress_n3},
      {"N4", "closed-mesh leaks", stress_n4},
      {"N5", "traversal conservativeness", stress_n5},
      {"N6", "far and small spheres", stress_n6},
      {"N7", "quadric degeneracies", stress_n7},
      {"N8", "Fresnel and Snell sweep", stress_n8},
      {"N9", "transparent white furnace", stress_n9},
      {"N10", "contact leaks", stress_n10},
      {"N11", "slab truth table", stress_n11},
      {"N12", "conservative slab factor", stress_n12},
      {"N13", "far-origin robustness", stress_n13},
      {"N14", "far-origin accuracy", stress_n14},
      {"N15", "exact scale invariance", stress_n15},
      {"N16", "thin shells", stress_n16},
      {"N17", "degenerate triangle injection", stress_n17},
      {"N18", "axis-aligned rays on lattice planes", stress_n18},
      {"N19", "coincident interfaces", stress_n19},
  };
  return kTests;
}

}  // namespace whitted
