#include "accel/bvh.h"

namespace whitted {

Bvh::Config Bvh::Config::from(const AccelOptions& o, const char* name, Config c) {
  c.bins = o.get_int(name, "bins", c.bins, 2, 32);
  c.max_leaf_size = o.get_int(name, "max_leaf_size", c.max_leaf_size, 1, 255);
  c.traversal_cost =
      static_cast<float>(o.get_double(name, "traversal_cost", c.traversal_cost, 0.0, 1e6));
  c.intersection_cost =
      static_cast<float>(o.get_double(name, "intersection_cost", c.intersection_cost, 1e-6, 1e6));
  c.leaf_block = o.get_int(name, "leaf_block", c.leaf_block, 1, 16);
  c.spatial_splits = o.get_bool(name, "spatial_splits", c.spatial_splits);
  c.split_budget = static_cast<float>(o.get_double(name, "split_budget", c.split_budget, 0.0, 4.0));
  c.split_alpha = static_cast<float>(o.get_double(name, "split_alpha", c.split_alpha, 0.0, 1.0));
  o.reject_unread(name);
  return c;
}

template <bool kAnyHit, bool kCount>
bool Bvh::traverse(const Ray& ray, Hit& hit, TraversalStats* stats) const {
  if (nodes_.empty()) return false;
  // Boxes whose entry lies within rounding of the current hit are kept, so a
  // tie at equal t (resolved by primitive id) is never culled: the same answer as list.
  constexpr float kSlack = kConservativeSlack;
  const PreparedRay rb(ray);
  struct Entry {
    uint32_t node;
    float t;
  };
  Entry stack[128];
  int sp = 0;
  if (kCount) ++stats->nodes;
  if (intersect_box(nodes_[0].box(), rb, ray.tmin, hit.t * kSlack) == kInfinity) return false;
  uint32_t node = 0;
  bool found = false;
  for (;;) {
    const BvhNode& n = nodes_[node];
    if (n.is_leaf()) {
      const uint32_t triangles = geometry_->triangle_count();
      for (uint32_t i = n.index; i < n.index + n.count; ++i) {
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
      const uint32_t left = node + 1, right = n.index;
      const float limit = hit.t * kSlack;
      float tl = intersect_box(nodes_[left].box(), rb, ray.tmin, limit);
      float tr = intersect_box(nodes_[right].box(), rb, ray.tmin, limit);
      if (kCount) stats->nodes += 2;
      if (tl != kInfinity && tr != kInfinity) {
        // Nearer child first; the other waits on the stack with its entry distance.
        if (tr < tl) {
          stack[sp++] = {left, tl};
          node = right;
        } else {
          stack[sp++] = {right, tr};
          node = left;
        }
        continue;
      }
      if (tl != kInfinity) {
        node = left;
        continue;
      }
      if (tr != kInfinity) {
        node = right;
        continue;
      }
    }
    for (;;) {
      if (sp == 0) return found;
      const Entry e = stack[--sp];
      if (e.t <= hit.t * kSlack) {
        node = e.node;
        break;
      }
    }
  }
}

template bool Bvh::traverse<false, false>(const Ray&, Hit&, TraversalStats*) const;
template bool Bvh::traverse<true, false>(const Ray&, Hit&, TraversalStats*) const;
template bool Bvh::traverse<false, true>(const Ray&, Hit&, TraversalStats*) const;
template bool Bvh::traverse<true, true>(const Ray&, Hit&, TraversalStats*) const;

}  // namespace whitted
