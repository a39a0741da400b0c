#include "accel/kdtree.h"

#include "accel/clip.h"

#include "core/prepared_ray.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include <tbb/parallel_invoke.h>
#include <tbb/parallel_sort.h>

namespace whitted {

KdTree::Config KdTree::Config::from(const AccelOptions& o) {
  Config c;
  c.traversal_cost =
      static_cast<float>(o.get_double(kName, "traversal_cost", c.traversal_cost, 0.0, 1e6));
  c.intersection_cost =
      static_cast<float>(o.get_double(kName, "intersection_cost", c.intersection_cost, 1e-6, 1e6));
  c.empty_bonus = static_cast<float>(o.get_double(kName, "empty_bonus", c.empty_bonus, 0.0, 1.0));
  c.max_depth = o.get_int(kName, "max_depth", c.max_depth, 0, 64);
  o.reject_unread(kName);
  return c;
}

namespace {

enum EventType : uint8_t { kEnd = 0, kPlanar = 1, kStart = 2 };

struct Event {
  float pos;
  uint32_t prim;
  uint8_t axis;
  uint8_t type;
  bool operator<(const Event& o) const {
    if (axis != o.axis) return axis < o.axis;
    if (pos != o.pos) return pos < o.pos;
    if (type != o.type) return type < o.type;
    return prim < o.prim;
  }
};

enum Side : uint8_t { kBoth = 0, kLeftOnly = 1, kRightOnly = 2 };

}  // namespace

/// Nodes and references of one subtree with subtree-local indices, so that
/// subtrees can be built in parallel and spliced in a fixed order (the tree and
/// its statistics do not depend on the thread count).
struct KdSubtree {
  std::vector<KdTree::Node> nodes;
  std::vector<uint32_t> refs;
  size_t leaves = 0, empty_leaves = 0, max_depth = 0;
  double sah = 0.0;

  void splice(KdSubtree&& o) {
    const auto node_base = static_cast<uint32_t>(nodes.size());
    const auto ref_base = static_cast<uint32_t>(refs.size());
    for (KdTree::Node n : o.nodes) {
      n.index += n.axis == 3 ? ref_base : node_base;
      nodes.push_back(n);
    }
    refs.insert(refs.end(), o.refs.begin(), o.refs.end());
    leaves += o.leaves;
    empty_leaves += o.empty_leaves;
    max_depth = std::max(max_depth, o.max_depth);
    sah += o.sah;
  }
};

/// Per-task buffers a node needs only until it recurses, reused down the
/// tree so that a node costs one allocation (its children's event lists).
struct KdScratch {
  explicit KdScratch(size_t primitives) : side(primitives, kBoth) {}
  std::vector<Side> side;
  std::vector<uint32_t> prims;
  std::vector<Event> el, er, bl, br;
};

/// The recursive builder: the event lists of a node are split into its
/// children's; the top levels' right children are built by parallel tasks.
class KdBuilder {
 public:
  KdBuilder(const KdTree::Config& config, const Geometry& g, std::span<const Aabb> boxes,
            const Aabb& scene_box, int max_depth)
      : c_(config),
        g_(g),
        boxes_(boxes),
        scene_area_(scene_box.half_area()),
        max_depth_(max_depth) {}

  Aabb clip(uint32_t prim, const Aabb& cell) const {
    return clip_to_cell(g_, prim, boxes_[prim], cell);
  }

  static void add_events(uint32_t prim, const Aabb& b, std::vector<Event>& out) {
    for (uint8_t a = 0; a < 3; ++a) {
      if (b.lo[a] == b.hi[a]) {
        out.push_back({b.lo[a], prim, a, kPlanar});
      } else {
        out.push_back({b.lo[a], prim, a, kStart});
        out.push_back({b.hi[a], prim, a, kEnd});
      }
    }
  }

