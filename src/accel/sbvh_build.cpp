// Spatial-split BVH build (Stich, Friedrich and Dietrich 2009). Each node
// bins its references twice: by centroid (the object split of bvh_build.cpp)
// and, when the two object-split children overlap by more than `split_alpha`
// of the root's area, by position along each axis, clipping every triangle
// that crosses a bin plane to each bin it enters (clip.h). The cheaper split
// by the SAH wins; a spatial split lists a straddling triangle on both sides,
// each copy with the box of its clipped part. Duplicates are limited by a
// budget that each split hands to its children in proportion to their size,
// so the tree depends only on the input, never on the thread count.
//
// Each reference's box holds the part of its primitive in its node (clipped
// in double and widened by a hair, clip.h), so a ray that hits a primitive
// enters some leaf that lists it: answers are those of every other structure.

#include "accel/build_node.h"
#include "accel/clip.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <array>

namespace whitted {

namespace {

constexpr int kMaxBins = 32;
constexpr uint32_t kParallelTaskSize = 4096;  ///< subtrees at least this big become tasks
constexpr int kMedianSplitDepth = 48;         ///< as bvh_build.cpp: depth stays bounded

struct Ref {
  Aabb box;  ///< of the part of the primitive inside the node
  uint32_t prim;
};

/// Per bin: the boxes of what lies in it, and how many references start
/// (enter) and end (exit) in it. An object split's reference starts and ends
/// in its centroid's bin.
struct SplitBins {
  Aabb box[kMaxBins];
  uint32_t enter[kMaxBins] = {}, exit[kMaxBins] = {};
  uint32_t enter_triangles[kMaxBins] = {}, exit_triangles[kMaxBins] = {};
};

struct Split {
  float cost = kInfinity;  ///< sum over both sides of half area x tests
  int axis = -1;
  int bin = 0;  ///< the first bin on the right
  int bins = 0;
  float origin = 0.f, scale = 0.f;  ///< bin of x: (x - origin) * scale
  Aabb left, right;
  uint32_t left_count = 0, right_count = 0;
};

struct SplitNode {
  Aabb box;
  int axis = 0;
  std::unique_ptr<SplitNode> left, right;
  std::vector<uint32_t> prims;  ///< a leaf's
};

class SpatialSplitBuilder {
 public:
  SpatialSplitBuilder(const Bvh::Config& c, const Geometry& g, float root_area)
      : cfg_(c),
        geometry_(g),
        bins_(std::min(c.bins, kMaxBins)),
        triangle_count_(g.triangle_count()),
        min_overlap_(c.split_alpha * root_area) {}

