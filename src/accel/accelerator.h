#pragma once
// The closed set of acceleration structures, chosen by name at run time and
// dispatched once per ray (never per node). Adding one: a new file pair with
// the four verbs, and its type in `Accelerator` below.

#include "accel/accel_stats.h"
#include "accel/list.h"
#include "scene/geometry.h"

#include <concepts>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace whitted {

template <class A>
concept AcceleratorType = requires(A a, const A ca, const Geometry& g, std::span<const Aabb> boxes,
                                   std::span<const Vec3> centres, const Ray& ray, Hit& hit) {
  { A::kName } -> std::convertible_to<const char*>;
  a.build(g, boxes, centres);
  { ca.intersect(ray, hit) } -> std::same_as<bool>;
  { ca.occluded(ray) } -> std::same_as<bool>;
  { ca.stats() } -> std::same_as<AccelStats>;
};

using Accelerator = std::variant<ListAccel>;

/// Names accepted by `--accel`, in a stable order.
std::vector<std::string> accelerator_names();

/// Builds the named structure over the bounded primitives of `geometry`.
/// Throws InputError for an unknown name.
Accelerator build_accelerator(const std::string& name, const Geometry& geometry);

/// The structure plus the unbounded primitives tested beside it: what the
/// integrator traces against.
class SceneIntersector {
 public:
  SceneIntersector(const Geometry& geometry, Accelerator accel)
      : geometry_(&geometry), accel_(std::move(accel)) {}

  bool intersect(const Ray& ray, Hit& hit) const {
    bool found = std::visit([&](const auto& a) { return a.intersect(ray, hit); }, accel_);
    if (geometry_->has_unbounded()) found |= geometry_->intersect_unbounded(ray, hit);
    return found;
  }
  bool occluded(const Ray& ray) const {
    if (std::visit([&](const auto& a) { return a.occluded(ray); }, accel_)) return true;
    if (!geometry_->has_unbounded()) return false;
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
