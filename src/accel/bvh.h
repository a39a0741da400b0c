#pragma once
// Binary BVH: binned SAH build (parallel with oneTBB), nodes flattened in
// depth-first order in one array, ordered front-to-back traversal with an
// explicit stack, any-hit early exit for shadow rays, and the conservative slab
// test of NUMERICS.md H6.

#include "accel/accel_options.h"
#include "accel/accel_stats.h"
#include "accel/traversal_stats.h"
#include "accel/traversal_verbs.h"
#include "scene/geometry.h"

#include <span>
#include <vector>

namespace whitted {

/// 32 bytes: the box, then for a leaf its first primitive and count, for an
/// interior node the index of its second child (the first is the next node).
struct BvhNode {
  Vec3 lo;
  uint32_t index;
  Vec3 hi;
  uint16_t count;  ///< 0 for an interior node
  uint16_t axis;   ///< split axis (interior)

  bool is_leaf() const { return count != 0; }
  Aabb box() const { return {lo, hi}; }
};
static_assert(sizeof(BvhNode) == 32);

/// A leaf entry: the primitive and, for a triangle, a copy of its vertices, so
/// a leaf's tests read one contiguous run instead of an id, an index triple and
/// three scattered vertices each.
struct BvhLeafPrim {
  Vec3 v0, v1, v2;  ///< unused (zero) for spheres and quadrics
  uint32_t prim;
};
static_assert(sizeof(BvhLeafPrim) == 40);

class Bvh : public TraversalVerbs<Bvh> {
 public:
  struct Config {
    int bins = 16;                  ///< SAH bins per axis (2 to 32)
    int max_leaf_size = 8;          ///< a node with more primitives is always split
    float traversal_cost = 1.f;     ///< SAH cost of visiting a node
    float intersection_cost = 1.f;  ///< SAH cost of one primitive test
    /// Primitives tested together: the SAH counts a leaf of n as ceil(n / leaf_block)
    /// tests (Embree's block-aware SAH), so wide leaves fill their lanes.
    int leaf_block = 1;
    /// Spatial splits (SBVH, sbvh_build.cpp): slower to build, fewer overlapping
    /// boxes on meshes with long or unevenly sized triangles.
    bool spatial_splits = false;
    float split_budget = 0.5f;  ///< duplicate references allowed, per primitive
    float split_alpha = 1e-5f;  ///< child overlap, as a share of the root's area, that tries one
    /// Reads `name.KEY` options over `defaults` (bvh4 collapses a tree built with
    /// the same knobs).
    static Config from(const AccelOptions& options, const char* name, Config defaults);
    static Config from(const AccelOptions& options, const char* name = kName) {
      return from(options, name, Config{});
    }
  };
  static constexpr const char* kName = "bvh";

  Bvh() = default;
  explicit Bvh(Config config) : config_(config) {}

  /// Builds over the boxes and centres of the bounded primitives (ids = indices).
  /// Primitives with non-finite boxes are left out: they cannot be hit.
  void build(const Geometry& geometry, std::span<const Aabb> boxes, std::span<const Vec3> centres);

  AccelStats stats() const { return stats_; }
  std::span<const BvhNode> nodes() const { return nodes_; }
  std::span<const BvhLeafPrim> leaf_prims() const { return leaf_prims_; }

 private:
  friend class TraversalVerbs<Bvh>;
  template <bool kAnyHit, bool kCount>
  bool traverse(const Ray& ray, Hit& hit, TraversalStats* stats) const;

  Config config_;
  const Geometry* geometry_ = nullptr;
  std::vector<BvhNode> nodes_;
  std::vector<BvhLeafPrim> leaf_prims_;  ///< in leaf order: node.index is the first
  AccelStats stats_;
};

}  // namespace whitted
