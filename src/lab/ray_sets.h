#pragma once
// The ray sets `check` and `bench` trace: the exact sets of BENCH_RAYS.md
// ("standard": generated in double in world space, then rebased like the
// scene) and the secondary rays that grow from their hits.

#include "accel/accelerator.h"
#include "core/ray.h"
#include "scene/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace whitted {

struct RaySet {
  std::string name;      ///< camera, shadow, secondary, random, reflection, refraction
  bool any_hit = false;  ///< traced with occluded() (shadow rays)
  std::vector<Ray> rays;
};

/// splitmix64 exactly as BENCH_RAYS.md specifies it.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : s_(seed) {}
  uint64_t next();
  double uniform() { return static_cast<double>(next() >> 11) * 0x1p-53; }

 private:
  uint64_t s_;
};

struct SceneFrame {
  DVec3 lo, hi;  ///< world bounds of the bounded primitives
  DVec3 centre() const { return 0.5 * (lo + hi); }
  double radius() const { return 0.5 * glm::length(hi - lo); }
};

/// World bounds of the scene's bounded primitives (from the float geometry plus the origin).
SceneFrame scene_frame(const Scene& scene);

/// BENCH_RAYS.md primary rays: 1024 x 1024 (or `size` x `size`) from the default
/// framing, tile-major (16 x 16 tiles), in the scene's rebased coordinates.
RaySet standard_camera_rays(const Scene& scene, int size = 1024);

/// BENCH_RAYS.md incoherent rays: `count` rays from splitmix64(seed).
RaySet random_rays(const Scene& scene, size_t count, uint64_t seed = 20240601);

/// BENCH_RAYS.md shadow rays towards L = c + r (0.4, 1.2, 0.6), one per hit of
/// `camera` (hits as found by `intersector`), plus mirror reflections of the same
/// hits as the "secondary" set. Triangles use the BENCH_RAYS normal and offset;
/// other primitives their geometric normal.
void rays_from_hits(const Scene& scene, const SceneIntersector& intersector, const RaySet& camera,
                    RaySet& shadow, RaySet& secondary);

/// The scene's own camera at its own image size, `spp`-free pixel centres.
RaySet scene_camera_rays(const Scene& scene, int width, int height);

}  // namespace whitted