  /// Appends the subtree of a node to `out`; `scratch` belongs to the calling task.
  void build(std::vector<Event> events, size_t n, const Aabb& box, int depth, KdSubtree& out,
             KdScratch& scratch) const {
    const uint32_t me = static_cast<uint32_t>(out.nodes.size());
    out.nodes.push_back({0.f, 3, 0, 0});
    out.max_depth = std::max(out.max_depth, static_cast<size_t>(depth) + 1);
    const KdTree::Config& c = c_;
    const float area_share = scene_area_ > 0.f ? box.half_area() / scene_area_ : 1.f;

    // SAH sweep over every candidate plane (Wald & Havran, algorithm 2).
    const float area = box.half_area();
    float best_cost = kInfinity, best_pos = 0.f;
    int best_axis = -1;
    bool best_planar_left = true;
    const Vec3 ext = box.extent();
    size_t i = 0;
    while (i < events.size()) {
      const uint8_t axis = events[i].axis;
      // A child's half area is cap + length * perimeter along the split axis.
      const int b1 = (axis + 1) % 3, b2 = (axis + 2) % 3;
      const float cap = ext[b1] * ext[b2], perimeter = ext[b1] + ext[b2];
      const float lo = box.lo[axis], hi = box.hi[axis];
      size_t nl = 0, nr = n;
      while (i < events.size() && events[i].axis == axis) {
        const float pos = events[i].pos;
        size_t p_end = 0, p_planar = 0, p_start = 0;
        for (; i < events.size() && events[i].axis == axis && events[i].pos == pos; ++i) {
          const uint8_t type = events[i].type;  // sorted: ends, then planars, then starts
          p_end += type == kEnd;
          p_planar += type == kPlanar;
          p_start += type == kStart;
        }
        nr -= p_planar + p_end;
        if (pos > lo && pos < hi && area > 0.f) {
          const float pl = (cap + (pos - lo) * perimeter) / area,
                      pr = (cap + (hi - pos) * perimeter) / area;
          // Planar primitives go to the cheaper side; without any, one candidate.
          for (int planar_left = 1; planar_left >= (p_planar ? 0 : 1); --planar_left) {
            const size_t cl = nl + (planar_left ? p_planar : 0),
                         cr = nr + (planar_left ? 0 : p_planar);
            float cost = c.traversal_cost + c.intersection_cost * (pl * float(cl) + pr * float(cr));
            if (cl == 0 || cr == 0) cost *= c.empty_bonus;
            if (cost < best_cost) {
              best_cost = cost;
              best_pos = pos;
              best_axis = axis;
              best_planar_left = planar_left != 0;
            }
          }
        }
        nl += p_start + p_planar;
      }
    }

    std::vector<Side>& side = scratch.side;
    std::vector<uint32_t>& prims = scratch.prims;
    prims.clear();
    for (const Event& e : events)
      if (e.axis == 0 && e.type != kEnd) prims.push_back(e.prim);
    if (best_axis < 0 || depth >= max_depth_ || best_cost >= c.intersection_cost * float(n)) {
      std::sort(prims.begin(), prims.end());
      out.nodes[me] = {0.f, 3, static_cast<uint32_t>(out.refs.size()),
                       static_cast<uint32_t>(prims.size())};
      out.refs.insert(out.refs.end(), prims.begin(), prims.end());
      ++out.leaves;
      out.empty_leaves += prims.empty();
      out.sah += double(area_share) * c.intersection_cost * double(prims.size());
      return;
    }
    out.sah += double(area_share) * c.traversal_cost;

    // Classify (algorithm 3): left only, right only, or both (to be clipped).
    for (uint32_t p : prims) side[p] = kBoth;
    for (const Event& e : events) {
      if (e.axis != best_axis) continue;
      if (e.type == kEnd && e.pos <= best_pos)
        side[e.prim] = kLeftOnly;
      else if (e.type == kStart && e.pos >= best_pos)
        side[e.prim] = kRightOnly;
      else if (e.type == kPlanar) {
        if (e.pos < best_pos || (e.pos == best_pos && best_planar_left)) side[e.prim] = kLeftOnly;
        if (e.pos > best_pos || (e.pos == best_pos && !best_planar_left)) side[e.prim] = kRightOnly;
      }
    }
    Aabb lbox = box, rbox = box;
    lbox.hi[best_axis] = best_pos;
    rbox.lo[best_axis] = best_pos;
    // Events of one-sided primitives keep their order; straddlers get new,
    // clipped events, sorted (few) and merged: O(N log N) overall.
    std::vector<Event>&el = scratch.el, &er = scratch.er, &bl = scratch.bl, &br = scratch.br;
    el.clear();
    er.clear();
    bl.clear();
    br.clear();
    for (const Event& e : events) {
      if (side[e.prim] == kLeftOnly)
        el.push_back(e);
      else if (side[e.prim] == kRightOnly)
        er.push_back(e);
    }
    size_t nl = 0, nr = 0;
    for (uint32_t p : prims) {
      if (side[p] == kLeftOnly)
        ++nl;
      else if (side[p] == kRightOnly)
        ++nr;
      else {
        const Aabb cl = clip(p, lbox), cr = clip(p, rbox);
        if (!cl.empty()) {
          add_events(p, cl, bl);
          ++nl;
        }
        if (!cr.empty()) {
          add_events(p, cr, br);
          ++nr;
        }
      }
    }
    events.clear();
    events.shrink_to_fit();
    std::sort(bl.begin(), bl.end());
    std::sort(br.begin(), br.end());
    std::vector<Event> left(el.size() + bl.size()), right(er.size() + br.size());
    std::merge(el.begin(), el.end(), bl.begin(), bl.end(), left.begin());
    std::merge(er.begin(), er.end(), br.begin(), br.end(), right.begin());

    out.nodes[me].split = best_pos;
    out.nodes[me].axis = static_cast<uint32_t>(best_axis);
    // Near the root, where subtrees are big, the right one is a parallel task
    // with its own node list and scratch.
    constexpr int kParallelDepth = 4;
    constexpr size_t kParallelPrims = 4096;
    if (depth < kParallelDepth && nl + nr >= kParallelPrims) {
      KdSubtree right_tree;
      tbb::parallel_invoke([&] { build(std::move(left), nl, lbox, depth + 1, out, scratch); },
                           [&] {
                             KdScratch right_scratch(boxes_.size());
                             build(std::move(right), nr, rbox, depth + 1, right_tree,
                                   right_scratch);
                           });
      out.nodes[me].index = static_cast<uint32_t>(out.nodes.size());
      out.splice(std::move(right_tree));
      return;
    }
    build(std::move(left), nl, lbox, depth + 1, out, scratch);
    out.nodes[me].index = static_cast<uint32_t>(out.nodes.size());
    build(std::move(right), nr, rbox, depth + 1, out, scratch);
  }

