#pragma once
// The Whitted (1980) model of DESIGN.md 4.3: ambient, direct light from point,
// directional and spot lights with hard shadows, Phong or Blinn highlights,
// mirror reflection and Snell refraction with tracked media, optional Fresnel,
// a depth limit and a contribution cutoff.

#include "accel/accelerator.h"
#include "render/medium_stack.h"
#include "render/plan.h"
#include "render/ray_counters.h"
#include "scene/scene.h"

namespace whitted {

class WhittedIntegrator {
 public:
  WhittedIntegrator(const Scene& scene, const SceneIntersector& intersector, const RenderPlan& plan)
      : scene_(scene), intersector_(intersector), plan_(plan) {}

  /// Radiance along a camera ray (depth 1, weight 1, in air).
  Color trace_camera(const Ray& ray, RayCounters& counters) const;

 private:
  Color trace(const Ray& ray, int depth, Color weight, const MediumStack& media,
              RayCounters& counters) const;
  Color shade(const Ray& ray, const Hit& hit, int depth, Color weight, const MediumStack& media,
              RayCounters& counters) const;
  /// Fraction of the light that reaches `origin` along `dir` within `dist`.
  Color transmittance(Vec3 origin, Vec3 dir, float dist, RayCounters& counters) const;
  void spawn(Vec3 origin, Vec3 dir, RayKind kind, int depth, Color k, Color weight,
             const MediumStack& media, RayCounters& counters, Color& out) const;

  const Scene& scene_;
  const SceneIntersector& intersector_;
  const RenderPlan& plan_;
};

}  // namespace whitted
