// Top-down binned SAH build (Wald 2007, "On fast construction of SAH-based
// bounding volume hierarchies"): large nodes bin their centroids in parallel,
// subtrees are built as parallel tasks, and the result is flattened depth-first
// so that a node's first child is the next node. The tree depends only on the
// input, never on the thread count.

#include "accel/build_node.h"

#include <emmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <type_traits>

namespace whitted {

namespace {

constexpr int kMaxBins =
    32;  // keeps the per-node bin arrays small (they are initialised for every node)
constexpr uint32_t kParallelTaskSize = 4096;  ///< subtrees at least this big become tasks
constexpr uint32_t kParallelBinSize = 65536;  ///< nodes at least this big bin in parallel
constexpr int kMedianSplitDepth =
    48;  ///< below it, split at the object median: depth stays bounded

/// Per-bin primitive boxes, centroid boxes and counts. Only the first `bins`
/// entries are initialised: a node never pays for the capacity it does not use.
struct BinBox {   // trivially constructible, unlike Aabb: set up only when used
  __m128 lo, hi;  // x, y, z and an unused lane: one SSE min and max per extension
  void reset() {
    lo = _mm_set1_ps(kInfinity);
    hi = _mm_set1_ps(-kInfinity);
  }
  void extend(__m128 l, __m128 h) {
    lo = _mm_min_ps(lo, l);
    hi = _mm_max_ps(hi, h);
  }
  void extend(const BinBox& b) { extend(b.lo, b.hi); }
  Aabb aabb() const {
    alignas(16) float l[4], h[4];
    _mm_store_ps(l, lo);
    _mm_store_ps(h, hi);
    return {Vec3(l[0], l[1], l[2]), Vec3(h[0], h[1], h[2])};
  }
};
static_assert(std::is_trivially_default_constructible_v<BinBox>);

struct Bins {
  BinBox box[3][kMaxBins];
  BinBox centres[3][kMaxBins];
  uint32_t count[3][kMaxBins];
  uint32_t triangles[3][kMaxBins];  ///< of count, how many are triangles
};

/// Boxes of the primitives in a range and of their centroids.
struct RangeBounds {
  Aabb box, centres;
};

class Builder {
 public:
  Builder(const Bvh::Config& c, std::span<const Aabb> boxes, std::span<const Vec3> centres,
          std::vector<uint32_t>& ids, uint32_t triangle_count)
      : cfg_(c),
        boxes_(boxes),
        centres_(centres),
        ids_(ids),
        bins_(std::min(c.bins, kMaxBins)),
        triangle_count_(triangle_count) {}

  RangeBounds bounds_of(uint32_t begin, uint32_t end) const {
    RangeBounds r;
    for (uint32_t i = begin; i < end; ++i) {
      r.box.extend(boxes_[ids_[i]]);
      r.centres.extend(centres_[ids_[i]]);
    }
    return r;
  }

  /// SAH tests for n primitives of which `triangles` are triangles: triangles
  /// go leaf_block at a time, spheres and quadrics one by one.
  float tests(uint32_t n, uint32_t triangles) const {
    const uint32_t block = static_cast<uint32_t>(cfg_.leaf_block);
    return static_cast<float>((triangles + block - 1) / block + (n - triangles));
  }