  std::unique_ptr<SplitNode> build(std::vector<Ref> refs, int depth, uint64_t budget) const {
    auto node = std::make_unique<SplitNode>();
    Aabb centres;
    uint32_t triangles = 0;
    for (const Ref& r : refs) {
      node->box.extend(r.box);
      centres.extend(r.box.centre());
      triangles += r.prim < triangle_count_;
    }
    const uint32_t n = static_cast<uint32_t>(refs.size());
    auto leaf = [&] {
      node->prims.reserve(n);
      for (const Ref& r : refs) node->prims.push_back(r.prim);
      return std::move(node);
    };
    if (n <= 1) return leaf();

    std::vector<Ref> left, right;
    const Vec3 extent = centres.extent();
    const bool all_at_one_point = !(max_component(extent) > 0.f);
    if (all_at_one_point || depth >= kMedianSplitDepth) {
      if (n <= static_cast<uint32_t>(cfg_.max_leaf_size)) return leaf();
      const int axis = all_at_one_point ? 0 : max_dimension(extent);
      const auto mid = refs.begin() + n / 2;
      if (!all_at_one_point)
        std::nth_element(refs.begin(), mid, refs.end(), [axis](const Ref& a, const Ref& b) {
          return a.box.centre()[axis] < b.box.centre()[axis];
        });
      node->axis = axis;
      left.assign(refs.begin(), mid);
      right.assign(mid, refs.end());
    } else {
      const int nb = std::clamp(static_cast<int>(n / 2), std::min(4, bins_), bins_);
      const Split object = object_split(refs, centres, nb);
      Split spatial;
      if (budget > 0 && object.axis >= 0 && overlap(object.left, object.right) > min_overlap_)
        spatial = spatial_split(refs, node->box, nb, budget);
      const Split& best = spatial.cost < object.cost ? spatial : object;
      if (best.axis < 0) return leaf();
      const float split_cost =
          cfg_.traversal_cost + cfg_.intersection_cost * best.cost / node->box.half_area();
      const float leaf_cost = cfg_.intersection_cost * tests(n, triangles);
      if (n <= static_cast<uint32_t>(cfg_.max_leaf_size) && leaf_cost <= split_cost) return leaf();
      if (&best == &spatial) {
        partition_spatial(refs, spatial, node->box, left, right);
        // Clipping can leave a side empty, or every reference on both sides.
        if (left.empty() || right.empty() || (left.size() == n && right.size() == n)) {
          left.clear();
          right.clear();
        }
      }
      if (left.empty() && right.empty()) partition_object(refs, object, left, right);
      node->axis = best.axis;
    }
    const uint64_t used = left.size() + right.size() - n;
    const uint64_t rest = budget > used ? budget - used : 0;
    const uint64_t left_budget = rest * left.size() / (left.size() + right.size());
    std::vector<Ref>().swap(refs);  // the children own the references now
    if (n >= kParallelTaskSize) {
      tbb::parallel_invoke(
          [&] { node->left = build(std::move(left), depth + 1, left_budget); },
          [&] { node->right = build(std::move(right), depth + 1, rest - left_budget); });
    } else {
      node->left = build(std::move(left), depth + 1, left_budget);
      node->right = build(std::move(right), depth + 1, rest - left_budget);
    }
    return node;
  }

 private:
  /// SAH tests for n references of which `triangles` are triangles (as bvh_build.cpp).
  float tests(uint32_t n, uint32_t triangles) const {
    const uint32_t block = static_cast<uint32_t>(cfg_.leaf_block);
    return static_cast<float>((triangles + block - 1) / block + (n - triangles));
  }

  static float overlap(const Aabb& a, const Aabb& b) { return intersection(a, b).half_area(); }

  static int bin_of(float x, float origin, float scale, int nb) {
    return std::clamp(static_cast<int>((x - origin) * scale), 0, nb - 1);
  }

  /// Keeps in `best` the cheapest split between the bins of `axis`.
  void sweep(const SplitBins& s, int nb, int axis, float origin, float scale, Split& best) const {
    std::array<Aabb, kMaxBins> right_box;
    std::array<uint32_t, kMaxBins> right_count{};
    std::array<float, kMaxBins> right_cost{};
    Aabb acc;
    uint32_t count = 0, triangles = 0;
    for (int b = nb - 1; b > 0; --b) {
      acc.extend(s.box[b]);
      count += s.exit[b];
      triangles += s.exit_triangles[b];
      right_box[b] = acc;
      right_count[b] = count;
      right_cost[b] = acc.half_area() * tests(count, triangles);
    }
    acc = Aabb{};
    count = triangles = 0;
    for (int b = 0; b < nb - 1; ++b) {
      acc.extend(s.box[b]);
      count += s.enter[b];
      triangles += s.enter_triangles[b];
      if (count == 0 || right_count[b + 1] == 0) continue;
      const float cost = acc.half_area() * tests(count, triangles) + right_cost[b + 1];
      if (cost < best.cost) {
        best.cost = cost;
        best.axis = axis;
        best.bin = b + 1;
        best.bins = nb;
        best.origin = origin;
        best.scale = scale;
        best.left = acc;
        best.right = right_box[b + 1];
        best.left_count = count;
        best.right_count = right_count[b + 1];
      }
    }
  }

