#include "accel/bvh4.h"

#include <xmmintrin.h>

#include <cmath>

#include <algorithm>
#include <chrono>

namespace whitted {

Bvh4::Config Bvh4::Config::from(const AccelOptions& o) {
  Bvh::Config defaults;
  defaults.leaf_block = 4;  // one Tri4Block
  return {Bvh::Config::from(o, kName, defaults)};
}

void Bvh4::build(const Geometry& geometry, std::span<const Aabb> boxes,
                 std::span<const Vec3> centres) {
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
    blocks_.reserve(binary.leaf_prims().size() / 2 + 1);
    nodes_.emplace_back();
    collapse(binary.nodes(), binary.leaf_prims(), 0, 0);
  }
  // Interior counts and bytes are the wide tree's; leaves, SAH cost and depth
  // are the binary tree's (the same leaves, so the same SAH quality).
  stats_.nodes = nodes_.size();
  stats_.bytes = nodes_.size() * sizeof(Bvh4Node) + blocks_.size() * sizeof(Tri4Block);
  stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

uint32_t Bvh4::pack_leaf(std::span<const BvhLeafPrim> prims, uint8_t& block_count) {
  const uint32_t first = static_cast<uint32_t>(blocks_.size());
  const uint32_t triangles = geometry_->triangle_count();
  // Triangles first, so the blocks the vector pass sees are full.
  BvhLeafPrim sorted[256];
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

void Bvh4::collapse(std::span<const BvhNode> binary, std::span<const BvhLeafPrim> prims,
                    uint32_t node, uint32_t self) {
  // Gather up to four children by opening, each time, the interior child with
  // the largest surface area (the one most likely to be visited).
  uint32_t kids[4];
  int n = 0;
  if (binary[node].is_leaf()) {
    kids[n++] = node;  // a one-leaf tree: the root node holds that leaf
  } else {
    kids[n++] = node + 1;
    kids[n++] = binary[node].index;
    while (n < 4) {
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
    Bvh4Node& w = nodes_[self];
    for (int i = 0; i < 4; ++i) {
      w.lo_x[i] = w.lo_y[i] = w.lo_z[i] = kInfinity;
      w.hi_x[i] = w.hi_y[i] = w.hi_z[i] = -kInfinity;
      w.child[i] = 0;
      w.count[i] = 0;
    }
    w.valid = 0;
    w.pad[0] = w.pad[1] = 0;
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
    Bvh4Node& w = nodes_[self];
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

template <bool kAnyHit, bool kCount>
bool Bvh4::traverse(const Ray& ray, Hit& hit, TraversalStats* stats) const {
  if (nodes_.empty()) return false;
  const PreparedRay rb(ray);
  const __m128 ox = _mm_set1_ps(ray.org.x), oy = _mm_set1_ps(ray.org.y),
               oz = _mm_set1_ps(ray.org.z);
  const __m128 ix = _mm_set1_ps(rb.inv_dir.x), iy = _mm_set1_ps(rb.inv_dir.y),
               iz = _mm_set1_ps(rb.inv_dir.z);
  const __m128 t_min = _mm_set1_ps(ray.tmin);
  const __m128 slack = _mm_set1_ps(kConservativeSlack);
  const int near_x = rb.neg[0] ? 4 : 0, near_y = rb.neg[1] ? 4 : 0, near_z = rb.neg[2] ? 4 : 0;
  struct Entry {
    uint32_t child;
    uint32_t count;
    float t;
  };
  Entry stack[256];
  int sp = 0;
  Entry cur{0, 0, ray.tmin};
  bool found = false;
  const uint32_t triangles = geometry_->triangle_count();
  // The vector pass reproduces the robust test only; a textbook-numerics scene,
  // or a ray whose direction the triangle test refuses, goes lane by lane.
  const bool filter = geometry_->numerics != Numerics::kTextbook && std::isfinite(rb.sz);
  for (;;) {
    if (cur.count > 0) {
      for (uint32_t bi = cur.child; bi < cur.child + cur.count; ++bi) {
        const Tri4Block& b = blocks_[bi];
        // Triangles come first in a leaf: a block whose first lane is not one has none.
        const bool any_triangle = b.prim[0] < triangles;
        unsigned lanes = !any_triangle ? 0u : filter ? tri4_candidates(b, rb) : 0xFu;
        if (kCount)
          for (int lane = 0; lane < 4; ++lane)
            stats->tests += b.prim[lane] != Tri4Block::kEmptyLane;
        for (; lanes; lanes &= lanes - 1) {
          const int lane = __builtin_ctz(lanes);
          const uint32_t prim = b.prim[lane];
          if (prim >= triangles) continue;
          const Vec3 v0(b.v[0][0][lane], b.v[0][1][lane], b.v[0][2][lane]);
          const Vec3 v1(b.v[1][0][lane], b.v[1][1][lane], b.v[1][2][lane]);
          const Vec3 v2(b.v[2][0][lane], b.v[2][1][lane], b.v[2][2][lane]);
          if (geometry_->intersect_triangle_at(prim, v0, v1, v2, rb, hit)) {
            found = true;
            if (kAnyHit) return true;
          }
        }
        if (has_others_ && b.prim[3] >= triangles) {  // the last lane is not a triangle
          for (int lane = 0; lane < 4; ++lane) {
            const uint32_t prim = b.prim[lane];
            if (prim < triangles || prim == Tri4Block::kEmptyLane) continue;
            if (geometry_->intersect(prim, rb, hit)) {
              found = true;
              if (kAnyHit) return true;
            }
          }
        }
      }
    } else {
      const Bvh4Node& n = nodes_[cur.child];
      if (kCount) stats->nodes += static_cast<uint64_t>(__builtin_popcount(n.valid));
      // lo_x, hi_x are adjacent: the near plane is lo unless the direction is negative.
      const float* bx = n.lo_x;
      const float* by = n.lo_y;
      const float* bz = n.lo_z;
      const __m128 nx = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(bx + near_x), ox), ix);
      const __m128 fx = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(bx + (4 - near_x)), ox), ix);
      const __m128 ny = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(by + near_y), oy), iy);
      const __m128 fy = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(by + (4 - near_y)), oy), iy);
      const __m128 nz = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(bz + near_z), oz), iz);
      const __m128 fz = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(bz + (4 - near_z)), oz), iz);
      // _mm_max_ps(a, b) is a > b ? a : b and returns b for a NaN: exactly the
      // scalar "nx > tmin ? nx : tmin", so a NaN slab leaves the interval alone.
      __m128 enter = _mm_max_ps(nx, t_min);
      enter = _mm_max_ps(ny, enter);
      enter = _mm_max_ps(nz, enter);
      const __m128 limit = _mm_set1_ps(hit.t * kConservativeSlack);
      __m128 exit = _mm_min_ps(fx, limit);
      exit = _mm_min_ps(fy, exit);
      exit = _mm_min_ps(fz, exit);
      // Stretch only the slabs' own far bounds, as intersect_box does.
      const __m128 stretched = _mm_cmpneq_ps(exit, limit);
      exit =
          _mm_or_ps(_mm_and_ps(stretched, _mm_mul_ps(exit, slack)), _mm_andnot_ps(stretched, exit));
      unsigned mask = static_cast<unsigned>(_mm_movemask_ps(_mm_cmple_ps(enter, exit))) & n.valid;
      if (mask != 0) {
        alignas(16) float t[4];
        _mm_store_ps(t, enter);
        Entry hits[4];
        int k = 0;
        for (; mask; mask &= mask - 1) {
          const int i = __builtin_ctz(mask);
          hits[k++] = {n.child[i], n.count[i], t[i]};
        }
        if (!kAnyHit) {
          // Nearest first: insertion sort of at most four.
          for (int a = 1; a < k; ++a)
            for (int b = a; b > 0 && hits[b].t < hits[b - 1].t; --b)
              std::swap(hits[b], hits[b - 1]);
        }
        // Shadow rays take the children in slot order: sorting them by distance,
        // or leaves first, measured slower (bench on bunny and dragon).
        for (int a = k - 1; a > 0; --a) {
          stack[sp++] = hits[a];
          // Its node (or first block) is needed soon after the nearest child's subtree.
          _mm_prefetch(hits[a].count ? reinterpret_cast<const char*>(&blocks_[hits[a].child])
                                     : reinterpret_cast<const char*>(&nodes_[hits[a].child]),
                       _MM_HINT_T0);
        }
        cur = hits[0];
        continue;
      }
    }
    for (;;) {
      if (sp == 0) return found;
      cur = stack[--sp];
      if (cur.t <= hit.t * kConservativeSlack) break;
    }
  }
}

template bool Bvh4::traverse<false, false>(const Ray&, Hit&, TraversalStats*) const;
template bool Bvh4::traverse<true, false>(const Ray&, Hit&, TraversalStats*) const;
template bool Bvh4::traverse<false, true>(const Ray&, Hit&, TraversalStats*) const;
template bool Bvh4::traverse<true, true>(const Ray&, Hit&, TraversalStats*) const;

}  // namespace whitted
