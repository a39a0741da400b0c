#include "accel/kdtree.h"

#include "core/prepared_ray.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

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

/// The recursive builder; a friend so it fills the tree directly.
class KdBuilder {
 public:
  KdBuilder(KdTree& tree, const Geometry& g, std::span<const Aabb> boxes)
      : tree_(tree), g_(g), boxes_(boxes), side_(boxes.size(), kBoth) {}

  /// The part of primitive `prim` inside `cell`: a triangle is clipped exactly
  /// (Sutherland-Hodgman against the six planes), other kinds use their box.
  /// Widened by a hair and clamped to the cell, so rounding never drops a
  /// primitive from a cell it touches; empty when it misses the cell.
  Aabb clip(uint32_t prim, const Aabb& cell) const {
    Aabb out;
    const Aabb& b = boxes_[prim];
    for (int a = 0; a < 3; ++a)
      if (b.lo[a] > cell.hi[a] || b.hi[a] < cell.lo[a]) return Aabb{};
    if (g_.kind(prim) == PrimKind::kTriangle) {
      // A triangle clipped by six planes has at most 9 vertices: no allocation.
      const glm::uvec3 t = g_.tri_indices[prim];
      std::array<DVec3, 12> poly{DVec3(g_.positions[t.x]), DVec3(g_.positions[t.y]),
                                 DVec3(g_.positions[t.z])},
          next;
      size_t count = 3;
      for (int a = 0; a < 3 && count > 0; ++a)
        for (int side = 0; side < 2 && count > 0; ++side) {
          const double plane = side ? cell.hi[a] : cell.lo[a];
          auto inside = [&](const DVec3& p) { return side ? p[a] <= plane : p[a] >= plane; };
          size_t m = 0;
          for (size_t i = 0; i < count; ++i) {
            const DVec3& p = poly[i];
            const DVec3& q = poly[(i + 1) % count];
            if (inside(p)) next[m++] = p;
            if (inside(p) != inside(q)) {
              const double s = (plane - p[a]) / (q[a] - p[a]);
              DVec3 x = p + s * (q - p);
              x[a] = plane;
              next[m++] = x;
            }
          }
          poly = next;
          count = m;
        }
      for (size_t i = 0; i < count; ++i) out.extend(Vec3(poly[i]));
      if (out.empty()) return Aabb{};
    } else {
      out = b;
    }
    const Vec3 eps = 1e-6f * (out.extent() + abs(out.lo) + abs(out.hi));
    out.lo = glm::max(out.lo - eps, cell.lo);
    out.hi = glm::min(out.hi + eps, cell.hi);
    return out.empty() ? Aabb{} : out;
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

  void build(std::vector<Event> events, size_t n, const Aabb& box, int depth) {
    const uint32_t me = static_cast<uint32_t>(tree_.nodes_.size());
    tree_.nodes_.push_back({0.f, 3, 0, 0});
    tree_.stats_.max_depth = std::max(tree_.stats_.max_depth, static_cast<size_t>(depth) + 1);
    ++tree_.stats_.nodes;
    const KdTree::Config& c = tree_.config_;

    // SAH sweep over every candidate plane (Wald & Havran, algorithm 2).
    const float area = box.half_area();
    float best_cost = kInfinity, best_pos = 0.f;
    int best_axis = -1;
    bool best_planar_left = true;
    size_t i = 0;
    while (i < events.size()) {
      const uint8_t axis = events[i].axis;
      size_t nl = 0, nr = n;
      while (i < events.size() && events[i].axis == axis) {
        const float pos = events[i].pos;
        size_t p_end = 0, p_planar = 0, p_start = 0;
        while (i < events.size() && events[i].axis == axis && events[i].pos == pos &&
               events[i].type == kEnd)
          ++p_end, ++i;
        while (i < events.size() && events[i].axis == axis && events[i].pos == pos &&
               events[i].type == kPlanar)
          ++p_planar, ++i;
        while (i < events.size() && events[i].axis == axis && events[i].pos == pos &&
               events[i].type == kStart)
          ++p_start, ++i;
        nr -= p_planar + p_end;
        if (pos > box.lo[axis] && pos < box.hi[axis] && area > 0.f) {
          Aabb l = box, r = box;
          l.hi[axis] = pos;
          r.lo[axis] = pos;
          const float pl = l.half_area() / area, pr = r.half_area() / area;
          for (bool planar_left : {true, false}) {
            const size_t cl = nl + (planar_left ? p_planar : 0),
                         cr = nr + (planar_left ? 0 : p_planar);
            float cost = c.traversal_cost + c.intersection_cost * (pl * cl + pr * cr);
            if (cl == 0 || cr == 0) cost *= c.empty_bonus;
            if (cost < best_cost) {
              best_cost = cost;
              best_pos = pos;
              best_axis = axis;
              best_planar_left = planar_left;
            }
          }
        }
        nl += p_start + p_planar;
      }
    }

    std::vector<uint32_t> prims;
    for (const Event& e : events)
      if (e.axis == 0 && e.type != kEnd) prims.push_back(e.prim);
    if (best_axis < 0 || depth >= max_depth_ || best_cost >= c.intersection_cost * float(n)) {
      std::sort(prims.begin(), prims.end());
      tree_.nodes_[me] = {0.f, 3, static_cast<uint32_t>(tree_.refs_.size()),
                          static_cast<uint32_t>(prims.size())};
      tree_.refs_.insert(tree_.refs_.end(), prims.begin(), prims.end());
      ++tree_.stats_.leaves;
      tree_.stats_.empty_share += prims.empty();
      sah_ += (tree_.box_.half_area() > 0 ? area / tree_.box_.half_area() : 1.f) *
              c.intersection_cost * prims.size();
      return;
    }
    sah_ += (tree_.box_.half_area() > 0 ? area / tree_.box_.half_area() : 1.f) * c.traversal_cost;

    // Classify (algorithm 3): left only, right only, or both (to be clipped).
    for (uint32_t p : prims) side_[p] = kBoth;
    for (const Event& e : events) {
      if (e.axis != best_axis) continue;
      if (e.type == kEnd && e.pos <= best_pos)
        side_[e.prim] = kLeftOnly;
      else if (e.type == kStart && e.pos >= best_pos)
        side_[e.prim] = kRightOnly;
      else if (e.type == kPlanar) {
        if (e.pos < best_pos || (e.pos == best_pos && best_planar_left)) side_[e.prim] = kLeftOnly;
        if (e.pos > best_pos || (e.pos == best_pos && !best_planar_left))
          side_[e.prim] = kRightOnly;
      }
    }
    Aabb lbox = box, rbox = box;
    lbox.hi[best_axis] = best_pos;
    rbox.lo[best_axis] = best_pos;
    // Events of one-sided primitives keep their order; straddlers get new,
    // clipped events, sorted (few) and merged: O(N log N) overall.
    std::vector<Event> el, er, bl, br;
    for (const Event& e : events) {
      if (side_[e.prim] == kLeftOnly)
        el.push_back(e);
      else if (side_[e.prim] == kRightOnly)
        er.push_back(e);
    }
    size_t nl = 0, nr = 0;
    for (uint32_t p : prims) {
      if (side_[p] == kLeftOnly)
        ++nl;
      else if (side_[p] == kRightOnly)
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
    std::vector<Event> left, right;
    left.reserve(el.size() + bl.size());
    std::merge(el.begin(), el.end(), bl.begin(), bl.end(), std::back_inserter(left));
    el.clear();
    el.shrink_to_fit();
    bl.clear();
    right.reserve(er.size() + br.size());
    std::merge(er.begin(), er.end(), br.begin(), br.end(), std::back_inserter(right));
    er.clear();
    er.shrink_to_fit();
    br.clear();

    tree_.nodes_[me].split = best_pos;
    tree_.nodes_[me].axis = static_cast<uint32_t>(best_axis);
    build(std::move(left), nl, lbox, depth + 1);
    tree_.nodes_[me].index = static_cast<uint32_t>(tree_.nodes_.size());
    build(std::move(right), nr, rbox, depth + 1);
  }

  int max_depth_ = 0;
  double sah_ = 0.0;

 private:
  KdTree& tree_;
  const Geometry& g_;
  std::span<const Aabb> boxes_;
  std::vector<Side> side_;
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
    KdBuilder builder(*this, geometry, boxes);
    for (uint32_t i = 0; i < boxes.size(); ++i)
      if (boxes[i].finite() && !boxes[i].empty()) {
        KdBuilder::add_events(i, boxes[i], events);
        ++n;
      }
    std::sort(events.begin(), events.end());
    builder.max_depth_ = config_.max_depth > 0
                             ? config_.max_depth
                             : static_cast<int>(std::lround(8 + 1.3 * std::log2(double(n))));
    builder.build(std::move(events), n, box_, 0);
    stats_.sah_cost = builder.sah_;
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