  Split object_split(const std::vector<Ref>& refs, const Aabb& centres, int nb) const {
    Split best;
    for (int axis = 0; axis < 3; ++axis) {
      const float extent = centres.hi[axis] - centres.lo[axis];
      if (!(extent > 0.f)) continue;
      const float origin = centres.lo[axis], scale = nb / extent;
      SplitBins s;
      for (const Ref& r : refs) {
        const int b = bin_of(r.box.centre()[axis], origin, scale, nb);
        const uint32_t triangle = r.prim < triangle_count_;
        s.box[b].extend(r.box);
        ++s.enter[b];
        ++s.exit[b];
        s.enter_triangles[b] += triangle;
        s.exit_triangles[b] += triangle;
      }
      sweep(s, nb, axis, origin, scale, best);
    }
    return best;
  }

  /// The bin planes of a spatial split are node.lo + k * extent / nb.
  static float plane(const Aabb& node, int axis, int k, int nb) {
    return k >= nb ? node.hi[axis]
                   : node.lo[axis] + (node.hi[axis] - node.lo[axis]) * static_cast<float>(k) /
                                         static_cast<float>(nb);
  }

  static Aabb intersection(const Aabb& a, const Aabb& b) {
    return {glm::max(a.lo, b.lo), glm::min(a.hi, b.hi)};
  }

  /// The boxes of a triangle's parts below and above the plane x[axis] = at.
  static void cut_triangle(const Vec3 (&v)[3], int axis, float at, Aabb& below, Aabb& above) {
    for (int i = 0; i < 3; ++i) {
      const Vec3& p = v[i];
      const Vec3& q = v[(i + 1) % 3];
      if (p[axis] <= at) below.extend(p);
      if (p[axis] >= at) above.extend(p);
      if ((p[axis] < at && q[axis] > at) || (p[axis] > at && q[axis] < at)) {
        Vec3 x = p + (at - p[axis]) / (q[axis] - p[axis]) * (q - p);
        x[axis] = at;
        below.extend(x);
        above.extend(x);
      }
    }
  }

  /// A reference's box cut to [from, to] along `axis`, then its primitive's part there.
  Aabb clipped(const Ref& r, int axis, float from, float to) const {
    Aabb cell = r.box;
    cell.lo[axis] = std::max(cell.lo[axis], from);
    cell.hi[axis] = std::min(cell.hi[axis], to);
    if (cell.lo[axis] > cell.hi[axis]) return Aabb{};
    return clip_to_cell(geometry_, r.prim, r.box, cell);
  }

  Split spatial_split(const std::vector<Ref>& refs, const Aabb& node, int nb,
                      uint64_t budget) const {
    Split best;
    for (int axis = 0; axis < 3; ++axis) {
      const float extent = node.hi[axis] - node.lo[axis];
      if (!(extent > 0.f)) continue;
      const float origin = node.lo[axis], scale = nb / extent;
      SplitBins s;
      for (const Ref& r : refs) {
        const int first = bin_of(r.box.lo[axis], origin, scale, nb);
        const int last = bin_of(r.box.hi[axis], origin, scale, nb);
        const uint32_t triangle = r.prim < triangle_count_;
        ++s.enter[first];
        ++s.exit[last];
        s.enter_triangles[first] += triangle;
        s.exit_triangles[last] += triangle;
        if (first == last) {
          s.box[first].extend(r.box);
          continue;
        }
        if (r.prim >= triangle_count_) {  // a sphere or quadric: its box, cut to each bin
          for (int b = first; b <= last; ++b) {
            Aabb part = r.box;
            part.lo[axis] = std::max(part.lo[axis], plane(node, axis, b, nb));
            part.hi[axis] = std::min(part.hi[axis], plane(node, axis, b + 1, nb));
            if (!part.empty()) s.box[b].extend(part);
          }
          continue;
        }
        // Only the cost estimate uses these boxes (the chosen split clips
        // exactly): the triangle is cut once per plane, in float, and a bin
        // gets the box between its two planes.
        const glm::uvec3 t = geometry_.tri_indices[r.prim];
        const Vec3 v[3] = {geometry_.positions[t.x], geometry_.positions[t.y],
                           geometry_.positions[t.z]};
        Aabb above = r.box;
        for (int b = first; b <= last; ++b) {
          Aabb part = above;
          if (b < last) {
            Aabb below, next_above;
            cut_triangle(v, axis, plane(node, axis, b + 1, nb), below, next_above);
            part = intersection(part, below);
            above = intersection(r.box, next_above);
          }
          if (!part.empty()) s.box[b].extend(part);
        }
      }
      Split candidate;
      sweep(s, nb, axis, origin, scale, candidate);
      // A split that would list more duplicates than the budget allows is not one.
      if (candidate.axis >= 0 &&
          candidate.left_count + candidate.right_count - refs.size() <= budget &&
          candidate.cost < best.cost)
        best = candidate;
    }
    return best;
  }

