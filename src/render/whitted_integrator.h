#pragma once
// The Whitted (1980) model of DESIGN.md 4.3: ambient, direct light from point,
// directional and spot lights with hard shadows, Phong or Blinn highlights,
// mirror reflection and Snell refraction with tracked media, optional Fresnel,
// a depth limit and a contribution cutoff.

#include "accel/accelerator.h"
#include "geometry/offset.h"
#include "render/interfaces.h"
#include "render/medium_stack.h"
#include "render/plan.h"
#include "render/ray_counters.h"
#include "render/texture_sampler.h"
#include "scene/pbr.h"
#include "scene/scene.h"

#include <array>
#include <vector>

namespace whitted {

/// What one pixel's rays accumulate: rays by kind, and (when counting) the
/// traversal cost of every ray of the pixel's tree.
/// What the first surface a camera ray shades looks like, for the surface AOVs.
struct FirstHit {
  bool hit = false;
  float distance = 0.f;  ///< along the ray, in world units
  Vec3 normal{0.f};      ///< shading normal (after any normal map), outward
  Color albedo{0.f};     ///< base colour: glTF baseColor, else the diffuse colour
  uint32_t object = 0;
  Vec3 position{0.f};  ///< relative to the scene's floating origin
};

struct TraceContext {
  RayCounters counters;
  TraversalStats cost;
  /// Per worker and tile (or row), shared by the tile's pixels: null for none.
  struct ShadowCache* shadow_cache = nullptr;
  /// Filled by the first surface a camera ray shades; null when no AOV asks.
  FirstHit* first_hit = nullptr;
  /// The camera sample's remaining ray budget (RenderSettings::max_rays_per_sample).
  int64_t rays_left = INT64_MAX;
  bool over_budget = false;
};

/// POV-Ray's shadow cache: per light, the primitive that last occluded a shadow
/// ray towards it. A neighbouring shadow ray tests it first and, when it
/// occludes, needs no traversal. Only a hint: the answer is the traversal's
/// either way (SceneIntersector::occludes), so pixels never depend on it.
struct ShadowCache {
  static constexpr size_t kLights = 16;  ///< lights beyond these are not cached
  std::array<uint32_t, kLights> occluder;
  ShadowCache() { occluder.fill(kNoPrimitive); }
};

/// kCount selects the counting traversal (the cost image); the plain
/// instantiation carries no counting code at all.
template <bool kCount>
class WhittedIntegrator {
 public:
  /// `textures` may be null when the scene has none; `pixel_spread` is the
  /// angle (perspective) or width (orthographic) one sample covers, which sizes
  /// the ray cone that picks texture MIP levels.
  WhittedIntegrator(const Scene& scene, const SceneIntersector& intersector, const RenderPlan& plan,
                    const TextureSampler* textures = nullptr, float pixel_spread = 0.f);

