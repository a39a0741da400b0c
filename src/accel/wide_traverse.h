#pragma once
// The traversal loop of the wide BVHs, written once over `Lanes<N>`, the box
// test of one node's N children. Included only by the translation unit that
// instantiates it for its N (bvh4.cpp: SSE; bvh8.cpp: AVX2), each defining its
// Lanes<N>: the loop is compiled for that unit's instruction set. Everything
// here has internal linkage, so no function built for AVX2 can be picked by
// the linker for code that runs without it.

#include "accel/wide_bvh.h"

#include <cmath>
#include <utility>

namespace whitted {
namespace {

/// Per instruction set: `Ray` holds a ray's broadcast constants; `hits` returns
/// the mask of children whose box the ray enters before `limit` and stores
/// their entry distances in t[0..N).
template <int N>
struct Lanes;

template <int N, bool kAnyHit, bool kCount>
bool wide_traverse(const WideView<N>& v, const Ray& ray, Hit& hit, TraversalStats* stats) {
  using L = Lanes<N>;
  const PreparedRay rb(ray);
  const typename L::Ray lanes(ray, rb);
  struct Entry {
    uint32_t child;
    uint32_t count;
    float t;
  };
  // The wide tree is no deeper than the binary one (at most ~80 levels: 48 SAH
  // levels, then halving by index), and each level pushes at most N - 1.
  Entry stack[(N - 1) * 96];
  int sp = 0;
  Entry cur{0, 0, ray.tmin};
  bool found = false;
  const Geometry& g = *v.geometry;
  const uint32_t triangles = g.triangle_count();
  // The vector pass reproduces the robust test only; a textbook-numerics scene,
  // or a ray whose direction the triangle test refuses, goes lane by lane.
  const bool filter = g.numerics != Numerics::kTextbook && std::isfinite(rb.sz);
  for (;;) {
    if (cur.count > 0) {
      for (uint32_t bi = cur.child; bi < cur.child + cur.count; ++bi) {
        const Tri4Block& b = v.blocks[bi];
        // Triangles come first in a leaf: a block whose first lane is not one has none.
        const bool any_triangle = b.prim[0] < triangles;
        unsigned lanes_left = !any_triangle ? 0u
                              : filter      ? tri4_candidates<kAnyHit>(b, rb, hit.t)
                                            : 0xFu;
        if (kCount)
          for (int lane = 0; lane < 4; ++lane)
            stats->tests += b.prim[lane] != Tri4Block::kEmptyLane;
        for (; lanes_left; lanes_left &= lanes_left - 1) {
          const int lane = __builtin_ctz(lanes_left);
          const uint32_t prim = b.prim[lane];
          if (prim >= triangles) continue;
          const Vec3 v0(b.v[0][0][lane], b.v[0][1][lane], b.v[0][2][lane]);
          const Vec3 v1(b.v[1][0][lane], b.v[1][1][lane], b.v[1][2][lane]);
          const Vec3 v2(b.v[2][0][lane], b.v[2][1][lane], b.v[2][2][lane]);
          if (g.intersect_triangle_at(prim, v0, v1, v2, rb, hit)) {
            found = true;
            if (kAnyHit) return true;
          }
        }
        if (v.has_others && b.prim[3] >= triangles) {  // the last lane is not a triangle
          for (int lane = 0; lane < 4; ++lane) {
            const uint32_t prim = b.prim[lane];
            if (prim < triangles || prim == Tri4Block::kEmptyLane) continue;
            if (g.intersect(prim, rb, hit)) {
              found = true;
              if (kAnyHit) return true;
            }
          }
        }
      }
    } else {
      const WideNode<N>& n = v.nodes[cur.child];
      if (kCount) stats->nodes += static_cast<uint64_t>(__builtin_popcount(n.valid));
      alignas(32) float t[N];
      unsigned mask = L::hits(n, lanes, hit.t * kConservativeSlack, t) & n.valid;
      if (mask != 0) {
        Entry hits[N];
        int k = 0;
        for (; mask; mask &= mask - 1) {
          const int i = __builtin_ctz(mask);
          hits[k++] = {n.child[i], n.count[i], t[i]};
        }
        if (!kAnyHit) {
          // Nearest first: insertion sort of at most N.
          for (int a = 1; a < k; ++a)
            for (int b = a; b > 0 && hits[b].t < hits[b - 1].t; --b)
              std::swap(hits[b], hits[b - 1]);
        }
        // Shadow rays take the children in slot order: sorting them by distance,
        // or leaves first, measured slower (bench on bunny and dragon).
        for (int a = k - 1; a > 0; --a) {
          stack[sp++] = hits[a];
          // Its node (or first block) is needed soon after the nearest child's subtree.
          __builtin_prefetch(hits[a].count ? static_cast<const void*>(&v.blocks[hits[a].child])
                                           : static_cast<const void*>(&v.nodes[hits[a].child]));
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

}  // namespace
}  // namespace whitted
