#pragma once
// Adaptive octree: a node holding more than a leaf's worth of primitives (and
// above the maximum depth) splits at its centre into 8 cells; a primitive is
// referenced from every cell its box overlaps. Children are visited in ray
// order; a cell entered beyond the current hit is skipped, so a hit is final
// only once no unvisited cell starts before it.

#include "accel/accel_options.h"
#include "accel/accel_stats.h"
#include "accel/traversal_stats.h"
#include "accel/traversal_verbs.h"
#include "scene/geometry.h"

#include <span>
#include <vector>

namespace whitted {

class Octree : public TraversalVerbs<Octree> {
 public:
  struct Config {
    int max_leaf_size = 16;  ///< a cell with more primitives splits (while below max_depth)
    int max_depth = 12;      ///< the root has depth 0
    /// A split whose children hold more than this many references per primitive
    /// of the parent is not made: the primitives straddle the cell and dividing
    /// it only multiplies them (without this, dense clusters blow up memory).
    double max_duplication = 3.0;
    static Config from(const AccelOptions& options);
  };
  static constexpr const char* kName = "octree";
  static constexpr uint32_t kInterior = 0xFFFFFFFFu;

  /// 32 bytes. An interior node's 8 children are contiguous from `first`
  /// (child c covers the octant with x high if c & 1, y high if c & 2, z high if c & 4).
  struct Node {
    Aabb box;
    uint32_t first;  ///< first child (interior) or first reference (leaf)
    uint32_t count;  ///< references in a leaf, kInterior otherwise
  };

  Octree() = default;
  explicit Octree(Config config) : config_(config) {}

  void build(const Geometry& geometry, std::span<const Aabb> boxes, std::span<const Vec3> centres);
  AccelStats stats() const { return stats_; }
  std::span<const Node> nodes() const { return nodes_; }

 private:
  friend class TraversalVerbs<Octree>;
  template <bool kAnyHit, bool kCount>
  bool traverse(const Ray& ray, Hit& hit, TraversalStats* stats) const;
  void split(uint32_t node, std::vector<uint32_t>& prims, std::span<const Aabb> boxes, int depth);

  Config config_;
  const Geometry* geometry_ = nullptr;
  std::vector<Node> nodes_;
  std::vector<uint32_t> refs_;
  AccelStats stats_;
};

}  // namespace whitted
