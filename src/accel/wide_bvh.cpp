#include "accel/wide_bvh.h"

#include "core/error.h"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <stdexcept>
#include <string>

namespace whitted {

template <int N>
typename WideBvh<N>::Config WideBvh<N>::Config::from(const AccelOptions& o) {
  Bvh::Config defaults;
  defaults.leaf_block = 4;  // one Tri4Block
  return {Bvh::Config::from(o, kName, defaults)};
}

template <int N>
bool WideBvh<N>::supported() {
  if constexpr (N == 8)
    return __builtin_cpu_supports("avx2");
  else
    return true;
}

template <int N>
void WideBvh<N>::build(const Geometry& geometry, std::span<const Aabb> boxes,
                       std::span<const Vec3> centres) {
  if (!supported())
    throw InputError(std::string("--accel ") + kName +
                     ": this CPU has no AVX2 (use bvh4, which needs only SSE)");
  const auto t0 = std::chrono::steady_clock::now();
  geometry_ = &geometry;
  nodes_.clear();
  blocks_.clear();
  has_others_ = false;
  Bvh binary(config_.binary);
  binary.build(geometry, boxes, centres);
  stats_ = binary.stats();
  stats_.name = kName;
  if (!binary.nodes().empty()) {
    nodes_.reserve(binary.nodes().size() / 2 + 1);
    size_t blocks = 0;
    for (const BvhNode& n : binary.nodes()) blocks += (n.count + 3u) / 4u;
    blocks_.reserve(blocks);
    nodes_.emplace_back();
    collapse(binary.nodes(), binary.leaf_prims(), 0, 0);
  }
  // Interior counts and bytes are the wide tree's; leaves, SAH cost and depth
  // are the binary tree's (the same leaves, so the same SAH quality).
  stats_.nodes = nodes_.size();
  stats_.bytes = nodes_.size() * sizeof(WideNode<N>) + blocks_.size() * sizeof(Tri4Block);
  stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

template <int N>
uint32_t WideBvh<N>::pack_leaf(std::span<const BvhLeafPrim> prims, uint8_t& block_count) {
  const uint32_t first = static_cast<uint32_t>(blocks_.size());
  const uint32_t triangles = geometry_->triangle_count();
  // Triangles first, so the blocks the vector pass sees are full.
  BvhLeafPrim sorted[256];
  // Builds make leaves of at most max_leaf_size (<= 255) primitives; a bigger
  // one would be a builder bug, never an overrun here.
  if (prims.size() > std::size(sorted))
    throw std::logic_error("WideBvh: leaf of " + std::to_string(prims.size()) + " primitives");
  size_t n = 0;
  for (const BvhLeafPrim& p : prims)
    if (p.prim < triangles) sorted[n++] = p;
  for (const BvhLeafPrim& p : prims)
    if (p.prim >= triangles) sorted[n++] = p;
  for (size_t i = 0; i < n; i += 4) {
    Tri4Block& b = blocks_.emplace_back();
    for (int lane = 0; lane < 4; ++lane) {
      const bool used = i + lane < n;
      const BvhLeafPrim* p = used ? &sorted[i + lane] : nullptr;
      const bool triangle = used && p->prim < triangles;
      const Vec3 v[3] = {triangle ? p->v0 : Vec3(0.f), triangle ? p->v1 : Vec3(0.f),
                         triangle ? p->v2 : Vec3(0.f)};
      for (int k = 0; k < 3; ++k)
        for (int axis = 0; axis < 3; ++axis) b.v[k][axis][lane] = v[k][axis];
      b.prim[lane] = used ? p->prim : Tri4Block::kEmptyLane;
      if (used && !triangle) has_others_ = true;
    }
  }
  block_count = static_cast<uint8_t>(blocks_.size() - first);
  return first;
}

template <int N>
void WideBvh<N>::collapse(std::span<const BvhNode> binary, std::span<const BvhLeafPrim> prims,
                          uint32_t node, uint32_t self) {
  // Gather up to N children by opening, each time, the interior child with
  // the largest surface area (the one most likely to be visited).
  uint32_t kids[N];
  int n = 0;
  if (binary[node].is_leaf()) {
    kids[n++] = node;  // a one-leaf tree: the root node holds that leaf
  } else {
    kids[n++] = node + 1;
    kids[n++] = binary[node].index;
    while (n < N) {
      int best = -1;
      float best_area = -1.f;
      for (int i = 0; i < n; ++i) {
        const BvhNode& k = binary[kids[i]];
        if (!k.is_leaf() && k.box().half_area() > best_area) {
          best = i;
          best_area = k.box().half_area();
        }
      }
      if (best < 0) break;
      const uint32_t open = kids[best];
      kids[best] = open + 1;
      kids[n++] = binary[open].index;
    }
  }
  // The node is already allocated; its interior children are allocated side by
  // side before any of them is filled, so one node's children share cache lines
  // and pages (a depth-first order would scatter them across the subtrees).
  {
    WideNode<N>& w = nodes_[self];
    for (int i = 0; i < N; ++i) {
      w.lo_x[i] = w.lo_y[i] = w.lo_z[i] = kInfinity;
      w.hi_x[i] = w.hi_y[i] = w.hi_z[i] = -kInfinity;
      w.child[i] = 0;
      w.count[i] = 0;
    }
    w.valid = 0;
  }
  for (int i = 0; i < n; ++i) {
    const BvhNode& k = binary[kids[i]];
    uint32_t child;
    uint8_t count = 0;
    if (k.is_leaf()) {
      child = pack_leaf(prims.subspan(k.index, k.count), count);
    } else {
      child = static_cast<uint32_t>(nodes_.size());
      nodes_.emplace_back();  // may reallocate nodes_: index, never hold a reference
    }
    WideNode<N>& w = nodes_[self];
    w.lo_x[i] = k.lo.x;
    w.lo_y[i] = k.lo.y;
    w.lo_z[i] = k.lo.z;
    w.hi_x[i] = k.hi.x;
    w.hi_y[i] = k.hi.y;
    w.hi_z[i] = k.hi.z;
    w.child[i] = child;
    w.count[i] = count;
    w.valid |= 1u << i;
  }
  for (int i = 0; i < n; ++i)
    if (nodes_[self].count[i] == 0) collapse(binary, prims, kids[i], nodes_[self].child[i]);
}

template class WideBvh<4>;
template class WideBvh<8>;

}  // namespace whitted
