#include "accel/octree.h"

#include "core/prepared_ray.h"

#include <algorithm>
#include <chrono>

namespace whitted {

Octree::Config Octree::Config::from(const AccelOptions& o) {
  Config c;
  c.max_leaf_size = o.get_int(kName, "max_leaf_size", c.max_leaf_size, 1, 1 << 20);
  c.max_depth = o.get_int(kName, "max_depth", c.max_depth, 0, 20);
  c.max_duplication = o.get_double(kName, "max_duplication", c.max_duplication, 1.0, 8.0);
  o.reject_unread(kName);
  return c;
}

namespace {

Aabb octant(const Aabb& b, int c) {
  const Vec3 mid = b.centre();
  Aabb o;
  for (int a = 0; a < 3; ++a) {
    const bool high = c & (1 << a);
    o.lo[a] = high ? mid[a] : b.lo[a];
    o.hi[a] = high ? b.hi[a] : mid[a];
  }
  return o;
}

/// Inclusive overlap, widened by a hair so rounding never drops a primitive
/// from a cell it touches (it may add one to a neighbour: harmless).
bool overlaps(const Aabb& cell, const Aabb& b) {
  const Vec3 eps = 1e-6f * (cell.extent() + abs(cell.lo) + abs(cell.hi));
  for (int a = 0; a < 3; ++a)
    if (b.lo[a] > cell.hi[a] + eps[a] || b.hi[a] < cell.lo[a] - eps[a]) return false;
  return true;
}

}  // namespace

void Octree::split(uint32_t node, std::vector<uint32_t>& prims, std::span<const Aabb> boxes,
                   int depth) {
  stats_.max_depth = std::max(stats_.max_depth, static_cast<size_t>(depth) + 1);
  const Aabb box = nodes_[node].box;
  auto make_leaf = [&] {
    nodes_[node].first = static_cast<uint32_t>(refs_.size());
    nodes_[node].count = static_cast<uint32_t>(prims.size());
    refs_.insert(refs_.end(), prims.begin(), prims.end());  // ascending ids
    ++stats_.leaves;
    stats_.empty_share += prims.empty();
  };
  if (prims.size() <= static_cast<size_t>(config_.max_leaf_size) || depth >= config_.max_depth) {
    make_leaf();
    return;
  }
  std::vector<uint32_t> child_prims[8];
  size_t all = 0, total = 0;
  for (int c = 0; c < 8; ++c) {
    const Aabb cell = octant(box, c);
    for (uint32_t p : prims)
      if (overlaps(cell, boxes[p])) child_prims[c].push_back(p);
    all += child_prims[c].size() == prims.size();
    total += child_prims[c].size();
  }
  // Splitting separates nothing (all primitives span the cell) or only duplicates them.
  if (all == 8 || double(total) > config_.max_duplication * double(prims.size())) {
    make_leaf();
    return;
  }
  prims.clear();
  prims.shrink_to_fit();
  const uint32_t first = static_cast<uint32_t>(nodes_.size());
  nodes_[node].first = first;
  nodes_[node].count = kInterior;
  for (int c = 0; c < 8; ++c) nodes_.push_back({octant(box, c), 0, 0});
  for (int c = 0; c < 8; ++c) split(first + c, child_prims[c], boxes, depth + 1);
}

void Octree::build(const Geometry& geometry, std::span<const Aabb> boxes,
                   std::span<const Vec3> centres) {
  (void)centres;
  const auto t0 = std::chrono::steady_clock::now();
  geometry_ = &geometry;
  nodes_.clear();
  refs_.clear();
  stats_ = {};
  stats_.name = kName;
  stats_.primitives = boxes.size();
  std::vector<uint32_t> prims;
  Aabb root;
  for (uint32_t i = 0; i < boxes.size(); ++i)
    if (boxes[i].finite() && !boxes[i].empty()) {
      prims.push_back(i);
      root.extend(boxes[i]);
    }
  if (!prims.empty()) {
    nodes_.push_back({root, 0, 0});
    split(0, prims, boxes, 0);
  }
  stats_.nodes = nodes_.size();
  stats_.finish_leaves(refs_.size(), nodes_.size() * sizeof(Node));
  stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

template <bool kAnyHit, bool kCount>
bool Octree::traverse(const Ray& ray, Hit& hit, TraversalStats* stats) const {
  if (nodes_.empty()) return false;
  constexpr float kSlack = kConservativeSlack;
  const PreparedRay pr(ray);
  struct Entry {
    uint32_t node;
    float t;
  };
  // Depth <= 20 and at most 7 siblings wait per level.
  Entry stack[8 * 21 + 1];
  int sp = 0;
  if (kCount) ++stats->nodes;
  const float t_root = intersect_box(nodes_[0].box, pr, ray.tmin, hit.t * kSlack);
  if (t_root == kInfinity) return false;
  stack[sp++] = {0, t_root};
  bool found = false;
  while (sp > 0) {
    const Entry e = stack[--sp];
    if (e.t > hit.t * kSlack) continue;  // starts beyond the current hit: nothing nearer inside
    const Node& n = nodes_[e.node];
    if (n.count != kInterior) {
      for (uint32_t i = n.first; i < n.first + n.count; ++i) {
        if (kCount) ++stats->tests;
        if (geometry_->intersect(refs_[i], pr, hit)) {
          found = true;
          if (kAnyHit) return true;
        }
      }
      continue;
    }
    // Children in ray order: sort the hit ones by entry, push the farthest first.
    Entry kids[8];
    int k = 0;
    for (int c = 0; c < 8; ++c) {
      const float t = intersect_box(nodes_[n.first + c].box, pr, ray.tmin, hit.t * kSlack);
      if (t == kInfinity) continue;
      int j = k++;
      while (j > 0 && kids[j - 1].t > t) {
        kids[j] = kids[j - 1];
        --j;
      }
      kids[j] = {n.first + static_cast<uint32_t>(c), t};
    }
    if (kCount) stats->nodes += 8;
    for (int j = k - 1; j >= 0; --j) stack[sp++] = kids[j];
  }
  return found;
}

template bool Octree::traverse<false, false>(const Ray&, Hit&, TraversalStats*) const;
template bool Octree::traverse<true, false>(const Ray&, Hit&, TraversalStats*) const;
template bool Octree::traverse<false, true>(const Ray&, Hit&, TraversalStats*) const;
template bool Octree::traverse<true, true>(const Ray&, Hit&, TraversalStats*) const;

}  // namespace whitted
