#pragma once
// What every accelerator reports about its build (Embree's BVHNStatistics,
// pbrt's STAT_* counters and tinybvh's NodeCount/SAHCost, in one struct).

#include <cstddef>
#include <cstdint>
#include <string>

namespace whitted {

struct AccelStats {
  std::string name;
  double build_ms = 0.0;
  size_t primitives = 0;
  size_t bytes = 0;
  size_t nodes = 0;
  size_t leaves = 0;
  size_t max_depth = 0;
  double avg_leaf_size = 0.0;
  double sah_cost = 0.0;
  double empty_share = 0.0;  ///< grid and octree: share of cells (leaves) holding no primitive
  size_t references =
      0;  ///< primitive references in leaves (> primitives when they are duplicated)

  /// For structures whose leaves reference primitives (possibly more than once):
  /// fills references, bytes and average leaf fill, and turns `empty_share`,
  /// counted as empty leaves during the build, into a share of the leaves.
  void finish_leaves(size_t reference_count, size_t node_bytes) {
    references = reference_count;
    empty_share = leaves ? empty_share / double(leaves) : 0.0;
    avg_leaf_size = leaves ? double(reference_count) / double(leaves) : 0.0;
    bytes = node_bytes + reference_count * sizeof(uint32_t);
  }

  double bytes_per_primitive() const {
    return primitives ? double(bytes) / double(primitives) : 0.0;
  }
};

}  // namespace whitted
