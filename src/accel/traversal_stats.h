#pragma once
// Per-ray cost counters. The counting traversal is a separate template
// instantiation, so the plain render path carries none of this.

#include <cstdint>

namespace whitted {

struct TraversalStats {
  uint64_t nodes = 0;  ///< nodes (or cells) visited
  uint64_t tests = 0;  ///< primitive intersection tests

  uint64_t cost() const { return nodes + tests; }
  TraversalStats& operator+=(const TraversalStats& o) {
    nodes += o.nodes;
    tests += o.tests;
    return *this;
  }
};

}  // namespace whitted
