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

#include <bit>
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
  static constexpr uint32_t kInterior = 0x80000000u;

  /// 8 bytes; boxes are implicit (halved from the root box on the way down).
  /// An interior node stores only its non-empty children, contiguous from
  /// `index` in octant order (octant c has x high if c & 1, y high if c & 2,
  /// z high if c & 4), and `info` = kInterior | the 8-bit mask of which exist.
  /// A leaf holds `info` references from `index`.
  struct Node {
    uint32_t index;
    uint32_t info;
    bool interior() const { return info & kInterior; }
    uint32_t child_mask() const { return info & 0xFFu; }
    /// The node of octant c (whose mask bit is set).
    uint32_t child(unsigned c) const {
      return index + static_cast<uint32_t>(std::popcount(child_mask() & ((1u << c) - 1u)));
    }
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
  struct Part;
  void split(Part& out, uint32_t node, const Vec3& lo, std::vector<uint32_t>& prims,
             std::span<const Aabb> boxes, int depth) const;
  /// The box of octant c of a cell at `depth` whose low corner is `lo`.
  Aabb octant(const Vec3& lo, int depth, unsigned c) const {
    const Vec3& half = level_size_[static_cast<size_t>(depth) + 1];
    const Vec3 clo = lo + Vec3(float(c & 1u), float((c >> 1) & 1u), float((c >> 2) & 1u)) * half;
    return {clo, clo + half};
  }

  Config config_;
  const Geometry* geometry_ = nullptr;
  Aabb box_;
  std::vector<Vec3> level_size_;  ///< cell extent per depth
  std::vector<Node> nodes_;
  std::vector<uint32_t> refs_;
  AccelStats stats_;
};

}  // namespace whitted
