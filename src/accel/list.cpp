#include "accel/list.h"

namespace whitted {

void ListAccel::build(const Geometry& geometry, std::span<const Aabb> boxes,
                      std::span<const Vec3> centres) {
  (void)centres;
  geometry_ = &geometry;
  count_ = static_cast<uint32_t>(boxes.size());
  stats_ = {};
  stats_.name = kName;
  stats_.primitives = count_;
  stats_.leaves = 1;
  stats_.nodes = 1;
  stats_.avg_leaf_size = count_;
  stats_.sah_cost = count_;
}

bool ListAccel::intersect(const Ray& ray, Hit& hit) const {
  const PreparedRay pr(ray);
  bool found = false;
  for (uint32_t i = 0; i < count_; ++i) found |= geometry_->intersect(i, pr, hit);
  return found;
}

bool ListAccel::occluded(const Ray& ray) const {
  const PreparedRay pr(ray);
  for (uint32_t i = 0; i < count_; ++i) {
    Hit h{ray.tmax};
    if (geometry_->intersect(i, pr, h)) return true;
  }
  return false;
}

bool ListAccel::occluded(const Ray& ray, TraversalStats& stats) const {
  const PreparedRay pr(ray);
  for (uint32_t i = 0; i < count_; ++i) {
    ++stats.tests;
    Hit h{ray.tmax};
    if (geometry_->intersect(i, pr, h)) return true;
  }
  return false;
}

}  // namespace whitted