  void partition_object(const std::vector<Ref>& refs, const Split& s, std::vector<Ref>& left,
                        std::vector<Ref>& right) const {
    for (const Ref& r : refs)
      (bin_of(r.box.centre()[s.axis], s.origin, s.scale, s.bins) < s.bin ? left : right)
          .push_back(r);
  }

  void partition_spatial(const std::vector<Ref>& refs, const Split& s, const Aabb& node,
                         std::vector<Ref>& left, std::vector<Ref>& right) const {
    const int nb = s.bins;
    const float at = plane(node, s.axis, s.bin, nb);
    for (const Ref& r : refs) {
      const int first = bin_of(r.box.lo[s.axis], s.origin, s.scale, nb);
      const int last = bin_of(r.box.hi[s.axis], s.origin, s.scale, nb);
      if (last < s.bin) {
        left.push_back(r);
      } else if (first >= s.bin) {
        right.push_back(r);
      } else {
        const Aabb l = clipped(r, s.axis, -kInfinity, at), h = clipped(r, s.axis, at, kInfinity);
        if (!l.empty()) left.push_back({l, r.prim});
        if (!h.empty()) right.push_back({h, r.prim});
      }
    }
  }

  const Bvh::Config& cfg_;
  const Geometry& geometry_;
  int bins_;
  uint32_t triangle_count_;  ///< ids below it are triangles
  float min_overlap_;        ///< object-split children overlapping less are not spatially split
};

std::unique_ptr<BuildNode> flatten_leaves(SplitNode& s, std::vector<uint32_t>& ids) {
  auto b = std::make_unique<BuildNode>();
  b->box = s.box;
  b->axis = s.axis;
  if (!s.left) {
    b->begin = static_cast<uint32_t>(ids.size());
    ids.insert(ids.end(), s.prims.begin(), s.prims.end());
    b->end = static_cast<uint32_t>(ids.size());
    return b;
  }
  b->left = flatten_leaves(*s.left, ids);
  b->right = flatten_leaves(*s.right, ids);
  return b;
}

}  // namespace

std::unique_ptr<BuildNode> build_spatial_split_tree(const Bvh::Config& config,
                                                    const Geometry& geometry,
                                                    std::span<const Aabb> boxes,
                                                    std::vector<uint32_t>& ids) {
  std::vector<Ref> refs;
  refs.reserve(ids.size());
  Aabb root;
  for (uint32_t id : ids) {
    refs.push_back({boxes[id], id});
    root.extend(boxes[id]);
  }
  const uint64_t budget = static_cast<uint64_t>(config.split_budget * double(ids.size()));
  const SpatialSplitBuilder builder(config, geometry, root.half_area());
  std::unique_ptr<SplitNode> tree = builder.build(std::move(refs), 0, budget);
  ids.clear();
  return flatten_leaves(*tree, ids);
}

}  // namespace whitted
