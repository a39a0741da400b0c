#pragma once
// Uniform grid: cells of equal size over the scene box, each listing every
// primitive whose box overlaps it, traversed cell by cell with the 3D-DDA of
// Amanatides & Woo (1987). A hit found in a cell ends the walk once it lies
// before that cell's exit, because any nearer hit lies in a cell already visited.

#include "accel/accel_options.h"
#include "accel/accel_stats.h"
#include "accel/traversal_stats.h"
#include "accel/traversal_verbs.h"
#include "scene/geometry.h"

#include <span>
#include <vector>

namespace whitted {

class Grid : public TraversalVerbs<Grid> {
 public:
  struct Config {
    /// Cells per unit length d = lambda (N / V)^(1/3), so the grid has about
    /// lambda^3 N cells (Cleary & Wyvill's density rule); lambda = 2 gives ~8 cells per primitive.
    double lambda = 2.0;
    int max_resolution = 256;  ///< cells per axis at most
    static Config from(const AccelOptions& options);
  };
  static constexpr const char* kName = "grid";

  Grid() = default;
  explicit Grid(Config config) : config_(config) {}

  void build(const Geometry& geometry, std::span<const Aabb> boxes, std::span<const Vec3> centres);
  AccelStats stats() const { return stats_; }
  glm::ivec3 resolution() const { return res_; }

  /// The step count of the last traversal can never exceed this (NUMERICS.md N18).
  int max_steps() const { return res_.x + res_.y + res_.z + 3; }

 private:
  friend class TraversalVerbs<Grid>;
  template <bool kAnyHit, bool kCount>
  bool traverse(const Ray& ray, Hit& hit, TraversalStats* stats) const;
  size_t cell_index(int x, int y, int z) const {
    return (static_cast<size_t>(z) * res_.y + y) * res_.x + x;
  }

  Config config_;
  const Geometry* geometry_ = nullptr;
  Aabb box_;
  Vec3 cell_size_{0.f}, inv_cell_size_{0.f};
  glm::ivec3 res_{0};
  std::vector<uint32_t> cell_start_;  ///< ncells + 1 offsets into refs_
  std::vector<uint32_t> refs_;
  AccelStats stats_;
};

}  // namespace whitted
