#pragma once
// The closed set of acceleration structures, chosen by name at run time and
// dispatched once per ray (never per node). Adding one: a new file pair with
// the four verbs and a Config, and its type in `Accelerator` below.

#include "accel/accel_options.h"
#include "accel/accel_stats.h"
#include "accel/bvh.h"
#include "accel/embree_accel.h"
#include "accel/grid.h"
#include "accel/kdtree.h"
#include "accel/list.h"
#include "accel/octree.h"
#include "accel/traversal_stats.h"
#include "accel/wide_bvh.h"
#include "scene/geometry.h"

#include <concepts>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace whitted {

template <class A>
concept AcceleratorType = requires(A a, const A ca, const Geometry& g, std::span<const Aabb> boxes,
                                   std::span<const Vec3> centres, const Ray& ray, Hit& hit,
                                   TraversalStats& stats, const AccelOptions& options) {
  { A::kName } -> std::convertible_to<const char*>;
  { A::Config::from(options) } -> std::same_as<typename A::Config>;
  A(A::Config::from(options));
  a.build(g, boxes, centres);
  { ca.intersect(ray, hit) } -> std::same_as<bool>;
  { ca.occluded(ray) } -> std::same_as<bool>;
  { ca.intersect(ray, hit, stats) } -> std::same_as<bool>;
  { ca.occluded(ray, stats) } -> std::same_as<bool>;
  { ca.stats() } -> std::same_as<AccelStats>;
};

using Accelerator = std::variant<ListAccel, Bvh, Bvh4, Bvh8, KdTree, Octree, Grid, EmbreeAccel>;

/// Names accepted by `--accel`, in a stable order.
std::vector<std::string> accelerator_names();
/// The in-house structures (all but Embree), the ones that must match list exactly.
bool is_in_house(const std::string& name);
/// Expands "all" and comma-separated lists; throws InputError for unknown names.
std::vector<std::string> parse_accelerator_list(const std::string& spec);

/// Builds the named structure over the bounded primitives of `geometry`.
/// Throws InputError for an unknown name or option.
Accelerator build_accelerator(const std::string& name, const Geometry& geometry,
                              const AccelOptions& options = {});

/// The structure plus the unbounded primitives tested beside it: what the
/// integrator traces against. `kCount` selects the counting traversal.
class SceneIntersector {
 public:
  SceneIntersector(const Geometry& geometry, Accelerator accel)
      : geometry_(&geometry), accel_(std::move(accel)) {}

  bool intersect(const Ray& ray, Hit& hit) const {
    bool found = std::visit([&](const auto& a) { return a.intersect(ray, hit); }, accel_);
    if (geometry_->has_unbounded()) found |= geometry_->intersect_unbounded(ray, hit);
    return found;
  }
  /// Closest hits of up to kMaxPacket rays traced together where the
  /// structure has a packet traversal (bvh4, bvh8), else one by one: the same
  /// answers as intersect() per ray. Bit i of the result: ray i hit.
  unsigned intersect_packet(std::span<const Ray> rays, std::span<Hit> hits) const {
    unsigned found = std::visit(
        [&](const auto& a) -> unsigned {
          if constexpr (requires { a.intersect_packet(rays, hits); }) {
            return a.intersect_packet(rays, hits);
          } else {
            unsigned f = 0;
            for (size_t i = 0; i < rays.size(); ++i)
              if (a.intersect(rays[i], hits[i])) f |= 1u << i;
            return f;
          }
        },
        accel_);
    if (geometry_->has_unbounded())
      for (size_t i = 0; i < rays.size(); ++i)
        if (geometry_->intersect_unbounded(rays[i], hits[i])) found |= 1u << i;
    return found;
  }
  bool occluded(const Ray& ray) const {
    if (std::visit([&](const auto& a) { return a.occluded(ray); }, accel_)) return true;
    if (!geometry_->has_unbounded()) return false;
    Hit h{ray.tmax};
    return geometry_->intersect_unbounded(ray, h);
  }
  /// occluded(), also setting `occluder` to the bounded primitive found when
  /// the structure can name it (in-house ones; Embree's rtcOccluded1 cannot).
  bool occluded_by(const Ray& ray, uint32_t& occluder) const {
    occluder = kNoPrimitive;
    const bool hit = std::visit(
        [&](const auto& a) {
          if constexpr (requires { a.occluded_by(ray, occluder); })
            return a.occluded_by(ray, occluder);
          else
            return a.occluded(ray);
        },
        accel_);
    if (hit) return true;
    if (!geometry_->has_unbounded()) return false;
    Hit h{ray.tmax};
    return geometry_->intersect_unbounded(ray, h);
  }
  /// Whether bounded primitive `prim` alone occludes `ray`: the test every
  /// structure runs on it, so when it does, occluded(ray) is true too.
  bool occludes(uint32_t prim, const Ray& ray) const {
    if (prim >= geometry_->bounded_count() || !is_traceable(ray)) return false;
    Hit h{ray.tmax};
    return geometry_->intersect(prim, ray, h);
  }
  bool intersect(const Ray& ray, Hit& hit, TraversalStats& stats) const {
    bool found = std::visit([&](const auto& a) { return a.intersect(ray, hit, stats); }, accel_);
    if (geometry_->has_unbounded()) {
      stats.tests += geometry_->primitive_count() - geometry_->bounded_count();
      found |= geometry_->intersect_unbounded(ray, hit);
    }
    return found;
  }
  bool occluded(const Ray& ray, TraversalStats& stats) const {
    if (std::visit([&](const auto& a) { return a.occluded(ray, stats); }, accel_)) return true;
    if (!geometry_->has_unbounded()) return false;
    stats.tests += geometry_->primitive_count() - geometry_->bounded_count();
    Hit h{ray.tmax};
    return geometry_->intersect_unbounded(ray, h);
  }
  AccelStats stats() const {
    return std::visit([](const auto& a) { return a.stats(); }, accel_);
  }
  const Geometry& geometry() const { return *geometry_; }

 private:
  const Geometry* geometry_;
  Accelerator accel_;
};

}  // namespace whitted