  /// `bounds` are those of the primitives in [begin, end), computed by the parent.
  std::unique_ptr<BuildNode> build(uint32_t begin, uint32_t end, int depth,
                                   const RangeBounds& bounds) {
    auto node = std::make_unique<BuildNode>();
    node->begin = begin;
    node->end = end;
    node->box = bounds.box;
    const Aabb& centre_box = bounds.centres;
    const uint32_t n = end - begin;
    RangeBounds left_bounds, right_bounds;
    if (n <= 1) return node;

    uint32_t mid = begin;
    const Vec3 extent = centre_box.extent();
    const bool all_at_one_point = !(max_component(extent) > 0.f);
    if (all_at_one_point || depth >= kMedianSplitDepth) {
      if (n <= static_cast<uint32_t>(cfg_.max_leaf_size)) return node;
      // No centroid separates them (or the tree is already deep): halve by index.
      const int axis = all_at_one_point ? 0 : max_dimension(extent);
      mid = begin + n / 2;
      if (!all_at_one_point)
        std::nth_element(
            ids_.begin() + begin, ids_.begin() + mid, ids_.begin() + end,
            [&](uint32_t a, uint32_t b) { return centres_[a][axis] < centres_[b][axis]; });
      node->axis = axis;
      left_bounds = bounds_of(begin, mid);
      right_bounds = bounds_of(mid, end);
    } else {
      // Small nodes bin coarser: initialising and sweeping 16 bins per axis
      // cost more there than the finer split positions gain.
      const int nb = std::clamp(static_cast<int>(n / 2), std::min(4, bins_), bins_);
      Bins bins = bin(begin, end, centre_box, nb);
      float best_cost = kInfinity;
      int best_axis = -1, best_split = 0;
      for (int axis = 0; axis < 3; ++axis) {
        if (!(extent[axis] > 0.f)) continue;
        // Sweep from the right to get the cost of every split between bins.
        std::array<float, kMaxBins> right_area{};
        std::array<uint32_t, kMaxBins> right_count{};
        std::array<float, kMaxBins> right_tests{};
        Aabb acc;
        uint32_t cnt = 0, tris = 0;
        for (int b = nb - 1; b > 0; --b) {
          acc.extend(bins.box[axis][b].aabb());
          cnt += bins.count[axis][b];
          tris += bins.triangles[axis][b];
          right_area[b] = acc.half_area();
          right_count[b] = cnt;
          right_tests[b] = tests(cnt, tris);
        }
        acc = Aabb{};
        cnt = tris = 0;
        for (int b = 0; b < nb - 1; ++b) {
          acc.extend(bins.box[axis][b].aabb());
          cnt += bins.count[axis][b];
          tris += bins.triangles[axis][b];
          if (cnt == 0 || right_count[b + 1] == 0) continue;
          float cost = acc.half_area() * tests(cnt, tris) + right_area[b + 1] * right_tests[b + 1];
          if (cost < best_cost) {
            best_cost = cost;
            best_axis = axis;
            best_split = b + 1;
          }
        }
      }
      const float area = node->box.half_area();
      const float split_cost = cfg_.traversal_cost + cfg_.intersection_cost * best_cost / area;
      if (best_axis < 0) return node;
      uint32_t node_triangles = 0;
      for (int b = 0; b < nb; ++b) node_triangles += bins.triangles[best_axis][b];
      const float leaf_cost = cfg_.intersection_cost * tests(n, node_triangles);
      if (n <= static_cast<uint32_t>(cfg_.max_leaf_size) && leaf_cost <= split_cost) return node;
      const float lo = centre_box.lo[best_axis], scale = nb / extent[best_axis];
      auto it = std::partition(ids_.begin() + begin, ids_.begin() + end, [&](uint32_t id) {
        return bin_index(centres_[id][best_axis], lo, scale, nb) < best_split;
      });
      mid = static_cast<uint32_t>(it - ids_.begin());
      node->axis = best_axis;
      for (int b = 0; b < nb; ++b) {
        RangeBounds& side = b < best_split ? left_bounds : right_bounds;
        side.box.extend(bins.box[best_axis][b].aabb());
        side.centres.extend(bins.centres[best_axis][b].aabb());
      }
    }
    if (n >= kParallelTaskSize) {
      tbb::parallel_invoke([&] { node->left = build(begin, mid, depth + 1, left_bounds); },
                           [&] { node->right = build(mid, end, depth + 1, right_bounds); });
    } else {
      node->left = build(begin, mid, depth + 1, left_bounds);
      node->right = build(mid, end, depth + 1, right_bounds);
    }
    return node;
  }

 private:
  static int bin_index(float c, float lo, float scale, int nb) {
    int b = static_cast<int>((c - lo) * scale);
    return std::clamp(b, 0, nb - 1);
  }

  void bin_range(uint32_t begin, uint32_t end, const Aabb& cb, int nb, Bins& out) const {
    float scale[3];
    bool active[3];
    for (int axis = 0; axis < 3; ++axis) {
      const float extent = cb.hi[axis] - cb.lo[axis];
      active[axis] = extent > 0.f;
      scale[axis] = active[axis] ? nb / extent : 0.f;
    }
    const __m128 lo = _mm_setr_ps(cb.lo.x, cb.lo.y, cb.lo.z, 0.f);
    const __m128 scale4 = _mm_setr_ps(scale[0], scale[1], scale[2], 0.f);
    for (uint32_t i = begin; i < end; ++i) {
      const uint32_t id = ids_[i];
      const Vec3 c = centres_[id];
      const Aabb& box = boxes_[id];
      const __m128 c4 = _mm_setr_ps(c.x, c.y, c.z, 0.f);
      const __m128 box_lo = _mm_setr_ps(box.lo.x, box.lo.y, box.lo.z, 0.f);
      const __m128 box_hi = _mm_setr_ps(box.hi.x, box.hi.y, box.hi.z, 0.f);
      // bin_index's arithmetic for the three axes at once (truncation as its cast).
      alignas(16) int32_t raw[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(raw),
                      _mm_cvttps_epi32(_mm_mul_ps(_mm_sub_ps(c4, lo), scale4)));
      const uint32_t triangle = id < triangle_count_;
      for (int axis = 0; axis < 3; ++axis) {
        if (!active[axis]) continue;
        const int b = std::clamp(raw[axis], 0, nb - 1);
        out.box[axis][b].extend(box_lo, box_hi);
        out.centres[axis][b].extend(c4, c4);
        ++out.count[axis][b];
        out.triangles[axis][b] += triangle;
      }
    }
  }

  static Bins empty_bins(int nb) {
    Bins b;
    for (int axis = 0; axis < 3; ++axis)
      for (int k = 0; k < nb; ++k) {
        b.box[axis][k].reset();
        b.centres[axis][k].reset();
        b.count[axis][k] = 0;
        b.triangles[axis][k] = 0;
      }
    return b;
  }

