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

/// What one pixel's rays accumulate: rays by kind, and (when counting) the
/// traversal cost of every ray of the pixel's tree.
struct TraceContext {
  RayCounters counters;
  TraversalStats cost;
};

/// kCount selects the counting traversal (the cost image); the plain
/// instantiation carries no counting code at all.
template <bool kCount>
class WhittedIntegrator {
 public:
  WhittedIntegrator(const Scene& scene, const SceneIntersector& intersector, const RenderPlan& plan)
      : scene_(scene), intersector_(intersector), plan_(plan) {}

  /// Radiance along a camera ray (depth 1, weight 1, in air).
  Color trace_camera(const Ray& ray, TraceContext& ctx) const;

 private:
  bool intersect(const Ray& ray, Hit& hit, TraceContext& ctx) const {
    if constexpr (kCount)
      return intersector_.intersect(ray, hit, ctx.cost);
    else
      return intersector_.intersect(ray, hit);
  }
  bool occluded(const Ray& ray, TraceContext& ctx) const {
    if constexpr (kCount)
      return intersector_.occluded(ray, ctx.cost);
    else
      return intersector_.occluded(ray);
  }
  Color trace(const Ray& ray, int depth, Color weight, const MediumStack& media,
              TraceContext& ctx) const;
  Color shade(const Ray& ray, const Hit& hit, int depth, Color weight, const MediumStack& media,
              TraceContext& ctx) const;
  /// Fraction of the light that reaches `origin` along `dir` within `dist`.
  Color transmittance(Vec3 origin, Vec3 dir, float dist, TraceContext& ctx) const;
  void spawn(Vec3 origin, Vec3 dir, RayKind kind, int depth, Color k, Color weight,
             const MediumStack& media, TraceContext& ctx, Color& out) const;

  const Scene& scene_;
  const SceneIntersector& intersector_;
  const RenderPlan& plan_;
};

}  // namespace whitted
