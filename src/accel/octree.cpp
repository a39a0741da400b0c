#include "accel/octree.h"

#include "accel/clip.h"

#include "core/prepared_ray.h"

#include <algorithm>
#include <chrono>

#include <tbb/parallel_for.h>

namespace whitted {

Octree::Config Octree::Config::from(const AccelOptions& o) {
  Config c;
  c.max_leaf_size = o.get_int(kName, "max_leaf_size", c.max_leaf_size, 1, 1 << 20);
  c.max_depth = o.get_int(kName, "max_depth", c.max_depth, 0, 20);
  c.max_duplication = o.get_double(kName, "max_duplication", c.max_duplication, 1.0, 8.0);
  o.reject_unread(kName);
  return c;
}

/// Nodes and references of a subtree with subtree-local indices, so that the
/// top levels' subtrees can be built in parallel and spliced in octant order.
struct Octree::Part {
  std::vector<Node> nodes;
  std::vector<uint32_t> refs;
  size_t leaves = 0, empty = 0, max_depth = 0;

  /// Appends `o`, whose node 0 fills the reserved slot `slot` of this part.
  void splice(uint32_t slot, Part&& o) {
    const auto node_base = static_cast<uint32_t>(nodes.size() - 1);
    const auto ref_base = static_cast<uint32_t>(refs.size());
    auto moved = [&](Node n) {
      n.index += n.interior() ? node_base : ref_base;
      return n;
    };
    nodes[slot] = moved(o.nodes[0]);
    for (size_t i = 1; i < o.nodes.size(); ++i) nodes.push_back(moved(o.nodes[i]));
    refs.insert(refs.end(), o.refs.begin(), o.refs.end());
    leaves += o.leaves;
    empty += o.empty;
    max_depth = std::max(max_depth, o.max_depth);
  }
};

void Octree::split(Part& out, uint32_t node, const Vec3& lo, std::vector<uint32_t>& prims,
                   std::span<const Aabb> boxes, int depth) const {
  out.max_depth = std::max(out.max_depth, static_cast<size_t>(depth) + 1);
  auto make_leaf = [&] {
    out.nodes[node] = {static_cast<uint32_t>(out.refs.size()), static_cast<uint32_t>(prims.size())};
    out.refs.insert(out.refs.end(), prims.begin(), prims.end());  // ascending ids
    ++out.leaves;
  };
  if (prims.size() <= static_cast<size_t>(config_.max_leaf_size) || depth >= config_.max_depth) {
    make_leaf();
    return;
  }
  // Big cells near the root classify their octants and build their subtrees
  // in parallel; the tree is the same for any thread count.
  constexpr int kParallelDepth = 2;
  constexpr size_t kParallelPrims = 4096;
  const bool parallel = depth < kParallelDepth && prims.size() >= kParallelPrims;
  std::vector<uint32_t> child_prims[8];
  auto classify = [&](unsigned c) {
    const Aabb cell = octant(lo, depth, c);
    for (uint32_t p : prims)
      if (touches_cell(*geometry_, p, boxes[p], cell)) child_prims[c].push_back(p);
  };
  if (parallel)
    tbb::parallel_for(0u, 8u, classify);
  else
    for (unsigned c = 0; c < 8; ++c) classify(c);
  size_t all = 0, total = 0;
  for (unsigned c = 0; c < 8; ++c) {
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
  uint32_t mask = 0;
  for (unsigned c = 0; c < 8; ++c) mask |= uint32_t(!child_prims[c].empty()) << c;
  const auto first = static_cast<uint32_t>(out.nodes.size());
  out.nodes[node] = {first, kInterior | mask};
  const int kids = std::popcount(mask);
  // Empty octants get no node; they count as the empty cells of the statistics.
  out.leaves += 8u - static_cast<unsigned>(kids);
  out.empty += 8u - static_cast<unsigned>(kids);
  out.nodes.resize(out.nodes.size() + static_cast<size_t>(kids));
  if (parallel) {
    Part parts[8];
    tbb::parallel_for(0u, 8u, [&](unsigned c) {
      if (!(mask & (1u << c))) return;
      parts[c].nodes.resize(1);
      split(parts[c], 0, octant(lo, depth, c).lo, child_prims[c], boxes, depth + 1);
    });
    uint32_t k = first;
    for (unsigned c = 0; c < 8; ++c)
      if (mask & (1u << c)) out.splice(k++, std::move(parts[c]));
    return;
  }
  uint32_t k = first;
  for (unsigned c = 0; c < 8; ++c)
    if (mask & (1u << c))
      split(out, k++, octant(lo, depth, c).lo, child_prims[c], boxes, depth + 1);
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
  box_ = Aabb{};
  for (uint32_t i = 0; i < boxes.size(); ++i)
    if (boxes[i].finite() && !boxes[i].empty()) {
      prims.push_back(i);
      box_.extend(boxes[i]);
    }
  if (!prims.empty()) {
    level_size_.assign(static_cast<size_t>(config_.max_depth) + 2, box_.extent());
    for (size_t d = 1; d < level_size_.size(); ++d) level_size_[d] = level_size_[d - 1] * 0.5f;
    Part tree;
    tree.nodes.resize(1);
    split(tree, 0, box_.lo, prims, boxes, 0);
    nodes_ = std::move(tree.nodes);
    refs_ = std::move(tree.refs);
    stats_.leaves = tree.leaves;
    stats_.empty_share = double(tree.empty);
    stats_.max_depth = tree.max_depth;
  }
  stats_.nodes = nodes_.size();
  stats_.finish_leaves(refs_.size(), nodes_.size() * sizeof(Node));
  stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

template <bool kAnyHit, bool kCount>
bool Octree::traverse(const Ray& ray, Hit& hit, TraversalStats* stats) const {
  if (nodes_.empty() || !is_finite(ray.dir) || !is_finite(ray.org)) return false;
  if (ray.dir == Vec3(0.f)) return false;
  constexpr float kSlack = kConservativeSlack;
  const PreparedRay pr(ray);
  struct Entry {
    uint32_t node;
    int depth;
    float t0, t1;  ///< the ray's interval inside the cell
    Vec3 lo;       ///< the cell's low corner
  };
  // Depth <= 20 and at most 3 siblings wait per level.
  Entry stack[4 * 21 + 1];
  int sp = 0;
  if (kCount) ++stats->nodes;
  const Aabb& root = box_;
  const float t_root = intersect_box(root, pr, ray.tmin, hit.t * kSlack);
  if (t_root == kInfinity) return false;
  float t_root_exit = hit.t * kSlack;
  for (int a = 0; a < 3; ++a)
    if (ray.dir[a] != 0.f)
      t_root_exit = std::min(t_root_exit, ((pr.neg[a] ? root.lo[a] : root.hi[a]) - ray.org[a]) *
                                              pr.inv_dir[a] * kSlack);
  stack[sp++] = {0, 0, t_root, t_root_exit, root.lo};
  bool found = false;
  while (sp > 0) {
    const Entry e = stack[--sp];
    if (e.t0 > hit.t * kSlack) continue;  // starts beyond the current hit: nothing nearer inside
    const Node& n = nodes_[e.node];
    if (!n.interior()) {
      for (uint32_t i = n.index; i < n.index + n.info; ++i) {
        if (kCount) ++stats->tests;
        if (geometry_->intersect(refs_[i], pr, hit)) {
          found = true;
          if (kAnyHit) return true;
        }
      }
      continue;
    }
    // Parametric order (Revelles et al. 2000): the ray meets the children in
    // the order it crosses the three mid planes inside [t0, t1]. A crossing
    // within rounding of t0 counts as inside, so both cells around it are kept.
    const Vec3& half = level_size_[static_cast<size_t>(e.depth) + 1];
    const Vec3 mid = e.lo + half;
    float tm[3];
    unsigned child = 0;
    for (int a = 0; a < 3; ++a) {
      if (ray.dir[a] == 0.f) {
        tm[a] = kInfinity;
        child |= unsigned(ray.org[a] >= mid[a]) << a;
        continue;
      }
      tm[a] = (mid[a] - ray.org[a]) * pr.inv_dir[a];
      if (tm[a] != tm[a]) tm[a] = e.t0;  // origin on the plane, direction denormal
      const bool crossed_before = tm[a] < e.t0 / kSlack;
      // Positive direction: low half until the crossing; negative: high half.
      child |= unsigned(crossed_before != pr.neg[a]) << a;
    }
    int order[3] = {0, 1, 2};  // axes by crossing distance
    if (tm[order[1]] < tm[order[0]]) std::swap(order[0], order[1]);
    if (tm[order[2]] < tm[order[1]]) std::swap(order[1], order[2]);
    if (tm[order[1]] < tm[order[0]]) std::swap(order[0], order[1]);
    // Octants with no primitive have no node and are passed over.
    const uint32_t mask = n.child_mask();
    Entry kids[4];
    int k = 0;
    float t_start = e.t0;
    auto visit = [&](float t_end) {
      if (!(mask & (1u << child))) return;
      const Vec3 clo =
          e.lo + Vec3(float(child & 1u), float((child >> 1) & 1u), float((child >> 2) & 1u)) * half;
      kids[k++] = {n.child(child), e.depth + 1, t_start, t_end, clo};
    };
    for (int a : order) {
      const float t = tm[a];
      if (!(t >= e.t0 / kSlack) || !(t <= e.t1 * kSlack)) continue;
      visit(t);
      t_start = std::max(t_start, t / kSlack);
      child ^= 1u << a;
    }
    visit(e.t1);
    if (kCount) stats->nodes += static_cast<uint64_t>(k);
    for (int j = k - 1; j >= 0; --j) stack[sp++] = kids[j];
  }
  return found;
}

template bool Octree::traverse<false, false>(const Ray&, Hit&, TraversalStats*) const;
template bool Octree::traverse<true, false>(const Ray&, Hit&, TraversalStats*) const;
template bool Octree::traverse<false, true>(const Ray&, Hit&, TraversalStats*) const;
template bool Octree::traverse<true, true>(const Ray&, Hit&, TraversalStats*) const;

}  // namespace whitted