  Bins bin(uint32_t begin, uint32_t end, const Aabb& cb, int nb) const {
    if (end - begin < kParallelBinSize) {
      Bins b = empty_bins(nb);
      bin_range(begin, end, cb, nb, b);
      return b;
    }
    // Box unions and counts are exact, so the reduction order cannot change the result.
    return tbb::parallel_reduce(
        tbb::blocked_range<uint32_t>(begin, end, 16384), empty_bins(nb),
        [&](const tbb::blocked_range<uint32_t>& r, Bins acc) {
          bin_range(r.begin(), r.end(), cb, nb, acc);
          return acc;
        },
        [nb](Bins a, const Bins& b) {
          for (int axis = 0; axis < 3; ++axis)
            for (int k = 0; k < nb; ++k) {
              a.box[axis][k].extend(b.box[axis][k]);
              a.centres[axis][k].extend(b.centres[axis][k]);
              a.count[axis][k] += b.count[axis][k];
              a.triangles[axis][k] += b.triangles[axis][k];
            }
          return a;
        });
  }

  const Bvh::Config& cfg_;
  std::span<const Aabb> boxes_;
  std::span<const Vec3> centres_;
  std::vector<uint32_t>& ids_;
  int bins_;
  uint32_t triangle_count_;  ///< ids below it are triangles
};

struct Flattener {
  std::vector<BvhNode>& nodes;
  AccelStats& stats;
  const Bvh::Config& cfg;
  float root_area;
  double sah = 0.0;

  void flatten(const BuildNode& b, size_t depth) {
    const size_t me = nodes.size();
    nodes.push_back({b.box.lo, 0, b.box.hi, 0, static_cast<uint16_t>(b.axis)});
    stats.max_depth = std::max(stats.max_depth, depth);
    const double rel_area = root_area > 0 ? b.box.half_area() / root_area : 1.0;
    if (!b.left) {
      const uint32_t count = b.end - b.begin;
      if (count > 0xFFFF)
        throw std::logic_error("Bvh::build: leaf of " + std::to_string(count) + " primitives");
      nodes[me].index = b.begin;
      nodes[me].count = static_cast<uint16_t>(count);
      ++stats.leaves;
      sah += rel_area * cfg.intersection_cost * count;
      return;
    }
    sah += rel_area * cfg.traversal_cost;
    flatten(*b.left, depth + 1);
    nodes[me].index = static_cast<uint32_t>(nodes.size());
    flatten(*b.right, depth + 1);
  }
};

size_t count_nodes(const BuildNode& b) {
  return 1 + (b.left ? count_nodes(*b.left) + count_nodes(*b.right) : 0);
}

}  // namespace

void Bvh::build(const Geometry& geometry, std::span<const Aabb> boxes,
                std::span<const Vec3> centres) {
  const auto t0 = std::chrono::steady_clock::now();
  geometry_ = &geometry;
  nodes_.clear();
  leaf_prims_.clear();
  std::vector<uint32_t> prim_ids;
  stats_ = {};
  stats_.name = kName;
  for (uint32_t i = 0; i < boxes.size(); ++i)
    if (boxes[i].finite() && !boxes[i].empty()) prim_ids.push_back(i);
  stats_.primitives = boxes.size();
  if (!prim_ids.empty()) {
    std::unique_ptr<BuildNode> root;
    if (config_.spatial_splits) {
      root = build_spatial_split_tree(config_, geometry, boxes, prim_ids);
    } else {
      Builder builder(config_, boxes, centres, prim_ids, geometry.triangle_count());
      const uint32_t n = static_cast<uint32_t>(prim_ids.size());
      root = builder.build(0, n, 0, builder.bounds_of(0, n));
    }
    nodes_.reserve(count_nodes(*root));  // exact: no shrink (and copy) afterwards
    Flattener f{nodes_, stats_, config_, root->box.half_area()};
    f.flatten(*root, 1);
    stats_.sah_cost = f.sah;
    stats_.references = prim_ids.size();
    leaf_prims_.resize(prim_ids.size());
    for (size_t i = 0; i < prim_ids.size(); ++i) {
      BvhLeafPrim& lp = leaf_prims_[i];
      lp.prim = prim_ids[i];
      lp.v0 = lp.v1 = lp.v2 = Vec3(0.f);
      if (lp.prim < geometry.triangle_count()) {
        const glm::uvec3 v = geometry.tri_indices[lp.prim];
        lp.v0 = geometry.positions[v.x];
        lp.v1 = geometry.positions[v.y];
        lp.v2 = geometry.positions[v.z];
      }
    }
  }
  stats_.nodes = nodes_.size();
  stats_.avg_leaf_size = stats_.leaves ? double(prim_ids.size()) / double(stats_.leaves) : 0.0;
  stats_.bytes = nodes_.size() * sizeof(BvhNode) + leaf_prims_.size() * sizeof(BvhLeafPrim);
  stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace whitted