  /// Radiance along a camera ray (depth 1, weight 1, in air).
  Color trace_camera(const Ray& ray, TraceContext& ctx) const;
  /// trace_camera for a ray already intersected (`hit` from
  /// SceneIntersector::intersect_packet; `found`: it hit): the same radiance.
  Color shade_camera(const Ray& ray, const Hit& hit, bool found, TraceContext& ctx) const;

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
  /// `travelled`: path length from the camera to ray.org (for the ray cone).
  Color trace(const Ray& ray, int depth, Color weight, float travelled, const MediumStack& media,
              TraceContext& ctx) const;
  /// `crossing`: the resolved interface when `hit` is a medium surface met by
  /// the segment walk (its surface, indices and media replace the stack's).
  Color shade(const Ray& ray, const Hit& hit, int depth, Color weight, float travelled,
              const MediumStack& media, TraceContext& ctx,
              const Crossing* crossing = nullptr) const;
  /// Texture `index` at a hit, sampled over the ray cone's footprint.
  glm::vec4 texture_at(int32_t index, const Ray& ray, const Hit& hit, const SurfaceInfo& s,
                       float travelled) const;
  /// The material's coefficients at a hit, with its textures and vertex colours
  /// applied; may bend s.n_shading by a normal map; sets `emission`.
  ShadingCoefficients coefficients_at(const Material& m, const Ray& ray, const Hit& hit,
                                      SurfaceInfo& s, float travelled, Color& emission,
                                      Color* albedo = nullptr) const;
  /// Coverage (alpha) of a cut-out or blended material at a hit, in [0, 1].
  float coverage_at(const Material& m, const Ray& ray, const Hit& hit, const SurfaceInfo& s,
                    float travelled) const;
  /// What a ray sees from `hit` on (found: it hit): surfaces that a cut-out,
  /// a blend or (camera rays, `cull_back`) a one-sided material lets through are
  /// passed, blended ones shaded for their share; then the radiance of a miss,
  /// attenuated by the medium the ray travels in.
  Color shade_layers(const Ray& ray, Hit hit, bool found, int depth, Color weight, float travelled,
                     const MediumStack& media, bool cull_back, TraceContext& ctx) const;
  /// shade_layers for scenes with media that can meet or with fog
  /// (RenderPlan::segment_walk): the ray's segments walked one by one, false
  /// hits passed with the medium stack updated, each segment absorbed by its
  /// medium or fogged in air, and a medium surface shaded as the interface it is.
  Color walk(const Ray& ray, Hit hit, bool found, int depth, Color weight, float travelled,
             MediumStack media, bool cull_back, TraceContext& ctx) const;
  /// Radiance of a ray that leaves the scene.
  Color miss(const Ray& ray) const;
  /// Fraction of the light that reaches `origin` (inside `media`) along `dir` within `dist`.
  Color transmittance(Vec3 origin, Vec3 dir, float dist, size_t light, const MediumStack& media,
                      TraceContext& ctx) const;
  bool shadow_occluded(const Ray& ray, size_t light, TraceContext& ctx) const;
  /// Where a ray leaving surface point s in direction w starts (geometry/offset.h).
  Vec3 spawn_origin(const SurfaceInfo& s, Vec3 n, Vec3 w) const {
    return whitted::spawn_origin(numerics_, s.p, s.p_error, n, w);
  }
  float spawn_tmin() const { return spawn_tmin_; }
  void spawn(Vec3 origin, Vec3 dir, RayKind kind, int depth, Color k, Color weight, float travelled,
             const MediumStack& media, TraceContext& ctx, Color& out) const;

  const Scene& scene_;
  const SceneIntersector& intersector_;
  const RenderPlan& plan_;
  const TextureSampler* textures_;
  float cone_angle_ = 0.f;  ///< perspective: footprint grows by this per unit of path
  float cone_width_ = 0.f;  ///< orthographic: constant footprint
  Numerics numerics_;       ///< the geometry's, read once
  InterfaceResolver resolver_;
  /// The media a perspective camera's eye is inside (interfaces.h media_at);
  /// empty for a camera in air, and for orthographic cameras.
  MediumStack camera_media_;
  float fog_base_ = 0.f;  ///< the height fog's base, in the scene's float coordinates
  /// Rays walk their segments (walk()): fog, a forced walk (--plan-off fog), or
  /// media whose volumes overlap (with none overlapping, every medium surface is
  /// an interface and the plain path gives the same answer, faster).
  bool walk_ = false;
  float spawn_tmin_;
  /// Per material: its coefficients, and whether textures or vertex colours
  /// vary them per hit (then coefficients_at computes them at each hit).
  std::vector<ShadingCoefficients> base_;
  std::vector<uint8_t> varies_;
  /// Some material is cut out, blended or one-sided: hits must be filtered.
  bool any_see_through_ = false;
  bool any_cutout_ = false;  ///< some material is cut out or blended (shadow rays too)
};

}  // namespace whitted
