#include "accel/bvh4.h"

#include <xmmintrin.h>

#include <algorithm>
#include <chrono>

namespace whitted {

Bvh4::Config Bvh4::Config::from(const AccelOptions& o) {
  return {Bvh::Config::from(o, kName)};
}

void Bvh4::build(const Geometry& geometry, std::span<const Aabb> boxes,
                 std::span<const Vec3> centres) {
  const auto t0 = std::chrono::steady_clock::now();
  geometry_ = &geometry;
  nodes_.clear();
  Bvh binary(config_.binary);
  binary.build(geometry, boxes, centres);
  stats_ = binary.stats();
  stats_.name = kName;
  leaf_prims_.assign(binary.leaf_prims().begin(), binary.leaf_prims().end());
  if (!binary.nodes().empty()) {
    nodes_.reserve(binary.nodes().size() / 2 + 1);
    collapse(binary.nodes(), 0);
  }
  // Interior counts and bytes are the wide tree's; leaves, SAH cost and depth
  // are the binary tree's (the same leaves, so the same SAH quality).
  stats_.nodes = nodes_.size();
  stats_.bytes = nodes_.size() * sizeof(Bvh4Node) + leaf_prims_.size() * sizeof(BvhLeafPrim);
  stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

uint32_t Bvh4::collapse(std::span<const BvhNode> binary, uint32_t node) {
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
  const uint32_t self = static_cast<uint32_t>(nodes_.size());
  nodes_.emplace_back();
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
      child = k.index;
      count = static_cast<uint8_t>(k.count);
    } else {
      child = collapse(binary, kids[i]);  // may reallocate nodes_: index, never hold a reference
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
  return self;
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
  for (;;) {
    if (cur.count > 0) {
      for (uint32_t i = cur.child; i < cur.child + cur.count; ++i) {
        if (kCount) ++stats->tests;
        const BvhLeafPrim& lp = leaf_prims_[i];
        const bool hit_it = lp.prim < triangles ? geometry_->intersect_triangle_at(
                                                      lp.prim, lp.v0, lp.v1, lp.v2, rb, hit)
                                                : geometry_->intersect(lp.prim, rb, hit);
        if (hit_it) {
          found = true;
          if (kAnyHit) return true;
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
        for (int a = k - 1; a > 0; --a) stack[sp++] = hits[a];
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
