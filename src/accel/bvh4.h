#pragma once
// Four-wide BVH: the binned SAH binary tree of bvh.h collapsed into nodes of up
// to four children whose boxes are stored SoA and tested together with SSE
// (Wald et al. 2008, "Getting rid of packets"; Embree's BVH4), over leaves of
// four-triangle blocks (tri4.h). Closest-hit rays visit hit children nearest
// first; shadow rays skip the sort. The lane-wise slab test is the same
// arithmetic as the scalar intersect_box (same NaN rules, same conservative
// slack), so the answers are identical to list's.

#include "accel/bvh.h"
#include "accel/tri4.h"

namespace whitted {

/// 128 bytes, two cache lines: four child boxes SoA, then per child its node
/// index (interior) or first leaf block (leaf: count > 0 blocks).
struct alignas(64) Bvh4Node {
  float lo_x[4], hi_x[4], lo_y[4], hi_y[4], lo_z[4], hi_z[4];
  uint32_t child[4];
  uint8_t count[4];  ///< 0: interior child (or an empty slot, see valid)
  uint32_t valid;    ///< bit i set when slot i holds a child
  uint32_t pad[2];
};
static_assert(sizeof(Bvh4Node) == 128);

class Bvh4 : public TraversalVerbs<Bvh4> {
 public:
  struct Config {
    Bvh::Config binary;  ///< the tree that is collapsed (same knobs as bvh, under bvh4.*)
    static Config from(const AccelOptions& options);
  };
  static constexpr const char* kName = "bvh4";

  Bvh4() = default;
  explicit Bvh4(Config config) : config_(config) {}

  void build(const Geometry& geometry, std::span<const Aabb> boxes, std::span<const Vec3> centres);
  AccelStats stats() const { return stats_; }

 private:
  friend class TraversalVerbs<Bvh4>;
  template <bool kAnyHit, bool kCount>
  bool traverse(const Ray& ray, Hit& hit, TraversalStats* stats) const;

  /// Fills the allocated wide node `self` from the binary subtree at `node`.
  void collapse(std::span<const BvhNode> binary, std::span<const BvhLeafPrim> prims, uint32_t node,
                uint32_t self);
  /// Packs a binary leaf's primitives into blocks, triangles first; returns the first.
  uint32_t pack_leaf(std::span<const BvhLeafPrim> prims, uint8_t& block_count);

  Config config_;
  const Geometry* geometry_ = nullptr;
  std::vector<Bvh4Node> nodes_;
  std::vector<Tri4Block> blocks_;
  bool has_others_ = false;  ///< some lane holds a sphere or quadric
  AccelStats stats_;
};

}  // namespace whitted
