#pragma once
// Brute force: every primitive tested for every ray. The reference every other
// structure must match exactly.

#include "accel/accel_options.h"
#include "accel/accel_stats.h"
#include "accel/traversal_stats.h"
#include "scene/geometry.h"

#include <vector>

#include <span>

namespace whitted {

class ListAccel {
 public:
  struct Config {
    static Config from(const AccelOptions& options) {
      options.reject_unread(kName);
      return {};
    }
  };
  static constexpr const char* kName = "list";

  ListAccel() = default;
  explicit ListAccel(Config) {}

  void build(const Geometry& geometry, std::span<const Aabb> boxes, std::span<const Vec3> centres);
  /// Closest hit in [ray.tmin, hit.t]; `hit.t` starts at ray.tmax.
  bool intersect(const Ray& ray, Hit& hit) const;
  /// Any hit in (ray.tmin, ray.tmax): stops at the first one (shadow rays).
  bool occluded(const Ray& ray) const;
  bool intersect(const Ray& ray, Hit& hit, TraversalStats& stats) const {
    stats.tests += count_;
    return intersect(ray, hit);
  }
  bool occluded(const Ray& ray, TraversalStats& stats) const;
  AccelStats stats() const { return stats_; }

 private:
  const Geometry* geometry_ = nullptr;
  std::vector<uint32_t> ids_;  ///< the primitives with a finite, non-empty box
  uint32_t count_ = 0;
  AccelStats stats_;
};

}  // namespace whitted
