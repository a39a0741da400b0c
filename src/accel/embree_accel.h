#pragma once
// Embree 3 behind the same four verbs (the only file pair that includes Embree):
// triangles as native geometry on the scene's own vertex and index buffers;
// spheres as Embree's own sphere primitive (an independent check of ours) or as
// user geometry calling our test; quadrics as user geometry.

#include "accel/accel_options.h"
#include "accel/accel_stats.h"
#include "accel/traversal_stats.h"
#include "scene/geometry.h"

#include <memory>
#include <span>
#include <vector>

struct RTCDeviceTy;
struct RTCSceneTy;

namespace whitted {

class EmbreeAccel {
 public:
  struct Config {
    enum class Spheres { kNative, kUser };
    enum class Quality { kLow, kMedium, kHigh };
    Spheres spheres = Spheres::kNative;  ///< embree.spheres=native|user
    Quality quality = Quality::kHigh;    ///< embree.quality=low|medium|high (BENCH_RAYS.md: high)
    bool robust = false;                 ///< embree.robust=true: RTC_SCENE_FLAG_ROBUST
    /// embree.self_epsilon: Embree has no self-intersection avoidance and reports
    /// hits at t ~ 1e-7 |p| on the surface a ray leaves even from our error-bounded
    /// origins, so rays start this far along, relative to the origin's largest
    /// coordinate (the coordinates are rebased to the camera). 0 turns it off.
    double self_epsilon = 0x1p-21;
    static Config from(const AccelOptions& options);
  };
  static constexpr const char* kName = "embree";

  EmbreeAccel() = default;
  explicit EmbreeAccel(Config config) : config_(config) {}
  EmbreeAccel(EmbreeAccel&&) noexcept;
  EmbreeAccel& operator=(EmbreeAccel&&) noexcept;
  ~EmbreeAccel();

  void build(const Geometry& geometry, std::span<const Aabb> boxes, std::span<const Vec3> centres);
  bool intersect(const Ray& ray, Hit& hit) const;
  bool occluded(const Ray& ray) const;
  /// Embree's traversal cannot be instrumented: the counters stay untouched.
  bool intersect(const Ray& ray, Hit& hit, TraversalStats&) const { return intersect(ray, hit); }
  bool occluded(const Ray& ray, TraversalStats&) const { return occluded(ray); }
  AccelStats stats() const { return stats_; }

  /// The tnear Embree is given for `ray` (see Config::self_epsilon).
  float start(const Ray& ray) const;

  /// What our callbacks need, at a stable address however the accelerator moves.
  struct UserData {
    const Geometry* geometry;
    uint32_t first_prim;
    const Aabb* boxes;  ///< of the primitives from first_prim on
  };

 private:
  void release();

  Config config_;
  RTCDeviceTy* device_ = nullptr;
  RTCSceneTy* scene_ = nullptr;
  uint32_t geom_first_prim_[3] = {0, 0, 0};  ///< global id of primID 0, per geometry id
  const Geometry* geometry_ = nullptr;       ///< the one built over (the interface query's filter)
  std::vector<Aabb> boxes_;
  std::vector<float> sphere_buffer_;  ///< x, y, z, r per sphere (native spheres)
  std::unique_ptr<UserData[]> user_data_;
  AccelStats stats_;
};

}  // namespace whitted
