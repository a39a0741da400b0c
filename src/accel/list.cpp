#include "accel/list.h"

namespace whitted {

void ListAccel::build(const Geometry& geometry, std::span<const Aabb> boxes,
                      std::span<const Vec3> centres) {
  (void)centres;
  geometry_ = &geometry;
  // The same primitives every structure builds in: none whose box is empty or
  // not finite (degenerate, NaN, Inf or beyond kMaxCoordinate), so "identical
  // to list" holds on broken input too.
  ids_.clear();
  for (uint32_t i = 0; i < boxes.size(); ++i)
    if (boxes[i].finite() && !boxes[i].empty()) ids_.push_back(i);
  count_ = static_cast<uint32_t>(ids_.size());
  stats_ = {};
  stats_.name = kName;
  stats_.primitives = count_;
  stats_.leaves = 1;
  stats_.nodes = 1;
  stats_.avg_leaf_size = count_;
  stats_.sah_cost = count_;
}

bool ListAccel::intersect(const Ray& ray, Hit& hit) const {
  if (!is_traceable(ray)) return false;
  const PreparedRay pr(ray);
  bool found = false;
  for (uint32_t i : ids_) found |= geometry_->intersect(i, pr, hit);
  return found;
}

bool ListAccel::occluded(const Ray& ray) const {
  if (!is_traceable(ray)) return false;
  const PreparedRay pr(ray);
  for (uint32_t i : ids_) {
    Hit h{ray.tmax};
    if (geometry_->intersect(i, pr, h)) return true;
  }
  return false;
}

bool ListAccel::occluded(const Ray& ray, TraversalStats& stats) const {
  if (!is_traceable(ray)) return false;
  const PreparedRay pr(ray);
  for (uint32_t i : ids_) {
    ++stats.tests;
    Hit h{ray.tmax};
    if (geometry_->intersect(i, pr, h)) return true;
  }
  return false;
}

}  // namespace whitted
