#pragma once
// The traversal loop of the wide BVHs, written once over `Lanes<N>`, the box
// test of one node's N children. Included only by the translation unit that
// instantiates it for its N (bvh4.cpp: SSE; bvh8.cpp: AVX2), each defining its
// Lanes<N>: the loop is compiled for that unit's instruction set. Everything
// here has internal linkage, so no function built for AVX2 can be picked by
// the linker for code that runs without it.

#include "accel/wide_bvh.h"

#include <algorithm>
#include <cmath>
#include <new>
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

/// Closest hits of up to kMaxPacket rays traced together through one walk of
/// the tree (a packet, for coherent camera rays): each node's boxes are tested
/// for every ray of the packet still there, each leaf for every ray that
/// entered it. The per-ray box tests, culling and primitive tests are those
/// of wide_traverse, so each ray gets its own answer; the packet shares the
/// node loads and the walk. Bit i of the result: ray i hit.
template <int N>
unsigned wide_traverse_packet(const WideView<N>& v, const Ray* rays, Hit* hit, unsigned active) {
  using L = Lanes<N>;
  // Constructed only for the active rays (no default constructors).
  alignas(64) unsigned char prepared_storage[kMaxPacket][sizeof(PreparedRay)];
  alignas(64) unsigned char lanes_storage[kMaxPacket][sizeof(typename L::Ray)];
  const PreparedRay* rb[kMaxPacket] = {};
  const typename L::Ray* lanes[kMaxPacket] = {};
  const Geometry& g = *v.geometry;
  const uint32_t triangles = g.triangle_count();
  unsigned filtered = 0;  ///< rays whose leaves take the vector pass (as wide_traverse)
  for (unsigned m = active; m; m &= m - 1) {
    const int r = __builtin_ctz(m);
    rb[r] = new (prepared_storage[r]) PreparedRay(rays[r]);
    lanes[r] = new (lanes_storage[r]) typename L::Ray(rays[r], *rb[r]);
    if (g.numerics != Numerics::kTextbook && std::isfinite(rb[r]->sz)) filtered |= 1u << r;
  }
  struct Entry {
    uint32_t child;
    uint32_t count;
    unsigned rays;  ///< the packet's rays that entered it
    float t;        ///< the nearest of their entry distances
  };
  Entry stack[(N - 1) * 96];
  int sp = 0;
  Entry cur{0, 0, active, -kInfinity};
  unsigned found = 0;
  for (;;) {
    if (cur.count > 0) {
      for (unsigned m = cur.rays; m; m &= m - 1) {
        const int r = __builtin_ctz(m);
        for (uint32_t bi = cur.child; bi < cur.child + cur.count; ++bi) {
          const Tri4Block& b = v.blocks[bi];
          const bool any_triangle = b.prim[0] < triangles;
          unsigned lanes_left = !any_triangle          ? 0u
                                : (filtered >> r & 1u) ? tri4_candidates<false>(b, *rb[r], hit[r].t)
                                                       : 0xFu;
          for (; lanes_left; lanes_left &= lanes_left - 1) {
            const int lane = __builtin_ctz(lanes_left);
            const uint32_t prim = b.prim[lane];
            if (prim >= triangles) continue;
            const Vec3 v0(b.v[0][0][lane], b.v[0][1][lane], b.v[0][2][lane]);
            const Vec3 v1(b.v[1][0][lane], b.v[1][1][lane], b.v[1][2][lane]);
            const Vec3 v2(b.v[2][0][lane], b.v[2][1][lane], b.v[2][2][lane]);
            if (g.intersect_triangle_at(prim, v0, v1, v2, *rb[r], hit[r])) found |= 1u << r;
          }
          if (v.has_others && b.prim[3] >= triangles)
            for (int lane = 0; lane < 4; ++lane) {
              const uint32_t prim = b.prim[lane];
              if (prim < triangles || prim == Tri4Block::kEmptyLane) continue;
              if (g.intersect(prim, *rb[r], hit[r])) found |= 1u << r;
            }
        }
      }
    } else {
      const WideNode<N>& n = v.nodes[cur.child];
      unsigned child_rays[N] = {};
      float nearest[N];  // over the packet's rays: children are visited nearest first
      for (float& x : nearest) x = kInfinity;
      alignas(32) float t[N];
      unsigned entered = 0;
      for (unsigned m = cur.rays; m; m &= m - 1) {
        const int r = __builtin_ctz(m);
        unsigned hm = L::hits(n, *lanes[r], hit[r].t * kConservativeSlack, t) & n.valid;
        entered |= hm;
        for (; hm; hm &= hm - 1) {
          const int i = __builtin_ctz(hm);
          child_rays[i] |= 1u << r;
          nearest[i] = std::min(nearest[i], t[i]);
        }
      }
      if (entered != 0) {
        Entry hits[N];
        int k = 0;
        for (; entered; entered &= entered - 1) {
          const int i = __builtin_ctz(entered);
          hits[k++] = {n.child[i], n.count[i], child_rays[i], nearest[i]};
        }
        for (int a = 1; a < k; ++a)
          for (int b = a; b > 0 && hits[b].t < hits[b - 1].t; --b) std::swap(hits[b], hits[b - 1]);
        for (int a = k - 1; a > 0; --a) stack[sp++] = hits[a];
        cur = hits[0];
        continue;
      }
    }
    for (;;) {
      if (sp == 0) return found;
      cur = stack[--sp];
      // A ray whose hit is nearer than every ray's entry here is done with it.
      for (unsigned m = cur.rays; m; m &= m - 1) {
        const int r = __builtin_ctz(m);
        if (!(cur.t <= hit[r].t * kConservativeSlack)) cur.rays &= ~(1u << r);
      }
      if (cur.rays != 0) break;
    }
  }
}

}  // namespace
}  // namespace whitted