 private:
  const KdTree::Config& c_;
  const Geometry& g_;
  std::span<const Aabb> boxes_;
  float scene_area_;
  int max_depth_;
};

void KdTree::build(const Geometry& geometry, std::span<const Aabb> boxes,
                   std::span<const Vec3> centres) {
  (void)centres;
  const auto t0 = std::chrono::steady_clock::now();
  geometry_ = &geometry;
  nodes_.clear();
  refs_.clear();
  stats_ = {};
  stats_.name = kName;
  stats_.primitives = boxes.size();
  box_ = Aabb{};
  std::vector<Event> events;
  size_t n = 0;
  for (uint32_t i = 0; i < boxes.size(); ++i)
    if (boxes[i].finite() && !boxes[i].empty()) box_.extend(boxes[i]);
  if (!box_.empty()) {
    for (uint32_t i = 0; i < boxes.size(); ++i)
      if (boxes[i].finite() && !boxes[i].empty()) {
        KdBuilder::add_events(i, boxes[i], events);
        ++n;
      }
    tbb::parallel_sort(events.begin(), events.end());  // a total order: same result
    const int max_depth = config_.max_depth > 0
                              ? config_.max_depth
                              : static_cast<int>(std::lround(8 + 1.3 * std::log2(double(n))));
    const KdBuilder builder(config_, geometry, boxes, box_, max_depth);
    KdSubtree tree;
    KdScratch scratch(boxes.size());
    builder.build(std::move(events), n, box_, 0, tree, scratch);
    nodes_ = std::move(tree.nodes);
    refs_ = std::move(tree.refs);
    stats_.nodes = nodes_.size();
    stats_.leaves = tree.leaves;
    stats_.empty_share = double(tree.empty_leaves);
    stats_.max_depth = tree.max_depth;
    stats_.sah_cost = tree.sah;
  }
  stats_.finish_leaves(refs_.size(), nodes_.size() * sizeof(Node));
  stats_.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

template <bool kAnyHit, bool kCount>
bool KdTree::traverse(const Ray& ray, Hit& hit, TraversalStats* stats) const {
  if (nodes_.empty()) return false;
  constexpr float kSlack = kConservativeSlack;
  const PreparedRay pr(ray);
  // The scene box gives the first interval (conservative slab test).
  float tmin = intersect_box(box_, pr, ray.tmin, hit.t * kSlack);
  if (tmin == kInfinity) return false;
  float tmax = std::min(hit.t, ray.tmax) * kSlack;
  for (int a = 0; a < 3; ++a) {  // far end of the box along the ray
    if (ray.dir[a] == 0.f) continue;
    const float t1 = ((pr.neg[a] ? box_.lo[a] : box_.hi[a]) - ray.org[a]) * pr.inv_dir[a] * kSlack;
    tmax = std::min(tmax, t1);
  }
  struct Entry {
    uint32_t node;
    float tmin, tmax;
  };
  Entry stack[128];
  int sp = 0;
  uint32_t node = 0;
  bool found = false;
  for (;;) {
    if (tmin <= hit.t * kSlack) {
      const Node& n = nodes_[node];
      if (kCount) ++stats->nodes;
      if (n.axis != 3) {
        const int a = static_cast<int>(n.axis);
        const float t_plane = (n.split - ray.org[a]) * pr.inv_dir[a];
        const bool below_first =
            ray.org[a] < n.split || (ray.org[a] == n.split && ray.dir[a] <= 0.f);
        const uint32_t first = below_first ? node + 1 : n.index,
                       second = below_first ? n.index : node + 1;
        // Planes crossed within rounding of the interval's ends (or a NaN
        // t_plane: origin on the plane, d = 0 on its axis) visit both children.
        if (t_plane > tmax * kSlack || t_plane <= 0.f) {
          node = first;
        } else if (t_plane * kSlack < tmin) {
          node = second;
        } else {
          if (sp < 128) stack[sp++] = {second, std::max(tmin, t_plane / kSlack), tmax};
          node = first;
          tmax = std::min(tmax, t_plane * kSlack);
        }
        continue;
      }
      for (uint32_t i = n.index; i < n.index + n.count; ++i) {
        if (kCount) ++stats->tests;
        if (geometry_->intersect(refs_[i], pr, hit)) {
          found = true;
          if (kAnyHit) return true;
        }
      }
    }
    if (sp == 0) return found;
    const Entry e = stack[--sp];
    node = e.node;
    tmin = e.tmin;
    tmax = e.tmax;
  }
}

template bool KdTree::traverse<false, false>(const Ray&, Hit&, TraversalStats*) const;
template bool KdTree::traverse<true, false>(const Ray&, Hit&, TraversalStats*) const;
template bool KdTree::traverse<false, true>(const Ray&, Hit&, TraversalStats*) const;
template bool KdTree::traverse<true, true>(const Ray&, Hit&, TraversalStats*) const;

}  // namespace whitted
