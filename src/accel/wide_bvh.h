#pragma once
// Wide BVHs: the binned SAH binary tree of bvh.h, built with a block-aware SAH,
// collapsed into nodes of up to N children whose boxes are stored SoA and
// tested together (Wald et al. 2008, "Getting rid of packets"; Embree's BVH4
// and BVH8), over leaves of four-triangle blocks (tri4.h). bvh4 tests its four
// boxes with SSE; bvh8 its eight with AVX2, compiled for AVX2 alone
// (bvh8.cpp) and offered only where the CPU has it. Closest-hit rays visit hit
// children nearest first; shadow rays skip the sort. The lane-wise slab test is
// the same arithmetic as the scalar intersect_box (same NaN rules, same
// conservative slack), so the answers are identical to list's.

#include "accel/bvh.h"
#include "accel/tri4.h"

namespace whitted {

/// N child boxes SoA, then per child its node index (interior) or first leaf
/// block (leaf: count > 0 blocks). 128 bytes for N = 4, 256 for N = 8.
template <int N>
struct alignas(64) WideNode {
  float lo_x[N], hi_x[N], lo_y[N], hi_y[N], lo_z[N], hi_z[N];
  uint32_t child[N];
  uint8_t count[N];  ///< 0: interior child (or an empty slot, see valid)
  uint32_t valid;    ///< bit i set when slot i holds a child
};
static_assert(sizeof(WideNode<4>) == 128);
static_assert(sizeof(WideNode<8>) == 256);

/// What a traversal reads: the arrays of a built WideBvh.
template <int N>
struct WideView {
  const WideNode<N>* nodes;
  size_t node_count;
  const Tri4Block* blocks;
  const Geometry* geometry;
  bool has_others;  ///< some lane holds a sphere or quadric
};

/// The traversals, each defined in the translation unit built for its
/// instruction set (bvh4.cpp: SSE, bvh8.cpp: AVX2).
template <bool kAnyHit, bool kCount>
bool traverse_bvh4(const WideView<4>& view, const Ray& ray, Hit& hit, TraversalStats* stats);
template <bool kAnyHit, bool kCount>
bool traverse_bvh8(const WideView<8>& view, const Ray& ray, Hit& hit, TraversalStats* stats);

/// Rays traced together by intersect_packet.
inline constexpr int kMaxPacket = 8;
unsigned traverse_bvh4_packet(const WideView<4>& view, const Ray* rays, Hit* hits, unsigned active);
unsigned traverse_bvh8_packet(const WideView<8>& view, const Ray* rays, Hit* hits, unsigned active);

template <int N>
class WideBvh : public TraversalVerbs<WideBvh<N>> {
 public:
  struct Config {
    Bvh::Config binary;  ///< the tree that is collapsed (same knobs as bvh, under bvhN.*)
    static Config from(const AccelOptions& options);
  };
  static constexpr const char* kName = N == 4 ? "bvh4" : "bvh8";

  /// Whether this CPU can run the traversal (bvh8: AVX2).
  static bool supported();

  WideBvh() = default;
  explicit WideBvh(Config config) : config_(config) {}

  /// Throws InputError when the CPU cannot run it (see supported()).
  void build(const Geometry& geometry, std::span<const Aabb> boxes, std::span<const Vec3> centres);
  AccelStats stats() const { return stats_; }

  /// Closest hits of up to kMaxPacket rays walked through the tree together
  /// (coherent camera rays): the same answers as intersect() ray by ray.
  /// Bit i of the result: ray i hit.
  unsigned intersect_packet(std::span<const Ray> rays, std::span<Hit> hits) const {
    unsigned active = 0;
    for (size_t i = 0; i < rays.size() && i < size_t(kMaxPacket); ++i)
      if (is_traceable(rays[i])) active |= 1u << i;
    if (nodes_.empty() || active == 0) return 0;
    const WideView<N> view{nodes_.data(), nodes_.size(), blocks_.data(), geometry_, has_others_};
    if constexpr (N == 4)
      return traverse_bvh4_packet(view, rays.data(), hits.data(), active);
    else
      return traverse_bvh8_packet(view, rays.data(), hits.data(), active);
  }

 private:
  friend class TraversalVerbs<WideBvh<N>>;
  template <bool kAnyHit, bool kCount>
  bool traverse(const Ray& ray, Hit& hit, TraversalStats* stats) const {
    if (nodes_.empty()) return false;
    const WideView<N> view{nodes_.data(), nodes_.size(), blocks_.data(), geometry_, has_others_};
    if constexpr (N == 4)
      return traverse_bvh4<kAnyHit, kCount>(view, ray, hit, stats);
    else
      return traverse_bvh8<kAnyHit, kCount>(view, ray, hit, stats);
  }

  /// Fills the allocated wide node `self` from the binary subtree at `node`.
  void collapse(std::span<const BvhNode> binary, std::span<const BvhLeafPrim> prims, uint32_t node,
                uint32_t self);
  /// Packs a binary leaf's primitives into blocks, triangles first; returns the first.
  uint32_t pack_leaf(std::span<const BvhLeafPrim> prims, uint8_t& block_count);

  Config config_;
  const Geometry* geometry_ = nullptr;
  std::vector<WideNode<N>> nodes_;
  std::vector<Tri4Block> blocks_;
  bool has_others_ = false;
  AccelStats stats_;
};

using Bvh4 = WideBvh<4>;
using Bvh8 = WideBvh<8>;

}  // namespace whitted
